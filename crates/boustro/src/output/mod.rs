//! Writers: the JSON plan document and SVG pictures. They return strings; the caller
//! writes them where it wants.

mod json;
mod svg;

pub use json::{PlanDocument, Unreachable, VisitRecord, plan_json};
pub use svg::{SvgOptions, plan_svg};

//! Writers: the JSON plan document, SVG and PNG pictures, and map-frame waypoints with
//! their CSV, ROS `nav_msgs/Path` and GeoJSON forms. They return strings or bytes; the
//! caller writes them where it wants.

mod json;
mod png;
mod svg;
mod waypoints;

pub use json::{PlanDocument, Unreachable, VisitRecord, plan_json, plan_json_with_map};
pub use png::{PngOptions, plan_png};
pub use svg::{SvgOptions, plan_svg};
pub use waypoints::{
    Waypoint, WaypointMode, path_geojson, ros_path_yaml, waypoints, waypoints_csv,
};

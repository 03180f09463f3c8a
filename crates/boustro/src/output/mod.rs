//! Writers: the JSON plan document, SVG and PNG pictures, an interactive HTML page, and
//! map-frame waypoints with their CSV, ROS `nav_msgs/Path` and GeoJSON forms. They return
//! strings or bytes; the caller writes them where it wants. Team plans (several robots)
//! have their own document and pictures (`team`).

mod html;
mod json;
mod png;
mod svg;
mod team;
mod waypoints;

pub use html::{
    HtmlError, HtmlOptions, document_grid, document_html, plan_html, team_document_grid,
    team_document_html, team_html,
};
pub use json::{
    PlanDocument, Unreachable, VisitRecord, ZoneRuns, map_hash, plan_json, plan_json_with_map,
};
pub use png::{PngOptions, plan_png};
pub use svg::{SvgOptions, plan_svg};
pub use team::{RobotRecord, TeamDocument, team_png, team_svg};
pub use waypoints::{
    Waypoint, WaypointKind, WaypointMode, path_geojson, plan_waypoints, ros_path_yaml, waypoints,
    waypoints_csv,
};

/// What a free cell is under a plan's zones, for drawing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ZoneShade {
    /// A keep-out cell.
    KeptOut,
    /// A free cell outside the region (transit only, or not at all with `stay_inside`).
    OutsideRegion,
}

/// Row runs `(row, first col, end col (exclusive), shade)` of the free cells the plan's
/// zones shade.
pub(crate) fn zone_runs(
    grid: &boustro_grid::Grid,
    plan: &crate::Plan,
) -> Vec<(u32, u32, u32, ZoneShade)> {
    zone_runs_of(grid, &plan.zones)
}

/// [`zone_runs`] of zones `z` (masks of `grid.len()` cells).
pub(crate) fn zone_runs_of(
    grid: &boustro_grid::Grid,
    z: &crate::Zones,
) -> Vec<(u32, u32, u32, ZoneShade)> {
    let shade = |i: usize| -> Option<ZoneShade> {
        if !grid.is_free_index(i) {
            None
        } else if z.keepout.as_ref().is_some_and(|k| k.get(i) == Some(&true)) {
            Some(ZoneShade::KeptOut)
        } else if z.region.as_ref().is_some_and(|r| r.get(i) != Some(&true)) {
            Some(ZoneShade::OutsideRegion)
        } else {
            None
        }
    };
    let mut runs = Vec::new();
    if z.is_empty() {
        return runs;
    }
    let cols = grid.cols();
    for r in 0..grid.rows() {
        let mut c = 0;
        while c < cols {
            let i = (r * cols + c) as usize;
            let Some(s) = shade(i) else {
                c += 1;
                continue;
            };
            let c0 = c;
            while c < cols && shade((r * cols + c) as usize) == Some(s) {
                c += 1;
            }
            runs.push((r, c0, c, s));
        }
    }
    runs
}

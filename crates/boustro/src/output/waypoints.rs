//! Map-frame waypoints of a walk, and their CSV, ROS `nav_msgs/Path` and GeoJSON forms.

use boustro_grid::{Cell, Heading};
use boustro_io::MapMeta;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// A pose in the map frame: position in metres, heading in radians (counter-clockwise from
/// the map's x axis, in `(-pi, pi]`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Waypoint {
    /// x in metres.
    pub x: f64,
    /// y in metres.
    pub y: f64,
    /// Heading in radians along the direction of travel.
    pub yaw: f64,
    /// Whether the robot covers (cleans, mows) on the way to this waypoint or only
    /// travels.
    #[serde(default)]
    pub kind: WaypointKind,
}

/// What the way to a waypoint is for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WaypointKind {
    /// The way there enters a cell to cover for the first time.
    #[default]
    Cover,
    /// Travel only: over covered cells, or cells outside the region.
    Transit,
}

impl WaypointKind {
    /// `cover` or `transit`.
    pub fn name(self) -> &'static str {
        match self {
            WaypointKind::Cover => "cover",
            WaypointKind::Transit => "transit",
        }
    }
}

impl Waypoint {
    /// The orientation as a quaternion `[x, y, z, w]` (a rotation about z).
    pub fn quaternion(&self) -> [f64; 4] {
        let (s, c) = (self.yaw / 2.0).sin_cos();
        [0.0, 0.0, s, c]
    }
}

/// Which cells of a walk become waypoints.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WaypointMode {
    /// Every cell of the walk.
    #[default]
    All,
    /// The first and last cell and every cell where the heading changes. Straight lines
    /// between them pass through exactly the cells of the walk.
    Turns,
}

fn round(v: f64, scale: f64) -> f64 {
    let r = (v * scale).round() / scale;
    if r == 0.0 { 0.0 } else { r }
}

/// The waypoints of a walk on a grid of `rows` rows placed in the world by `meta`: cell
/// centres (see [`MapMeta::cell_centre`]); each yaw is the heading of the step leaving the
/// cell (the last cell keeps the heading of the step into it; a single cell has yaw 0 in
/// the grid, the origin's yaw in the map). Positions are rounded to the micrometre.
///
/// ```
/// use boustro::output::{waypoints, WaypointMode};
/// use boustro::robot::MapMeta;
/// use boustro::Cell;
/// let meta = MapMeta::new(0.5, [0.0, 0.0, 0.0]);
/// // on a 2-row grid: right, right, then up
/// let walk = [Cell::new(1, 0), Cell::new(1, 1), Cell::new(1, 2), Cell::new(0, 2)];
/// let all = waypoints(&walk, 2, &meta, WaypointMode::All);
/// assert_eq!((all[0].x, all[0].y, all[0].yaw), (0.25, 0.25, 0.0));
/// assert_eq!(all[2].yaw, std::f64::consts::FRAC_PI_2); // turns to go up
/// assert_eq!((all[3].x, all[3].y), (1.25, 0.75));
/// let turns = waypoints(&walk, 2, &meta, WaypointMode::Turns);
/// assert_eq!(turns.len(), 3); // start, the corner, the end
/// ```
/// Every waypoint is [`WaypointKind::Cover`]; [`plan_waypoints`] tells a plan's cover
/// and transit apart.
pub fn waypoints(cells: &[Cell], rows: u32, meta: &MapMeta, mode: WaypointMode) -> Vec<Waypoint> {
    waypoints_with(cells, &[], rows, meta, mode)
}

/// The waypoints of a plan on `grid`, each with its [`WaypointKind`]: a waypoint is
/// `cover` when some cell of the walk after the previous waypoint, up to it, is a cover
/// cell ([`crate::Plan::cover_flags`]); the start is `cover` when it is a cell to cover.
///
/// ```
/// use boustro::{Cell, Grid, PlanOptions, Zones, plan_with_zones};
/// use boustro::output::{plan_waypoints, WaypointKind, WaypointMode};
/// use boustro::robot::MapMeta;
/// let grid = Grid::from_ascii("....").unwrap();
/// // cover the right half from the left end: two transit waypoints, then cover
/// let zones = Zones { region: Some(vec![false, false, true, true]), ..Zones::default() };
/// let p = plan_with_zones(&grid, Cell::new(0, 0), "best", &PlanOptions::default(), &zones).unwrap();
/// let w = plan_waypoints(&grid, &p, &MapMeta::new(1.0, [0.0; 3]), WaypointMode::All);
/// let kinds: Vec<_> = w.iter().map(|w| w.kind).collect();
/// use WaypointKind::{Cover, Transit};
/// assert_eq!(kinds, [Transit, Transit, Cover, Cover]);
/// ```
pub fn plan_waypoints(
    grid: &boustro_grid::Grid,
    plan: &crate::Plan,
    meta: &MapMeta,
    mode: WaypointMode,
) -> Vec<Waypoint> {
    waypoints_with(
        &plan.path.cells,
        &plan.cover_flags(grid),
        grid.rows(),
        meta,
        mode,
    )
}

/// [`waypoints`] with the cover flags of the cells (`cover[k]` for `cells[k]`; empty:
/// all cover).
pub(crate) fn waypoints_with(
    cells: &[Cell],
    cover: &[bool],
    rows: u32,
    meta: &MapMeta,
    mode: WaypointMode,
) -> Vec<Waypoint> {
    let covers = |k: usize| cover.is_empty() || cover.get(k) == Some(&true);
    let mut since_last = false;
    let heading = |i: usize| -> Option<Heading> {
        let (a, b) = (cells.get(i)?, cells.get(i + 1)?);
        Heading::between(*a, *b)
    };
    let mut out = Vec::new();
    let mut last_yaw = 0.0;
    for (i, &c) in cells.iter().enumerate() {
        let leaving = heading(i);
        let arriving = i.checked_sub(1).and_then(heading);
        since_last |= covers(i);
        if mode == WaypointMode::Turns && i > 0 && i + 1 < cells.len() && leaving == arriving {
            continue;
        }
        let kind = if std::mem::take(&mut since_last) {
            WaypointKind::Cover
        } else {
            WaypointKind::Transit
        };
        let grid_yaw = match leaving.or(arriving) {
            Some(h) => h.yaw(),
            None => last_yaw,
        };
        last_yaw = grid_yaw;
        let (x, y) = meta.cell_centre(rows, c);
        out.push(Waypoint {
            x: round(x, 1e6),
            y: round(y, 1e6),
            yaw: meta.map_yaw(grid_yaw),
            kind,
        });
    }
    out
}

/// Waypoints as CSV with a header line `x,y,yaw,kind` (metres, metres, radians,
/// `cover` or `transit`).
///
/// ```
/// use boustro::output::{waypoints_csv, Waypoint, WaypointKind};
/// let csv = waypoints_csv(&[Waypoint { x: 1.0, y: -2.5, yaw: 0.5, kind: WaypointKind::Transit }]);
/// assert_eq!(csv, "x,y,yaw,kind\n1.000000,-2.500000,0.500000000,transit\n");
/// ```
pub fn waypoints_csv(wps: &[Waypoint]) -> String {
    let mut s = String::with_capacity(40 * (wps.len() + 1));
    s.push_str("x,y,yaw,kind\n");
    for w in wps {
        let _ = writeln!(s, "{:.6},{:.6},{:.9},{}", w.x, w.y, w.yaw, w.kind.name());
    }
    s
}

/// Waypoints as a `nav_msgs/Path` message in YAML, the form `ros2 topic pub` and
/// `yaml.safe_load` plus a message converter accept: a header with `frame_id` and a zero
/// stamp (meaning "latest"), then one `geometry_msgs/PoseStamped` per waypoint with its
/// position (`z = 0`) and a quaternion orientation about z.
///
/// ```
/// use boustro::output::{ros_path_yaml, Waypoint};
/// let y = ros_path_yaml(&[Waypoint { x: 1.0, y: 2.0, yaw: std::f64::consts::PI, kind: Default::default() }], "map");
/// assert!(y.starts_with("header:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: map\nposes:\n"));
/// assert!(y.contains("      position:\n        x: 1.000000\n        y: 2.000000\n        z: 0.0\n"));
/// assert!(y.contains("        z: 1.000000000\n        w: 0.000000000\n"));
/// ```
pub fn ros_path_yaml(wps: &[Waypoint], frame_id: &str) -> String {
    let frame = yaml_scalar(frame_id);
    let mut s = String::with_capacity(260 * (wps.len() + 1));
    let _ = writeln!(
        s,
        "header:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: {frame}"
    );
    if wps.is_empty() {
        s.push_str("poses: []\n");
        return s;
    }
    s.push_str("poses:\n");
    for w in wps {
        let [qx, qy, qz, qw] = w.quaternion();
        let _ = writeln!(
            s,
            "  - header:\n      stamp:\n        sec: 0\n        nanosec: 0\n      frame_id: {frame}\n    pose:\n      position:\n        x: {:.6}\n        y: {:.6}\n        z: 0.0\n      orientation:\n        x: {qx:.1}\n        y: {qy:.1}\n        z: {qz:.9}\n        w: {qw:.9}",
            w.x, w.y
        );
    }
    s
}

/// A frame id as a YAML scalar: plain if it is a simple name, quoted otherwise.
fn yaml_scalar(text: &str) -> String {
    if !text.is_empty()
        && text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '/' | '-' | '.'))
        && !text.starts_with('-')
    {
        text.to_string()
    } else {
        serde_json::to_string(text).unwrap_or_else(|_| "\"map\"".into())
    }
}

/// Waypoints as a GeoJSON `Feature` whose geometry is a `LineString` of `[x, y]` in metres
/// in the map frame (not WGS 84 longitude and latitude: a GIS tool should treat it as a
/// local projected frame). A single waypoint is repeated, since a LineString needs two
/// positions. Properties give the frame and units.
///
/// ```
/// use boustro::output::{path_geojson, Waypoint};
/// let g = path_geojson(&[Waypoint { x: 0.0, y: 0.0, yaw: 0.0, kind: Default::default() }, Waypoint { x: 1.5, y: 0.0, yaw: 0.0, kind: Default::default() }]);
/// let v: serde_json::Value = serde_json::from_str(&g).unwrap();
/// assert_eq!(v["geometry"]["type"], "LineString");
/// assert_eq!(v["geometry"]["coordinates"][1], serde_json::json!([1.5, 0.0]));
/// ```
pub fn path_geojson(wps: &[Waypoint]) -> String {
    let mut coords: Vec<[f64; 2]> = wps.iter().map(|w| [w.x, w.y]).collect();
    if coords.len() == 1 {
        coords.push(coords[0]);
    }
    let doc = serde_json::json!({
        "type": "Feature",
        "properties": {
            "frame_id": "map",
            "units": "m",
            "waypoints": wps.len(),
        },
        "geometry": {
            "type": "LineString",
            "coordinates": coords,
        }
    });
    serde_json::to_string(&doc).unwrap_or_default() + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_keep_exactly_the_corners() {
        let meta = MapMeta::new(1.0, [0.0; 3]);
        // a U: right 3, down 2 (diagonal then straight), left 2
        let walk = [
            Cell::new(0, 0),
            Cell::new(0, 1),
            Cell::new(0, 2),
            Cell::new(1, 3),
            Cell::new(2, 3),
            Cell::new(2, 2),
            Cell::new(2, 1),
        ];
        let t = waypoints(&walk, 3, &meta, WaypointMode::Turns);
        let xy: Vec<(f64, f64)> = t.iter().map(|w| (w.x, w.y)).collect();
        assert_eq!(
            xy,
            vec![(0.5, 2.5), (2.5, 2.5), (3.5, 1.5), (3.5, 0.5), (1.5, 0.5)]
        );
        // yaw leaves each turning point along the next leg
        let pi = std::f64::consts::PI;
        let yaws: Vec<f64> = t.iter().map(|w| w.yaw).collect();
        assert_eq!(yaws, vec![0.0, -pi / 4.0, -pi / 2.0, pi, pi]);
        assert_eq!(
            waypoints(&walk, 3, &meta, WaypointMode::All).len(),
            walk.len()
        );
    }

    #[test]
    fn origin_yaw_turns_positions_and_headings() {
        let meta = MapMeta::new(1.0, [10.0, 0.0, std::f64::consts::FRAC_PI_2]);
        let w = waypoints(
            &[Cell::new(0, 0), Cell::new(0, 1)],
            1,
            &meta,
            WaypointMode::All,
        );
        // grid x is map y after a quarter turn
        assert_eq!((w[0].x, w[0].y), (9.5, 0.5));
        assert_eq!((w[1].x, w[1].y), (9.5, 1.5));
        assert!((w[0].yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        let q = w[0].quaternion();
        assert!((q[2] - (0.5f64).sqrt()).abs() < 1e-9 && (q[3] - (0.5f64).sqrt()).abs() < 1e-9);
    }

    #[test]
    fn single_cell_and_empty_walks() {
        let meta = MapMeta::new(1.0, [0.0, 0.0, 0.25]);
        let w = waypoints(&[Cell::new(0, 0)], 1, &meta, WaypointMode::Turns);
        assert_eq!(w.len(), 1);
        assert_eq!(w[0].yaw, 0.25);
        let g: serde_json::Value = serde_json::from_str(&path_geojson(&w)).unwrap();
        assert_eq!(g["geometry"]["coordinates"].as_array().unwrap().len(), 2);
        assert!(waypoints(&[], 1, &meta, WaypointMode::All).is_empty());
        assert!(ros_path_yaml(&[], "map").ends_with("poses: []\n"));
        assert!(ros_path_yaml(&[], "odom frame").contains("frame_id: \"odom frame\""));
    }
}

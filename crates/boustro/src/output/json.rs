//! The JSON plan document (schema in `docs/json-schema.md`).

use crate::output::waypoints::{Waypoint, WaypointMode, waypoints};
use crate::plan::{Plan, PlanOptions, TransitionRecord};
use boustro_decompose::Segment;
use boustro_grid::{Cell, Grid};
use boustro_io::MapMeta;
use boustro_metrics::{Report, validate};
use serde::{Deserialize, Serialize};

/// One entry of `order`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VisitRecord {
    /// Segment id.
    pub segment: u32,
    /// `"normal"` or `"reverse"`.
    pub direction: boustro_sequence::Direction,
}

/// The `unreachable` object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Unreachable {
    /// Free cells the start cannot reach.
    pub count: usize,
    /// Those cells, row-major.
    pub cells: Vec<Cell>,
    /// Segments the start cannot reach, by id.
    pub segments: Vec<u32>,
}

/// The whole document written by `--json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanDocument {
    /// Map rows.
    pub rows: u32,
    /// Map columns.
    pub cols: u32,
    /// The start cell `[row, col]`.
    pub start: Cell,
    /// The planner's name.
    pub planner: String,
    /// `4` or `8`.
    pub connectivity: u32,
    /// The options the plan was made with (connectivity, return home, heuristic, turn
    /// weight, effort), so that it can be made again.
    #[serde(default)]
    pub options: PlanOptions,
    /// The walk: `[row, col]` cells, each consecutive pair one step.
    pub path: Vec<Cell>,
    /// Walked length in cell units.
    pub length: f64,
    /// Every row segment of the map.
    pub segments: Vec<Segment>,
    /// The sweep order.
    pub order: Vec<VisitRecord>,
    /// The transitions between sweeps.
    pub transitions: Vec<TransitionRecord>,
    /// What the start cannot reach.
    pub unreachable: Unreachable,
    /// The paper's and the honest metrics.
    pub metrics: Report,
    /// Whether the independent validator accepts the walk.
    pub valid: bool,
    /// The validator's one-line verdict.
    pub validation: String,
    /// Metres per cell of the planned grid, when the map has a frame (ROS maps, or a
    /// resolution given); absent for plain `.map` files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution_m: Option<f64>,
    /// `[x, y, yaw]` of the planned grid's lower-left corner in the map frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<[f64; 3]>,
    /// The walk as map-frame poses `{x, y, yaw}` (every cell, or only turning points).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waypoints: Option<Vec<Waypoint>>,
}

impl PlanDocument {
    /// The document for a plan on `grid`.
    pub fn new(grid: &Grid, plan: &Plan) -> Self {
        let v = validate(grid, &plan.path, plan.length());
        PlanDocument {
            rows: grid.rows(),
            cols: grid.cols(),
            start: plan.path.start,
            planner: plan.planner.clone(),
            connectivity: plan.path.connectivity.degree(),
            options: plan.options.clone(),
            path: plan.path.cells.clone(),
            length: plan.length(),
            segments: plan.segments.as_slice().to_vec(),
            order: plan
                .order
                .visits
                .iter()
                .map(|v| VisitRecord {
                    segment: v.segment,
                    direction: v.direction,
                })
                .collect(),
            transitions: plan.transitions(),
            unreachable: Unreachable {
                count: plan.unreachable.len(),
                cells: plan.unreachable.clone(),
                segments: plan.unreachable_segments.clone(),
            },
            metrics: Report::new(grid, &plan.path),
            valid: v.is_valid(),
            validation: v.summary(),
            resolution_m: None,
            origin: None,
            waypoints: None,
        }
    }

    /// Add the map frame of the planned grid: `resolution_m`, `origin` and `waypoints`.
    pub fn with_map(mut self, meta: &MapMeta, mode: WaypointMode) -> Self {
        self.resolution_m = Some(meta.resolution_m);
        self.origin = Some(meta.origin);
        self.waypoints = Some(waypoints(&self.path, self.rows, meta, mode));
        self
    }
}

/// The plan as pretty-printed JSON.
///
/// ```
/// use boustro::{plan, output::plan_json, Cell, Grid, PlanOptions};
/// let g = Grid::from_ascii("...\n...").unwrap();
/// let p = plan(&g, Cell::new(1, 0), "paper", &PlanOptions::default()).unwrap();
/// let json: serde_json::Value = serde_json::from_str(&plan_json(&g, &p)).unwrap();
/// assert_eq!(json["length"], 5.0);
/// assert_eq!(json["path"][0], serde_json::json!([1, 0]));
/// assert_eq!(json["metrics"]["turns"], 2);
/// assert_eq!(json["options"]["effort"], "normal");
/// ```
pub fn plan_json(grid: &Grid, plan: &Plan) -> String {
    // Serialising plain structs of numbers and strings cannot fail.
    serde_json::to_string_pretty(&PlanDocument::new(grid, plan)).unwrap_or_default() + "\n"
}

/// The plan as pretty-printed JSON, with `resolution_m`, `origin` and `waypoints` when
/// the grid has a map frame (without one, the same document as [`plan_json`]).
///
/// ```
/// use boustro::{plan, output::{plan_json_with_map, WaypointMode}, robot::MapMeta, Cell, Grid, PlanOptions};
/// let g = Grid::from_ascii("...\n...").unwrap();
/// let p = plan(&g, Cell::new(1, 0), "paper", &PlanOptions::default()).unwrap();
/// let meta = MapMeta::new(0.3, [-10.0, -10.0, 0.0]);
/// let json: serde_json::Value =
///     serde_json::from_str(&plan_json_with_map(&g, &p, Some((&meta, WaypointMode::All)))).unwrap();
/// assert_eq!(json["resolution_m"], 0.3);
/// assert_eq!(json["waypoints"][0], serde_json::json!({"x": -9.85, "y": -9.85, "yaw": 0.0}));
/// let plain: serde_json::Value = serde_json::from_str(&plan_json_with_map(&g, &p, None)).unwrap();
/// assert!(plain.get("waypoints").is_none() && plain.get("origin").is_none());
/// ```
pub fn plan_json_with_map(
    grid: &Grid,
    plan: &Plan,
    map: Option<(&MapMeta, WaypointMode)>,
) -> String {
    let mut doc = PlanDocument::new(grid, plan);
    if let Some((meta, mode)) = map {
        doc = doc.with_map(meta, mode);
    }
    serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
}

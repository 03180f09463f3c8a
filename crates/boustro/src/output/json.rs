//! The JSON plan document (schema in `docs/json-schema.md`).

use crate::output::waypoints::{Waypoint, WaypointMode, waypoints_with};
use crate::plan::{Plan, PlanOptions, TransitionRecord};
use boustro_decompose::Segment;
use boustro_grid::{Cell, Grid};
use boustro_io::MapMeta;
use boustro_metrics::{Report, Validation, validate_with};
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

/// The zones of a plan as row runs of cells, `[row, first col, last col]` (inclusive).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ZoneRuns {
    /// The region's cells; absent without a region.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region: Option<Vec<[u32; 3]>>,
    /// The keep-out cells; absent without a keep-out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub keepout: Option<Vec<[u32; 3]>>,
    /// Transit stays inside the region.
    #[serde(default)]
    pub stay_inside: bool,
}

impl ZoneRuns {
    /// The runs of `zones` on `grid`; `None` when there are no zones.
    pub fn of(grid: &Grid, zones: &crate::Zones) -> Option<ZoneRuns> {
        if zones.is_empty() {
            return None;
        }
        let runs = |m: &Vec<bool>| row_runs(grid, |i| m.get(i) == Some(&true));
        Some(ZoneRuns {
            region: zones.region.as_ref().map(runs),
            keepout: zones.keepout.as_ref().map(runs),
            stay_inside: zones.stay_inside,
        })
    }

    /// The zones again, on a grid of `rows x cols` cells (runs outside it are ignored).
    ///
    /// ```
    /// use boustro::{Grid, Zones, output::ZoneRuns};
    /// let g = Grid::from_ascii("....\n....").unwrap();
    /// let z = Zones { keepout: Some(vec![false, true, true, false, false, false, false, true]), ..Zones::default() };
    /// let runs = ZoneRuns::of(&g, &z).unwrap();
    /// assert_eq!(runs.keepout, Some(vec![[0, 1, 2], [1, 3, 3]]));
    /// assert_eq!(runs.to_zones(2, 4), z);
    /// ```
    pub fn to_zones(&self, rows: u32, cols: u32) -> crate::Zones {
        let mask = |runs: &Vec<[u32; 3]>| -> Vec<bool> {
            let mut m = vec![false; rows as usize * cols as usize];
            for &[r, a, b] in runs {
                if r >= rows {
                    continue;
                }
                for c in a..=b.min(cols.saturating_sub(1)) {
                    m[r as usize * cols as usize + c as usize] = true;
                }
            }
            m
        };
        crate::Zones {
            region: self.region.as_ref().map(mask),
            keepout: self.keepout.as_ref().map(mask),
            stay_inside: self.stay_inside,
        }
    }
}

/// Row runs `[row, first col, last col]` of the cells `mark` accepts (by index).
pub(super) fn row_runs(grid: &Grid, mark: impl Fn(usize) -> bool) -> Vec<[u32; 3]> {
    let mut out = Vec::new();
    for r in 0..grid.rows() {
        let mut c = 0;
        while c < grid.cols() {
            if !mark(grid.index(Cell::new(r, c))) {
                c += 1;
                continue;
            }
            let c0 = c;
            while c < grid.cols() && mark(grid.index(Cell::new(r, c))) {
                c += 1;
            }
            out.push([r, c0, c - 1]);
        }
    }
    out
}

/// Runs of `true` as `[first, last]` index pairs.
pub(super) fn runs(flags: &[bool]) -> Vec<[usize; 2]> {
    let mut out: Vec<[usize; 2]> = Vec::new();
    for (k, &f) in flags.iter().enumerate() {
        if !f {
            continue;
        }
        match out.last_mut() {
            Some(r) if r[1] + 1 == k => r[1] = k,
            _ => out.push([k, k]),
        }
    }
    out
}

/// The hash of a grid that a plan document stores: FNV-1a (64 bits) over its rows,
/// columns and cells, as 16 hex digits.
///
/// ```
/// use boustro::{Grid, output::map_hash};
/// let a = Grid::from_ascii("..\n.#").unwrap();
/// let b = Grid::from_ascii("..\n..").unwrap();
/// assert_ne!(map_hash(&a), map_hash(&b));
/// assert_eq!(map_hash(&a).len(), 16);
/// ```
pub fn map_hash(grid: &Grid) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |b: u8| {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    };
    for b in grid
        .rows()
        .to_le_bytes()
        .into_iter()
        .chain(grid.cols().to_le_bytes())
    {
        eat(b);
    }
    for i in 0..grid.len() {
        eat(u8::from(grid.is_free_index(i)));
    }
    format!("{h:016x}")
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
    /// Whether `options.max_seconds` cut the search short (the plan then depends on the
    /// machine's speed); present only when it did.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub time_limit_reached: bool,
    /// The walk: `[row, col]` cells, each consecutive pair one step.
    pub path: Vec<Cell>,
    /// The cover waypoints of `path` (first visits of cells to cover) as runs
    /// `[first, last]` of indices into it, inclusive; every other waypoint is transit.
    #[serde(default)]
    pub cover: Vec<[usize; 2]>,
    /// A hash of the planned grid (FNV-1a, 64 bits, hex) so that a plan is not resumed on
    /// another map ([`map_hash`]).
    #[serde(default)]
    pub map_hash: String,
    /// The map file the plan was made from, as the command line read it (absolute), so
    /// that `boustro resume` finds it; absent for plans made by the library.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map_file: Option<String>,
    /// The zones the plan respected, so that a resumed plan respects them too; absent
    /// for a plan without zones.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zones: Option<ZoneRuns>,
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
    /// The document for a plan on `grid` (measures and validates the walk).
    pub fn new(grid: &Grid, plan: &Plan) -> Self {
        let rules = plan.rules();
        let v = validate_with(grid, &plan.path, plan.length(), &rules);
        PlanDocument::measured(grid, plan, Report::with_rules(grid, &plan.path, &rules), &v)
    }

    /// The document for a plan whose [`Report`] and [`Validation`] the caller has already
    /// made (so that a large walk is not measured twice).
    ///
    /// ```
    /// use boustro::{metrics::{validate, Report}, output::PlanDocument, plan, Cell, Grid, PlanOptions};
    /// let g = Grid::from_ascii("...\n...").unwrap();
    /// let p = plan(&g, Cell::new(1, 0), "paper", &PlanOptions::default()).unwrap();
    /// let (r, v) = (Report::new(&g, &p.path), validate(&g, &p.path, p.length()));
    /// assert_eq!(PlanDocument::measured(&g, &p, r, &v), PlanDocument::new(&g, &p));
    /// ```
    pub fn measured(grid: &Grid, plan: &Plan, metrics: Report, v: &Validation) -> Self {
        PlanDocument {
            rows: grid.rows(),
            cols: grid.cols(),
            start: plan.path.start,
            planner: plan.planner.clone(),
            connectivity: plan.path.connectivity.degree(),
            options: plan.options.clone(),
            time_limit_reached: plan.timings.time_limit_reached,
            path: plan.path.cells.clone(),
            cover: runs(&plan.cover_flags(grid)),
            map_hash: map_hash(grid),
            map_file: None,
            zones: ZoneRuns::of(grid, &plan.zones),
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
            metrics,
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
        let mut cover = vec![false; self.path.len()];
        for &[a, b] in &self.cover {
            for f in cover.iter_mut().take(b + 1).skip(a) {
                *f = true;
            }
        }
        self.waypoints = Some(waypoints_with(&self.path, &cover, self.rows, meta, mode));
        self
    }

    /// The document as JSON text: pretty-printed down to the elements of its lists (one
    /// key a line, one cell, segment or transition a line), anything deeper on one line,
    /// ending in a newline.
    ///
    /// ```
    /// use boustro::{output::PlanDocument, plan, Cell, Grid, PlanOptions};
    /// let g = Grid::from_ascii("..").unwrap();
    /// let p = plan(&g, Cell::new(0, 0), "paper", &PlanOptions::default()).unwrap();
    /// let text = PlanDocument::new(&g, &p).to_json();
    /// assert!(text.contains("\"path\": [\n    [0, 0],\n    [0, 1]\n  ],"));
    /// ```
    pub fn to_json(&self) -> String {
        let mut out = Vec::with_capacity(20 * self.path.len() + 4096);
        // writing plain structs of numbers and strings into memory cannot fail
        if self.write_json(&mut out).is_err() {
            return String::new();
        }
        String::from_utf8(out).unwrap_or_default()
    }

    /// [`PlanDocument::to_json`] written to `w` as it is made (a large plan's text is
    /// never held in memory whole).
    ///
    /// ```
    /// use boustro::{output::PlanDocument, plan, Cell, Grid, PlanOptions};
    /// let g = Grid::from_ascii("...").unwrap();
    /// let doc = PlanDocument::new(&g, &plan(&g, Cell::new(0, 0), "paper", &PlanOptions::default()).unwrap());
    /// let mut bytes = Vec::new();
    /// doc.write_json(&mut bytes).unwrap();
    /// assert_eq!(bytes, doc.to_json().into_bytes());
    /// ```
    pub fn write_json<W: std::io::Write>(&self, mut w: W) -> std::io::Result<()> {
        let mut ser = serde_json::Serializer::with_formatter(&mut w, Layout::default());
        self.serialize(&mut ser).map_err(std::io::Error::other)?;
        w.write_all(b"\n")
    }
}

/// The JSON layout of plan documents: pretty-printed (two spaces an indent) down to the
/// elements of the top-level object's lists and objects; anything nested deeper is
/// written on one line (`[12, 34]`, `{"id": 1, "row": 0, "start": 0, "end": 4}`), so
/// that a walk of millions of cells takes a line per cell, not four.
#[derive(Clone, Copy, Debug, Default)]
struct Layout {
    /// Containers open.
    depth: usize,
    /// Whether the innermost open container has a value yet.
    has_value: bool,
}

impl Layout {
    /// Containers this deep or deeper are written on one line.
    const INLINE: usize = 3;

    fn inline(&self) -> bool {
        self.depth >= Self::INLINE
    }

    fn newline<W: ?Sized + std::io::Write>(&self, w: &mut W, depth: usize) -> std::io::Result<()> {
        w.write_all(b"\n")?;
        for _ in 0..depth {
            w.write_all(b"  ")?;
        }
        Ok(())
    }

    fn open<W: ?Sized + std::io::Write>(&mut self, w: &mut W, c: &[u8]) -> std::io::Result<()> {
        self.depth += 1;
        self.has_value = false;
        w.write_all(c)
    }

    fn close<W: ?Sized + std::io::Write>(&mut self, w: &mut W, c: &[u8]) -> std::io::Result<()> {
        if self.has_value && !self.inline() {
            self.newline(w, self.depth - 1)?;
        }
        self.depth -= 1;
        w.write_all(c)
    }

    fn item<W: ?Sized + std::io::Write>(&mut self, w: &mut W, first: bool) -> std::io::Result<()> {
        if self.inline() {
            if !first {
                w.write_all(b", ")?;
            }
            Ok(())
        } else {
            if !first {
                w.write_all(b",")?;
            }
            self.newline(w, self.depth)
        }
    }
}

impl serde_json::ser::Formatter for Layout {
    fn begin_array<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.open(w, b"[")
    }
    fn end_array<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.close(w, b"]")
    }
    fn begin_array_value<W: ?Sized + std::io::Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        self.item(w, first)
    }
    fn end_array_value<W: ?Sized + std::io::Write>(&mut self, _: &mut W) -> std::io::Result<()> {
        self.has_value = true;
        Ok(())
    }
    fn begin_object<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.open(w, b"{")
    }
    fn end_object<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        self.close(w, b"}")
    }
    fn begin_object_key<W: ?Sized + std::io::Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        self.item(w, first)
    }
    fn begin_object_value<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        w.write_all(b": ")
    }
    fn end_object_value<W: ?Sized + std::io::Write>(&mut self, _: &mut W) -> std::io::Result<()> {
        self.has_value = true;
        Ok(())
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
    PlanDocument::new(grid, plan).to_json()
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
/// assert_eq!(json["waypoints"][0], serde_json::json!({"x": -9.85, "y": -9.85, "yaw": 0.0, "kind": "cover"}));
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
    doc.to_json()
}

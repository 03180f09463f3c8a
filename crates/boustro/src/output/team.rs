//! Writers for team plans ([`crate::team::TeamPlan`]): the team JSON document (schema in
//! `docs/json-schema.md`, beside the single plan's) and SVG and PNG pictures with one
//! colour per robot, its area tinted and the borders between areas drawn. Per-robot
//! waypoints come from [`crate::output::plan_waypoints`] on each robot's plan.

use crate::output::json::{row_runs, runs};
use crate::output::waypoints::{Waypoint, WaypointMode, waypoints_with};
use crate::output::{ZoneRuns, map_hash};
use crate::plan::{Plan, PlanOptions};
use crate::team::{NO_ROBOT, TeamPlan};
use boustro_grid::{Cell, Grid};
use boustro_io::MapMeta;
use boustro_metrics::{TeamBound, TeamValidation};
use image::{ImageFormat, Rgb, RgbImage};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::io::Write;

/// One robot in a [`TeamDocument`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotRecord {
    /// The robot's number, from 0.
    pub robot: usize,
    /// Where its walk starts.
    pub start: Cell,
    /// Its walked length (cell units).
    pub length: f64,
    /// Its steps.
    pub steps: usize,
    /// Its changes of heading.
    pub turns: usize,
    /// Cells of its area.
    pub area_cells: usize,
    /// Cells of its area it covers (visits).
    pub cells_covered: usize,
    /// The walked length of its cover steps (into cells of its area first entered).
    pub cover_length: f64,
    /// The walked length of its other steps (transit).
    pub transit_length: f64,
    /// The validator's verdict on this walk under its area.
    pub valid: bool,
    /// Its one-line summary.
    pub validation: String,
    /// Its area as row runs `[row, first col, last col]` (inclusive).
    pub area: Vec<[u32; 3]>,
    /// The cover waypoints of `path` as runs `[first, last]` of indices (inclusive);
    /// every other waypoint is transit.
    pub cover: Vec<[usize; 2]>,
    /// The walk: `[row, col]` cells, each consecutive pair one step.
    pub path: Vec<Cell>,
    /// The walk as map-frame poses, when the map has a frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waypoints: Option<Vec<Waypoint>>,
}

/// The whole document `--json` writes for `--robots K`: one entry per robot, the
/// makespan and its lower bound, the validator's team verdict.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TeamDocument {
    /// Always `"team"`: tells a team document from a single plan's.
    pub kind: String,
    /// Map rows.
    pub rows: u32,
    /// Map columns.
    pub cols: u32,
    /// `4` or `8`.
    pub connectivity: u32,
    /// The planner of every area.
    pub planner: String,
    /// Each robot's planning options.
    pub options: PlanOptions,
    /// Whether `options.max_seconds` cut the team plan short; present only when it did.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub time_limit_reached: bool,
    /// A hash of the planned grid ([`map_hash`]).
    pub map_hash: String,
    /// The map file, absolute (written by the command line).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map_file: Option<String>,
    /// The longest walked length of a robot.
    pub makespan: f64,
    /// The most steps of a robot.
    pub makespan_steps: usize,
    /// The walked lengths summed.
    pub total_length: f64,
    /// The lower bound on the makespan and its terms.
    pub lower_bound: TeamBound,
    /// `makespan / lower_bound.value` (1 when the bound is 0).
    pub makespan_over_bound: f64,
    /// Planning rounds made (the split planned, then re-balanced by planned lengths).
    pub rounds: u32,
    /// The keep-out cells as row runs; absent without a keep-out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub keepout: Option<Vec<[u32; 3]>>,
    /// Free cells outside the keep-out that no start reaches.
    pub unreachable: Vec<Cell>,
    /// Vertex conflicts at unit speed (two robots on one cell at one step), counted,
    /// not avoided.
    pub vertex_conflicts: usize,
    /// Whether the validator accepts the team's walks.
    pub valid: bool,
    /// Its one-line verdict.
    pub validation: String,
    /// Metres per planned cell, when the map has a frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution_m: Option<f64>,
    /// `[x, y, yaw]` of the planned grid's lower-left corner in the map frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<[f64; 3]>,
    /// The robots, in order.
    pub robots: Vec<RobotRecord>,
}

impl TeamDocument {
    /// The document for `team` on `grid`, with the validator's verdict `v` (from
    /// [`TeamPlan::validate`]) and, when the grid has a map frame, each robot's
    /// waypoints.
    ///
    /// ```
    /// use boustro::{Cell, Grid, output::TeamDocument, team::{plan_team, TeamOptions}};
    /// let grid = Grid::from_ascii("......\n......").unwrap();
    /// let team = plan_team(&grid, &[Cell::new(0, 0), Cell::new(1, 5)], &TeamOptions::default()).unwrap();
    /// let doc = TeamDocument::new(&grid, &team, &team.validate(&grid), None);
    /// assert_eq!((doc.kind.as_str(), doc.robots.len(), doc.valid), ("team", 2, true));
    /// let back: TeamDocument = serde_json::from_str(&doc.to_json()).unwrap();
    /// assert_eq!(back, doc);
    /// ```
    pub fn new(
        grid: &Grid,
        team: &TeamPlan,
        v: &TeamValidation,
        map: Option<(&MapMeta, WaypointMode)>,
    ) -> TeamDocument {
        let robots = team
            .robots
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let cover = p.cover_flags(grid);
                let (cover_length, transit_length) = p.cover_and_transit_lengths(grid);
                let rv = v.robots.get(i);
                RobotRecord {
                    robot: i,
                    start: p.path.start,
                    length: p.length(),
                    steps: p.path.cells.len().saturating_sub(1),
                    turns: boustro_metrics::turns(&p.path.cells).0,
                    area_cells: team.split.sizes.get(i).copied().unwrap_or(0),
                    cells_covered: rv.map_or(0, |rv| rv.covered),
                    cover_length,
                    transit_length,
                    valid: rv.is_some_and(|rv| rv.is_valid()),
                    validation: rv.map_or_else(String::new, |rv| rv.summary()),
                    area: row_runs(grid, |k| team.split.area_of[k] == i as u32),
                    waypoints: map.map(|(meta, mode)| {
                        waypoints_with(&p.path.cells, &cover, grid.rows(), meta, mode)
                    }),
                    cover: runs(&cover),
                    path: p.path.cells.clone(),
                }
            })
            .collect();
        let bound = team.bound;
        let makespan = team.makespan();
        TeamDocument {
            kind: "team".to_string(),
            rows: grid.rows(),
            cols: grid.cols(),
            connectivity: team.options.plan.connectivity.degree(),
            planner: team.options.planner.clone(),
            options: team.options.plan.clone(),
            time_limit_reached: team.timings.time_limit_reached,
            map_hash: map_hash(grid),
            map_file: None,
            makespan,
            makespan_steps: team
                .robots
                .iter()
                .map(|p| p.path.cells.len().saturating_sub(1))
                .max()
                .unwrap_or(0),
            total_length: team.total_length(),
            lower_bound: bound,
            makespan_over_bound: if bound.value > 0.0 {
                makespan / bound.value
            } else {
                1.0
            },
            rounds: team.rounds,
            keepout: team.options.keepout.as_ref().and_then(|k| {
                let zones = crate::Zones {
                    keepout: Some(k.clone()),
                    ..crate::Zones::default()
                };
                ZoneRuns::of(grid, &zones).and_then(|z| z.keepout)
            }),
            unreachable: team.unreachable.clone(),
            vertex_conflicts: v.vertex_conflicts,
            valid: v.is_valid(),
            validation: v.summary(),
            resolution_m: map.map(|(m, _)| m.resolution_m),
            origin: map.map(|(m, _)| m.origin),
            robots,
        }
    }

    /// The document as JSON text: one key a line, the robots' lists (area runs, cover
    /// runs, path, waypoints) one element a line, anything deeper on that line; ending
    /// in a newline.
    pub fn to_json(&self) -> String {
        let mut out = Vec::with_capacity(16 * 4096);
        if self.write_json(&mut out).is_err() {
            return String::new();
        }
        String::from_utf8(out).unwrap_or_default()
    }

    /// [`TeamDocument::to_json`] written to `w` as it is made.
    pub fn write_json<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        let mut o = Obj::open(&mut w, 0)?;
        o.leaf("kind", &self.kind)?;
        o.leaf("rows", &self.rows)?;
        o.leaf("cols", &self.cols)?;
        o.leaf("connectivity", &self.connectivity)?;
        o.leaf("planner", &self.planner)?;
        o.leaf("options", &self.options)?;
        o.leaf("map_hash", &self.map_hash)?;
        if let Some(f) = &self.map_file {
            o.leaf("map_file", f)?;
        }
        o.leaf("makespan", &self.makespan)?;
        o.leaf("makespan_steps", &self.makespan_steps)?;
        o.leaf("total_length", &self.total_length)?;
        o.leaf("lower_bound", &self.lower_bound)?;
        o.leaf("makespan_over_bound", &self.makespan_over_bound)?;
        o.leaf("rounds", &self.rounds)?;
        if let Some(k) = &self.keepout {
            o.list("keepout", k)?;
        }
        o.list("unreachable", &self.unreachable)?;
        o.leaf("vertex_conflicts", &self.vertex_conflicts)?;
        o.leaf("valid", &self.valid)?;
        o.leaf("validation", &self.validation)?;
        if let Some(r) = &self.resolution_m {
            o.leaf("resolution_m", r)?;
        }
        if let Some(origin) = &self.origin {
            o.leaf("origin", origin)?;
        }
        o.key("robots")?;
        o.w.write_all(b"[")?;
        for (k, r) in self.robots.iter().enumerate() {
            if k > 0 {
                o.w.write_all(b",")?;
            }
            o.w.write_all(b"\n    ")?;
            let mut ro = Obj::open(o.w, 2)?;
            ro.leaf("robot", &r.robot)?;
            ro.leaf("start", &r.start)?;
            ro.leaf("length", &r.length)?;
            ro.leaf("steps", &r.steps)?;
            ro.leaf("turns", &r.turns)?;
            ro.leaf("area_cells", &r.area_cells)?;
            ro.leaf("cells_covered", &r.cells_covered)?;
            ro.leaf("cover_length", &r.cover_length)?;
            ro.leaf("transit_length", &r.transit_length)?;
            ro.leaf("valid", &r.valid)?;
            ro.leaf("validation", &r.validation)?;
            ro.list("area", &r.area)?;
            ro.list("cover", &r.cover)?;
            ro.list("path", &r.path)?;
            if let Some(wps) = &r.waypoints {
                ro.list("waypoints", wps)?;
            }
            ro.close()?;
        }
        if !self.robots.is_empty() {
            o.w.write_all(b"\n  ")?;
        }
        o.w.write_all(b"]")?;
        o.close()?;
        w.write_all(b"\n")
    }
}

/// A JSON object being written: one key a line at `depth` (two spaces a level).
struct Obj<'w, W: Write> {
    w: &'w mut W,
    depth: usize,
    first: bool,
}

impl<'w, W: Write> Obj<'w, W> {
    fn open(w: &'w mut W, depth: usize) -> std::io::Result<Self> {
        w.write_all(b"{")?;
        Ok(Obj {
            w,
            depth,
            first: true,
        })
    }

    fn indent(&mut self, extra: usize) -> std::io::Result<()> {
        self.w.write_all(b"\n")?;
        for _ in 0..self.depth + extra {
            self.w.write_all(b"  ")?;
        }
        Ok(())
    }

    fn key(&mut self, name: &str) -> std::io::Result<()> {
        if !self.first {
            self.w.write_all(b",")?;
        }
        self.first = false;
        self.indent(1)?;
        serde_json::to_writer(&mut *self.w, name)?;
        self.w.write_all(b": ")
    }

    /// A value on one line.
    fn leaf<T: Serialize + ?Sized>(&mut self, name: &str, value: &T) -> std::io::Result<()> {
        self.key(name)?;
        compact(&mut *self.w, value)
    }

    /// A list, one element a line.
    fn list<T: Serialize>(&mut self, name: &str, items: &[T]) -> std::io::Result<()> {
        self.key(name)?;
        self.w.write_all(b"[")?;
        for (k, item) in items.iter().enumerate() {
            if k > 0 {
                self.w.write_all(b",")?;
            }
            self.indent(2)?;
            compact(&mut *self.w, item)?;
        }
        if !items.is_empty() {
            self.indent(1)?;
        }
        self.w.write_all(b"]")
    }

    fn close(mut self) -> std::io::Result<()> {
        if !self.first {
            self.indent(0)?;
        }
        self.w.write_all(b"}")
    }
}

/// `value` on one line as the plan document writes nested values: `[12, 34]`,
/// `{"x": 1.5, "y": 2.0}`.
fn compact<W: Write + ?Sized, T: Serialize + ?Sized>(w: &mut W, value: &T) -> std::io::Result<()> {
    let mut ser = serde_json::Serializer::with_formatter(w, Spaced);
    value.serialize(&mut ser).map_err(std::io::Error::other)
}

/// One line, a space after each comma and colon.
#[derive(Clone, Copy, Debug)]
struct Spaced;

impl serde_json::ser::Formatter for Spaced {
    fn begin_array_value<W: ?Sized + Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        if first { Ok(()) } else { w.write_all(b", ") }
    }
    fn begin_object_key<W: ?Sized + Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        if first { Ok(()) } else { w.write_all(b", ") }
    }
    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> std::io::Result<()> {
        w.write_all(b": ")
    }
}

/// Robot `i`'s colour: strong (paths, starts) and light (its area), golden-angle hues.
fn robot_hue(i: usize) -> f64 {
    (i as f64 * 137.507_764 + 210.0) % 360.0
}

fn hsl_to_rgb(h: f64, s: f64, l: f64) -> Rgb<u8> {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let hp = h / 60.0;
    let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let to = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    Rgb([to(r), to(g), to(b)])
}

fn strong(i: usize) -> Rgb<u8> {
    hsl_to_rgb(robot_hue(i), 0.75, 0.36)
}

fn light(i: usize) -> Rgb<u8> {
    hsl_to_rgb(robot_hue(i), 0.6, 0.86)
}

fn hex(c: Rgb<u8>) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0[0], c.0[1], c.0[2])
}

/// Robot `i`'s colours as `#rrggbb`: strong (its walk, start and end) and light (its
/// area), the same in the SVG, the PNG and the HTML page.
pub(crate) fn robot_colours(i: usize) -> (String, String) {
    (hex(strong(i)), hex(light(i)))
}

/// Draw a team plan as SVG: each robot's area tinted in its colour with the borders
/// between areas drawn dark, obstacles grey, keep-out cells light red, cells no start
/// reaches light grey; each walk in its robot's colour (cover solid, transit dashed), its
/// start a circle with the robot's number and its end a square; a legend with each
/// robot's length.
///
/// ```
/// use boustro::{Cell, Grid, output::team_svg, team::{plan_team, TeamOptions}};
/// let grid = Grid::from_ascii("......\n.#....\n......").unwrap();
/// let team = plan_team(&grid, &[Cell::new(0, 0), Cell::new(2, 5)], &TeamOptions::default()).unwrap();
/// let svg = team_svg(&grid, &team, Some("two robots"));
/// assert!(svg.starts_with("<svg") && svg.contains("robot 1") && svg.trim_end().ends_with("</svg>"));
/// ```
pub fn team_svg(grid: &Grid, team: &TeamPlan, title: Option<&str>) -> String {
    let (rows, cols) = (grid.rows() as f64, grid.cols() as f64);
    let px = (800.0 / rows.max(cols).max(1.0)).clamp(1.0, 48.0);
    let top = if title.is_some() { 28.0 } else { 0.0 };
    let legend_lines = team.robots.len().div_ceil(4).max(1) + 1;
    let legend = 18.0 * legend_lines as f64 + 8.0;
    let (w, h) = (cols * px, rows * px + top + legend);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.1} {h:.1}" font-family="sans-serif">"#
    );
    let _ = writeln!(s, r#"<rect width="{w:.1}" height="{h:.1}" fill="white"/>"#);
    if let Some(t) = title {
        let t = t
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        let _ = writeln!(s, r#"<text x="4" y="19" font-size="16">{t}</text>"#);
    }
    let _ = writeln!(s, r#"<g transform="translate(0,{top:.1})">"#);
    svg_cells(&mut s, grid, team, px);
    svg_area_borders(&mut s, grid, team, px);
    for (i, p) in team.robots.iter().enumerate() {
        svg_robot_walk(&mut s, grid, i, p, px);
    }
    let _ = writeln!(s, "</g>");
    svg_legend(&mut s, team, top + rows * px + 18.0);
    s.push_str("</svg>\n");
    s
}

/// The cells as row runs of one fill: obstacles grey, keep-out light red, each area in
/// its robot's light colour, cells of no area light grey.
fn svg_cells(s: &mut String, grid: &Grid, team: &TeamPlan, px: f64) {
    let keepout = team.options.keepout.as_deref();
    let fill_of = |i: usize| -> String {
        if !grid.is_free_index(i) {
            "#8c8c8c".to_string()
        } else if keepout.is_some_and(|k| k.get(i) == Some(&true)) {
            "#f4aaaa".to_string()
        } else {
            match team.split.area_of.get(i) {
                Some(&a) if a != NO_ROBOT => hex(light(a as usize)),
                _ => "#e6e6e6".to_string(),
            }
        }
    };
    for r in 0..grid.rows() {
        let mut c = 0;
        while c < grid.cols() {
            let f = fill_of(grid.index(Cell::new(r, c)));
            let c0 = c;
            while c < grid.cols() && fill_of(grid.index(Cell::new(r, c))) == f {
                c += 1;
            }
            let _ = writeln!(
                s,
                r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{f}"/>"#,
                c0 as f64 * px,
                r as f64 * px,
                (c - c0) as f64 * px,
                px
            );
        }
    }
}

/// The borders between areas: one dark path along the cell edges between free cells of
/// different areas.
fn svg_area_borders(s: &mut String, grid: &Grid, team: &TeamPlan, px: f64) {
    let area = |r: u32, c: u32| team.split.area_of[grid.index(Cell::new(r, c))];
    let mut d = String::new();
    for r in 0..grid.rows() {
        for c in 0..grid.cols() {
            let a = area(r, c);
            if a == NO_ROBOT {
                continue;
            }
            if c + 1 < grid.cols() {
                let b = area(r, c + 1);
                if b != NO_ROBOT && b != a {
                    let _ = write!(
                        d,
                        "M{:.2} {:.2}v{px:.2}",
                        (c + 1) as f64 * px,
                        r as f64 * px
                    );
                }
            }
            if r + 1 < grid.rows() {
                let b = area(r + 1, c);
                if b != NO_ROBOT && b != a {
                    let _ = write!(
                        d,
                        "M{:.2} {:.2}h{px:.2}",
                        c as f64 * px,
                        (r + 1) as f64 * px
                    );
                }
            }
        }
    }
    if !d.is_empty() {
        let _ = writeln!(
            s,
            r##"<path d="{d}" stroke="#222222" stroke-width="{:.2}" fill="none"/>"##,
            (px / 6.0).clamp(0.8, 3.0)
        );
    }
}

/// Robot `i`'s walk in its colour: runs of cover steps solid, of transit steps dashed;
/// its end a square, its start a circle with its number.
fn svg_robot_walk(s: &mut String, grid: &Grid, i: usize, p: &Plan, px: f64) {
    let centre = |c: Cell| ((c.col as f64 + 0.5) * px, (c.row as f64 + 0.5) * px);
    let stroke = (px / 8.0).clamp(0.5, 3.0);
    let colour = hex(strong(i));
    let cover = p.cover_flags(grid);
    let cells = &p.path.cells;
    let mut k = 0;
    while k + 1 < cells.len() {
        let kind = cover[k + 1];
        let mut j = k + 1;
        while j + 1 < cells.len() && cover[j + 1] == kind {
            j += 1;
        }
        let points: Vec<String> = cells[k..=j]
            .iter()
            .map(|&c| {
                let (x, y) = centre(c);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let dash = if kind {
            String::new()
        } else {
            format!(
                r#" stroke-dasharray="{:.2},{:.2}""#,
                stroke * 3.0,
                stroke * 2.0
            )
        };
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{colour}" stroke-width="{stroke:.2}"{dash} stroke-linejoin="round" points="{}"/>"#,
            points.join(" ")
        );
        k = j;
    }
    let (ex, ey) = centre(p.path.end());
    let half = (px * 0.25).max(2.0);
    let _ = writeln!(
        s,
        r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{colour}" stroke="black" stroke-width="0.5"/>"##,
        ex - half,
        ey - half,
        2.0 * half,
        2.0 * half
    );
    let (sx, sy) = centre(p.path.start);
    let rad = (px * 0.45).max(4.0);
    let _ = writeln!(
        s,
        r##"<circle cx="{sx:.2}" cy="{sy:.2}" r="{rad:.2}" fill="{colour}" stroke="white" stroke-width="1"/><text x="{sx:.2}" y="{:.2}" font-size="{:.1}" text-anchor="middle" fill="white">{i}</text>"##,
        sy + rad * 0.4,
        rad * 1.1
    );
}

/// The legend below the map, its first line at `base`: the makespan and its bound and
/// what the marks mean, then each robot's length, four robots a line.
fn svg_legend(s: &mut String, team: &TeamPlan, base: f64) {
    let _ = writeln!(
        s,
        r##"<text x="4" y="{base:.1}" font-size="12">makespan {:.1} (lower bound {:.1}); ● start, ■ end, solid cover, dashed transit, dark lines: area borders</text>"##,
        team.makespan(),
        team.bound.value
    );
    for (line, chunk) in team.robots.chunks(4).enumerate() {
        let y = base + 18.0 * (line + 1) as f64;
        let mut spans = String::new();
        for (j, p) in chunk.iter().enumerate() {
            let i = line * 4 + j;
            let _ = write!(
                spans,
                r#"<tspan fill="{}">■ robot {i}: {:.1}</tspan>  "#,
                hex(strong(i)),
                p.length()
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="4" y="{y:.1}" font-size="12">{}</text>"#,
            spans.trim_end()
        );
    }
}

/// Draw a team plan as PNG bytes, as [`team_svg`] draws it (areas tinted, borders dark,
/// each walk in its robot's colour, the starts and ends as squares), without text; the
/// longer side about 800 pixels, cropped to the free cells.
///
/// ```
/// use boustro::{Cell, Grid, output::team_png, team::{plan_team, TeamOptions}};
/// let grid = Grid::from_ascii("......\n......").unwrap();
/// let team = plan_team(&grid, &[Cell::new(0, 0), Cell::new(1, 5)], &TeamOptions::default()).unwrap();
/// let png = team_png(&grid, &team).unwrap();
/// assert_eq!(&png[..4], b"\x89PNG");
/// ```
pub fn team_png(grid: &Grid, team: &TeamPlan) -> image::ImageResult<Vec<u8>> {
    let (mut r0, mut c0, mut r1, mut c1) = (0, 0, grid.rows().max(1), grid.cols().max(1));
    if grid.free_count() > 0 {
        let (mut lo_r, mut lo_c, mut hi_r, mut hi_c) = (u32::MAX, u32::MAX, 0, 0);
        for c in grid.free_cells() {
            (lo_r, lo_c) = (lo_r.min(c.row), lo_c.min(c.col));
            (hi_r, hi_c) = (hi_r.max(c.row), hi_c.max(c.col));
        }
        r0 = lo_r.saturating_sub(1);
        c0 = lo_c.saturating_sub(1);
        r1 = (hi_r + 2).min(grid.rows());
        c1 = (hi_c + 2).min(grid.cols());
    }
    let (rows, cols) = (r1 - r0, c1 - c0);
    let px = (800 / rows.max(cols)).clamp(1, 32);
    let mut img = RgbImage::from_pixel(cols * px, rows * px, Rgb([64, 64, 64]));
    let keepout = team.options.keepout.as_deref();
    let border = (px / 6).max(1);
    for r in r0..r1 {
        for c in c0..c1 {
            let i = grid.index(Cell::new(r, c));
            if !grid.is_free_index(i) {
                continue;
            }
            let a = team.split.area_of[i];
            let colour = if keepout.is_some_and(|k| k.get(i) == Some(&true)) {
                Rgb([244, 170, 170])
            } else if a == NO_ROBOT {
                Rgb([214, 214, 214])
            } else {
                light(a as usize)
            };
            let (x, y) = ((c - c0) * px, (r - r0) * px);
            super::png::fill_rect(&mut img, x, y, px, px, colour);
            // a dark edge towards a cell of another area
            let other = |rr: u32, cc: u32| {
                let b = team.split.area_of[grid.index(Cell::new(rr, cc))];
                a != NO_ROBOT && b != NO_ROBOT && b != a
            };
            let dark = Rgb([34, 34, 34]);
            if c + 1 < grid.cols() && other(r, c + 1) {
                super::png::fill_rect(&mut img, x + px - border, y, border, px, dark);
            }
            if r + 1 < grid.rows() && other(r + 1, c) {
                super::png::fill_rect(&mut img, x, y + px - border, px, border, dark);
            }
        }
    }
    let centre = |c: Cell| -> (f64, f64) {
        (
            (c.col as f64 - c0 as f64 + 0.5) * px as f64,
            (c.row as f64 - r0 as f64 + 0.5) * px as f64,
        )
    };
    let width = (px / 4).max(1);
    for (i, p) in team.robots.iter().enumerate() {
        for pair in p.path.cells.windows(2) {
            super::png::draw_line(&mut img, centre(pair[0]), centre(pair[1]), width, strong(i));
        }
    }
    let marker = (px * 3 / 4).max(4);
    for (i, p) in team.robots.iter().enumerate() {
        for (c, outline) in [(p.path.end(), false), (p.path.start, true)] {
            let (x, y) = centre(c);
            let half = marker as f64 / 2.0;
            if outline {
                super::png::fill_rect_f(
                    &mut img,
                    x - half - 1.0,
                    y - half - 1.0,
                    marker + 2,
                    Rgb([255, 255, 255]),
                );
            }
            super::png::fill_rect_f(&mut img, x - half, y - half, marker, strong(i));
        }
    }
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, ImageFormat::Png)?;
    Ok(out.into_inner())
}

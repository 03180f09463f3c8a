//! One self-contained, interactive HTML page of a plan ([`plan_html`], [`document_html`])
//! or of a team plan ([`team_html`], [`team_document_html`]: every robot's walk in its
//! colour, all moving together one step a tick).
//!
//! The page needs nothing but a browser: no network, no CDN. It holds one JSON block of
//! compactly encoded data and a viewer (`viewer.html` beside this file, included at build
//! time) that decodes it and draws on a canvas: the map once to an offscreen image, the
//! visit counts as a second image updated as the walk plays, and the walk itself as
//! lines through the cells it visits (only the parts in view).
//!
//! Encodings (all base64, the varints LEB128; see `docs/html.md`):
//! - the map: one bit per cell, row-major, least significant bit first (`"bits"`), or the
//!   runs of free cells (`"runs"`), whichever is shorter;
//! - shaded cells (unreachable, keep-out, outside the region): runs of row-major indices
//!   as varint pairs (cells skipped, cells in the run);
//! - the walk: from the start, varints `count x 16 + code`: `code` 0-7 a run of `count`
//!   steps east, south-east, south, south-west, west, north-west, north, north-east;
//!   `code` 8 one jump by the two zigzag varints that follow (row and column change);
//! - the cover waypoints: alternating run lengths of transit and cover path indices;
//! - a team's robots (`"robots"`, in place of the single walk's fields): each its walk
//!   and cover as above and its colours; their areas (`"areas"`) as varint pairs
//!   (robot + 1 or 0, cells) over the free cells in row-major order.

use crate::Zones;
use crate::output::json::{PlanDocument, ZoneRuns};
use crate::output::team::{RobotRecord, TeamDocument, robot_colours};
use crate::output::{ZoneShade, zone_runs_of};
use crate::plan::{Plan, PlanOptions};
use crate::team::TeamPlan;
use boustro_grid::{Cell, Grid, GridError};
use boustro_io::MapMeta;
use serde::Serialize;
use std::fmt::Write as _;

/// The viewer: HTML, CSS and JavaScript, with the title and the data put in by
/// [`document_html`].
const TEMPLATE: &str = include_str!("viewer.html");
const TITLE_MARK: &str = "__BOUSTRO_TITLE__";
const DATA_MARK: &str = "__BOUSTRO_DATA__";

/// Options for [`plan_html`] and [`document_html`].
///
/// ```
/// use boustro::{output::HtmlOptions, robot::MapMeta, Grid};
/// let o = HtmlOptions {
///     title: Some("H3".into()),
///     frame: Some(MapMeta::new(0.05, [0.0, 0.0, 0.0])),
///     ..HtmlOptions::default()
/// };
/// assert_eq!(o.max_cells, Grid::DEFAULT_CELL_LIMIT);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct HtmlOptions {
    /// The page's title and heading; default `Boustro plan`.
    pub title: Option<String>,
    /// The map frame of the planned grid, for the map-frame x, y of a cell. `None`:
    /// [`document_html`] takes the document's own `resolution_m` and `origin`, if any.
    pub frame: Option<MapMeta>,
    /// The largest grid [`document_html`] rebuilds from a document's segments, in cells.
    pub max_cells: u64,
}

impl Default for HtmlOptions {
    fn default() -> Self {
        HtmlOptions {
            title: None,
            frame: None,
            max_cells: Grid::DEFAULT_CELL_LIMIT,
        }
    }
}

/// Why a plan document cannot be drawn.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum HtmlError {
    /// The map is not the size the plan was made for.
    #[error(
        "the plan is for a {rows} x {cols} grid, the map is {map_rows} x {map_cols} (expected the grid the plan was made on)"
    )]
    MapSize {
        /// The plan's rows.
        rows: u32,
        /// The plan's columns.
        cols: u32,
        /// The map's rows.
        map_rows: u32,
        /// The map's columns.
        map_cols: u32,
    },
    /// The plan's grid cannot be made (too many cells).
    #[error("the plan's grid cannot be made: {0}")]
    Grid(#[from] GridError),
    /// A segment lies outside the plan's grid.
    #[error(
        "segment {id} (row {row}, columns {start}-{end}) lies outside the {rows} x {cols} grid (expected segments of the plan's map)"
    )]
    Segment {
        /// Its id.
        id: u32,
        /// Its row.
        row: u32,
        /// First column.
        start: u32,
        /// Last column.
        end: u32,
        /// The plan's rows.
        rows: u32,
        /// The plan's columns.
        cols: u32,
    },
    /// The walk is empty.
    #[error("the plan's path is empty (expected at least its start cell)")]
    EmptyPath,
    /// The walk does not begin at the start.
    #[error(
        "the plan's path begins at {first}, not at its start {start} (expected the path to begin at the start)"
    )]
    Start {
        /// The start.
        start: Cell,
        /// The first cell of the path.
        first: Cell,
    },
    /// A cell of the walk (or of the unreachable list) is outside the grid.
    #[error(
        "{what} {index} is {cell}, outside the {rows} x {cols} grid (expected cells of the map)"
    )]
    Outside {
        /// `path cell` or `unreachable cell`.
        what: &'static str,
        /// Its index in its list.
        index: usize,
        /// The cell.
        cell: Cell,
        /// The plan's rows.
        rows: u32,
        /// The plan's columns.
        cols: u32,
    },
    /// A team document has no robots.
    #[error("the team plan has no robots (expected at least one entry in `robots`)")]
    NoRobots,
    /// A run of a robot's area lies outside the grid or before the run ahead of it.
    #[error(
        "area run (row {row}, columns {start}-{end}) lies outside the {rows} x {cols} grid or before the run ahead of it (expected row runs of the plan's map, in row-major order)"
    )]
    Area {
        /// Its row.
        row: u32,
        /// First column.
        start: u32,
        /// Last column.
        end: u32,
        /// The plan's rows.
        rows: u32,
        /// The plan's columns.
        cols: u32,
    },
    /// What is wrong with one robot of a team document.
    #[error("robot {robot}: {source}")]
    Robot {
        /// The robot's number, from 0.
        robot: usize,
        /// What is wrong with it.
        source: Box<HtmlError>,
    },
    /// The cover runs are not increasing runs of path indices.
    #[error(
        "cover run [{first}, {last}] is not after the one before it or is outside the path of {len} cells (expected increasing runs of indices into path)"
    )]
    Cover {
        /// Its first index.
        first: usize,
        /// Its last index.
        last: usize,
        /// The path's length.
        len: usize,
    },
}

/// The interactive page of a plan on `grid`, as one self-contained HTML text (the plan
/// is measured and validated for its metrics panel, as for JSON).
///
/// A plan made on `grid` is always drawn; should it not fit the grid, the page says why.
///
/// ```
/// use boustro::{output::{plan_html, HtmlOptions}, plan, Cell, Grid, PlanOptions};
/// let g = Grid::from_ascii("....\n.##.\n....").unwrap();
/// let p = plan(&g, Cell::new(2, 0), "paper", &PlanOptions::default()).unwrap();
/// let html = plan_html(&g, &p, &HtmlOptions::default());
/// assert!(html.starts_with("<!DOCTYPE html>") && html.contains("<canvas"));
/// assert!(!html.contains("http://") && !html.contains("https://")); // nothing to fetch
/// ```
pub fn plan_html(grid: &Grid, plan: &Plan, opts: &HtmlOptions) -> String {
    let mut doc = PlanDocument::new(grid, plan);
    if let Some(m) = &opts.frame {
        doc.resolution_m = Some(m.resolution_m);
        doc.origin = Some(m.origin);
    }
    match document_html(&doc, Some(grid), opts) {
        Ok(page) => page,
        Err(e) => error_page(opts, &e),
    }
}

/// The grid a plan document's planner saw, rebuilt from its `segments` (every row
/// segment of its free cells), refusing more than `max_cells` cells. That is the planned
/// map, except that a plan with zones was planned with its keep-out cells (and with
/// `stay_inside`, the cells outside its region) blocked.
///
/// ```
/// use boustro::{output::{document_grid, PlanDocument}, plan, Cell, Grid, PlanOptions};
/// let g = Grid::from_ascii("...#\n.#..\n....").unwrap();
/// let doc = PlanDocument::new(&g, &plan(&g, Cell::new(2, 0), "best", &PlanOptions::default()).unwrap());
/// assert_eq!(document_grid(&doc, Grid::DEFAULT_CELL_LIMIT).unwrap(), g);
/// assert!(document_grid(&doc, 11).is_err());
/// ```
pub fn document_grid(doc: &PlanDocument, max_cells: u64) -> Result<Grid, HtmlError> {
    let mut g = Grid::try_new(u64::from(doc.rows), u64::from(doc.cols), max_cells)?;
    for s in &doc.segments {
        if s.row >= doc.rows || s.start > s.end || s.end >= doc.cols {
            return Err(HtmlError::Segment {
                id: s.id,
                row: s.row,
                start: s.start,
                end: s.end,
                rows: doc.rows,
                cols: doc.cols,
            });
        }
        for c in s.start..=s.end {
            g.set_free(Cell::new(s.row, c), true);
        }
    }
    Ok(g)
}

/// The interactive page of a plan document (as read from a plan's JSON), drawn on `map`
/// (the map it was planned on, or one of the same size), or without one on the grid
/// rebuilt from its segments ([`document_grid`]); a keep-out zone is then drawn whole,
/// since what lies under it is not in the document.
///
/// ```
/// use boustro::{output::{document_html, plan_html, HtmlOptions, PlanDocument}, plan, Cell, Grid, PlanOptions};
/// let g = Grid::from_ascii("...\n.#.\n...").unwrap();
/// let p = plan(&g, Cell::new(2, 0), "best", &PlanOptions::default()).unwrap();
/// let read: PlanDocument = serde_json::from_str(&PlanDocument::new(&g, &p).to_json()).unwrap();
/// let opts = HtmlOptions { title: Some("a <small> map".into()), ..HtmlOptions::default() };
/// let html = document_html(&read, None, &opts).unwrap();
/// assert!(html.contains("<title>a &lt;small&gt; map</title>"));
/// assert_eq!(html, plan_html(&g, &p, &opts)); // the JSON alone gives the same page
/// // a map of another size is refused
/// let other = Grid::from_ascii("..\n..").unwrap();
/// assert!(document_html(&read, Some(&other), &opts).is_err());
/// ```
pub fn document_html(
    doc: &PlanDocument,
    map: Option<&Grid>,
    opts: &HtmlOptions,
) -> Result<String, HtmlError> {
    let rebuilt;
    let grid = match map {
        Some(g) => g,
        None => {
            rebuilt = document_grid(doc, opts.max_cells)?;
            &rebuilt
        }
    };
    let data = page_data(doc, grid, map.is_none(), opts)?;
    Ok(render(&data, opts, "Boustro plan"))
}

/// The interactive page of a team plan on `grid`: every robot's walk in its own colour
/// (the colours of [`crate::output::team_svg`]), its area tinted, all robots moving
/// together one step a tick (the scrubber runs to the makespan in steps), and a
/// metrics panel with the makespan, its lower bound and a line per robot. The plan is
/// validated for the panel, as for the team JSON.
///
/// ```
/// use boustro::{Cell, Grid, output::{team_html, HtmlOptions}, team::{plan_team, TeamOptions}};
/// let grid = Grid::from_ascii("......\n.#....\n......").unwrap();
/// let team = plan_team(&grid, &[Cell::new(0, 0), Cell::new(2, 5)], &TeamOptions::default()).unwrap();
/// let html = team_html(&grid, &team, &HtmlOptions::default());
/// assert!(html.starts_with("<!DOCTYPE html>") && html.contains("\"robots\":[{"));
/// assert!(!html.contains("http://") && !html.contains("https://")); // nothing to fetch
/// ```
pub fn team_html(grid: &Grid, team: &TeamPlan, opts: &HtmlOptions) -> String {
    let mut doc = TeamDocument::new(grid, team, &team.validate(grid), None);
    if let Some(m) = &opts.frame {
        doc.resolution_m = Some(m.resolution_m);
        doc.origin = Some(m.origin);
    }
    match team_document_html(&doc, Some(grid), opts) {
        Ok(page) => page,
        Err(e) => error_page(opts, &e),
    }
}

/// The grid a team document was planned on, as far as the document tells it: the cells
/// of the robots' areas and the unreachable cells free, everything else blocked (a free
/// cell under the keep-out is not in the document, so it comes out blocked). Refuses
/// more than `max_cells` cells.
///
/// ```
/// use boustro::{Cell, Grid, output::{team_document_grid, TeamDocument}, team::{plan_team, TeamOptions}};
/// let grid = Grid::from_ascii("...#..\n.#....\n......").unwrap();
/// let team = plan_team(&grid, &[Cell::new(0, 0), Cell::new(2, 5)], &TeamOptions::default()).unwrap();
/// let doc = TeamDocument::new(&grid, &team, &team.validate(&grid), None);
/// assert_eq!(team_document_grid(&doc, Grid::DEFAULT_CELL_LIMIT).unwrap(), grid);
/// assert!(team_document_grid(&doc, 10).is_err());
/// ```
pub fn team_document_grid(doc: &TeamDocument, max_cells: u64) -> Result<Grid, HtmlError> {
    let mut g = Grid::try_new(u64::from(doc.rows), u64::from(doc.cols), max_cells)?;
    for (i, r) in doc.robots.iter().enumerate() {
        for (at, n) in area_runs(&g, &r.area).map_err(|e| e.of_robot(i))? {
            for k in at..at + n {
                g.set_free(g.cell(k), true);
            }
        }
    }
    for (k, &c) in doc.unreachable.iter().enumerate() {
        if !g.contains(c) {
            return Err(outside_grid(&g, "unreachable cell", k, c));
        }
        g.set_free(c, true);
    }
    Ok(g)
}

/// The interactive page of a team document (as read from the team JSON of
/// `boustro plan MAP --robots K`), drawn on `map` (the map it was planned on, or one of
/// the same size), or without one on the grid rebuilt from the robots' areas
/// ([`team_document_grid`]; a keep-out zone is then drawn whole).
///
/// ```
/// use boustro::{Cell, Grid, output::{team_document_html, team_html, HtmlOptions, TeamDocument}, team::{plan_team, TeamOptions}};
/// let grid = Grid::from_ascii("......\n.#....\n......").unwrap();
/// let team = plan_team(&grid, &[Cell::new(0, 0), Cell::new(2, 5)], &TeamOptions::default()).unwrap();
/// let doc = TeamDocument::new(&grid, &team, &team.validate(&grid), None);
/// let read: TeamDocument = serde_json::from_str(&doc.to_json()).unwrap();
/// let opts = HtmlOptions::default();
/// // the JSON alone gives the same page
/// assert_eq!(team_document_html(&read, None, &opts).unwrap(), team_html(&grid, &team, &opts));
/// let other = Grid::from_ascii("..\n..").unwrap();
/// assert!(team_document_html(&read, Some(&other), &opts).is_err());
/// ```
pub fn team_document_html(
    doc: &TeamDocument,
    map: Option<&Grid>,
    opts: &HtmlOptions,
) -> Result<String, HtmlError> {
    let rebuilt;
    let grid = match map {
        Some(g) => g,
        None => {
            rebuilt = team_document_grid(doc, opts.max_cells)?;
            &rebuilt
        }
    };
    let data = team_page_data(doc, grid, map.is_none(), opts)?;
    Ok(render(&data, opts, "Boustro team plan"))
}

/// The page of `data`, titled `opts.title` or `default_title`.
fn render(data: &PageData, opts: &HtmlOptions, default_title: &str) -> String {
    let json = serde_json::to_string(data)
        .unwrap_or_default()
        // nothing in the data may close the script element it sits in
        .replace('<', "\\u003c");
    let title = escape(opts.title.as_deref().unwrap_or(default_title));
    fill(&title, &json)
}

impl HtmlError {
    /// This error, said of robot `robot` of a team.
    fn of_robot(self, robot: usize) -> HtmlError {
        HtmlError::Robot {
            robot,
            source: Box::new(self),
        }
    }
}

/// The template with its two marks replaced (each once, in order, so that neither
/// text can put a mark back in).
fn fill(title: &str, data: &str) -> String {
    let mut out = String::with_capacity(TEMPLATE.len() + data.len() + 2 * title.len());
    let mut rest = TEMPLATE;
    while let Some(at) = rest.find("__BOUSTRO_") {
        out.push_str(&rest[..at]);
        let tail = &rest[at..];
        if let Some(t) = tail.strip_prefix(TITLE_MARK) {
            out.push_str(title);
            rest = t;
        } else if let Some(t) = tail.strip_prefix(DATA_MARK) {
            out.push_str(data);
            rest = t;
        } else {
            out.push_str("__BOUSTRO_");
            rest = &tail["__BOUSTRO_".len()..];
        }
    }
    out.push_str(rest);
    out
}

/// A page that says why the plan cannot be drawn.
fn error_page(opts: &HtmlOptions, e: &HtmlError) -> String {
    let title = escape(opts.title.as_deref().unwrap_or("Boustro plan"));
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title></head>\n<body><h1>{title}</h1><p>This plan cannot be drawn: {}</p></body></html>\n",
        escape(&e.to_string())
    )
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The map: `enc` is `bits` or `runs`, `data` base64.
#[derive(Serialize)]
struct Encoded {
    enc: &'static str,
    data: String,
}

/// The map frame.
#[derive(Serialize)]
struct Frame {
    resolution_m: f64,
    origin: [f64; 3],
}

/// Everything the viewer reads.
#[derive(Serialize)]
struct PageData {
    /// The format of this block.
    format: u32,
    rows: u32,
    cols: u32,
    connectivity: u32,
    grid: Encoded,
    unreachable: String,
    keepout: String,
    outside: String,
    /// One walk (its fields at the top level), or a team's (`robots`).
    #[serde(flatten)]
    walks: Walks,
    frame: Option<Frame>,
    planner: String,
    /// The metrics panel, `[label, value]`.
    metrics: Vec<[String; 2]>,
}

/// The walks of a page.
#[derive(Serialize)]
#[serde(untagged)]
enum Walks {
    /// A single robot's.
    One(WalkData),
    /// Several robots', in order, and their areas: over the free cells in row-major
    /// order, varint pairs (robot + 1, or 0 for no area; cells in the run).
    Team {
        robots: Vec<RobotData>,
        areas: String,
    },
}

/// One walk.
#[derive(Serialize)]
struct WalkData {
    start: [u32; 2],
    end: [u32; 2],
    /// Cells in the walk (steps + 1).
    cells: usize,
    walk: String,
    cover: String,
}

/// One robot of a team: its walk and its colours (strong: the walk; light: its area).
#[derive(Serialize)]
struct RobotData {
    #[serde(flatten)]
    walk: WalkData,
    colour: String,
    tint: String,
}

/// The shaded cells of a page, encoded, and whether the keep-out is drawn whole.
struct Shades {
    unreachable: String,
    keepout: String,
    outside: String,
    whole_keepout: bool,
}

/// The page's data; `rebuilt`: `grid` comes from the document's segments, so keep-out
/// cells are blocked in it whatever the map holds.
fn page_data(
    doc: &PlanDocument,
    grid: &Grid,
    rebuilt: bool,
    opts: &HtmlOptions,
) -> Result<PageData, HtmlError> {
    check_size(grid, doc.rows, doc.cols)?;
    let (walk, cover) = walk_data(grid, doc.start, &doc.path, &doc.cover)?;
    let zones = doc
        .zones
        .as_ref()
        .map(|z| z.to_zones(doc.rows, doc.cols))
        .unwrap_or_default();
    let shades = shades(grid, &doc.unreachable.cells, &zones, rebuilt)?;
    let frame = frame_of(opts, doc.resolution_m, doc.origin);
    let metrics = metric_rows(doc, grid, &cover, frame.as_ref(), shades.whole_keepout);
    Ok(PageData {
        format: 1,
        rows: doc.rows,
        cols: doc.cols,
        connectivity: doc.connectivity,
        grid: encode_grid(grid),
        unreachable: shades.unreachable,
        keepout: shades.keepout,
        outside: shades.outside,
        walks: Walks::One(walk),
        frame,
        planner: doc.planner.clone(),
        metrics,
    })
}

/// The team page's data; `rebuilt`: `grid` comes from the document's areas.
fn team_page_data(
    doc: &TeamDocument,
    grid: &Grid,
    rebuilt: bool,
    opts: &HtmlOptions,
) -> Result<PageData, HtmlError> {
    check_size(grid, doc.rows, doc.cols)?;
    if doc.robots.is_empty() {
        return Err(HtmlError::NoRobots);
    }
    let robots = doc
        .robots
        .iter()
        .enumerate()
        .map(|(i, r)| robot_data(grid, i, r).map_err(|e| e.of_robot(i)))
        .collect::<Result<Vec<_>, _>>()?;
    let areas = encode_areas(grid, doc)?;
    let zones = ZoneRuns {
        region: None,
        keepout: doc.keepout.clone(),
        stay_inside: false,
    }
    .to_zones(doc.rows, doc.cols);
    let shades = shades(grid, &doc.unreachable, &zones, rebuilt)?;
    let frame = frame_of(opts, doc.resolution_m, doc.origin);
    let metrics = team_metric_rows(doc, grid, frame.as_ref(), shades.whole_keepout);
    Ok(PageData {
        format: 1,
        rows: doc.rows,
        cols: doc.cols,
        connectivity: doc.connectivity,
        grid: encode_grid(grid),
        unreachable: shades.unreachable,
        keepout: shades.keepout,
        outside: shades.outside,
        walks: Walks::Team { robots, areas },
        frame,
        planner: doc.planner.clone(),
        metrics,
    })
}

/// The map must be the size the plan was made for.
fn check_size(grid: &Grid, rows: u32, cols: u32) -> Result<(), HtmlError> {
    if (grid.rows(), grid.cols()) != (rows, cols) {
        return Err(HtmlError::MapSize {
            rows,
            cols,
            map_rows: grid.rows(),
            map_cols: grid.cols(),
        });
    }
    Ok(())
}

fn outside_grid(grid: &Grid, what: &'static str, index: usize, cell: Cell) -> HtmlError {
    HtmlError::Outside {
        what,
        index,
        cell,
        rows: grid.rows(),
        cols: grid.cols(),
    }
}

/// A walk from `start` on `grid`, encoded, and the cover flag of each of its cells
/// (from the document's cover runs).
fn walk_data(
    grid: &Grid,
    start: Cell,
    path: &[Cell],
    cover_runs: &[[usize; 2]],
) -> Result<(WalkData, Vec<bool>), HtmlError> {
    let first = *path.first().ok_or(HtmlError::EmptyPath)?;
    if first != start {
        return Err(HtmlError::Start { start, first });
    }
    if let Some((k, &c)) = path.iter().enumerate().find(|(_, c)| !grid.contains(**c)) {
        return Err(outside_grid(grid, "path cell", k, c));
    }
    let cover = cover_flags(cover_runs, path.len())?;
    let end = *path.last().unwrap_or(&first);
    let data = WalkData {
        start: [first.row, first.col],
        end: [end.row, end.col],
        cells: path.len(),
        walk: base64(&encode_walk(path)),
        cover: base64(&encode_flags(&cover)),
    };
    Ok((data, cover))
}

/// Robot `i` of a team document: its walk and colours.
fn robot_data(grid: &Grid, i: usize, r: &RobotRecord) -> Result<RobotData, HtmlError> {
    let (walk, _) = walk_data(grid, r.start, &r.path, &r.cover)?;
    let (colour, tint) = robot_colours(i);
    Ok(RobotData { walk, colour, tint })
}

/// The robots' areas as one stream over the free cells of `grid`, row-major: varint
/// pairs (label, cells), label `robot + 1` or 0 for a cell of no area. Blocked cells
/// are skipped, so only a change of area starts a run.
fn encode_areas(grid: &Grid, doc: &TeamDocument) -> Result<String, HtmlError> {
    let mut label = vec![0u64; grid.len()];
    for (i, r) in doc.robots.iter().enumerate() {
        for (at, n) in area_runs(grid, &r.area).map_err(|e| e.of_robot(i))? {
            label[at..at + n].fill(i as u64 + 1);
        }
    }
    let mut out = Vec::new();
    let mut run: Option<(u64, u64)> = None;
    for (k, &l) in label.iter().enumerate() {
        if !grid.is_free_index(k) {
            continue;
        }
        match &mut run {
            Some((a, n)) if *a == l => *n += 1,
            _ => {
                if let Some((a, n)) = run {
                    varint(&mut out, a);
                    varint(&mut out, n);
                }
                run = Some((l, 1));
            }
        }
    }
    if let Some((a, n)) = run {
        varint(&mut out, a);
        varint(&mut out, n);
    }
    Ok(base64(&out))
}

/// An area's row runs `[row, first col, last col]` as runs `(first index, length)`,
/// refusing runs outside the grid or not in row-major order.
fn area_runs(grid: &Grid, runs: &[[u32; 3]]) -> Result<Vec<(usize, usize)>, HtmlError> {
    let (rows, cols) = (grid.rows(), grid.cols());
    let mut out = Vec::with_capacity(runs.len());
    let mut next = 0;
    for &[row, start, end] in runs {
        let at = row as usize * cols as usize + start as usize;
        if row >= rows || start > end || end >= cols || at < next {
            return Err(HtmlError::Area {
                row,
                start,
                end,
                rows,
                cols,
            });
        }
        let n = (end - start) as usize + 1;
        out.push((at, n));
        next = at + n;
    }
    Ok(out)
}

/// The unreachable, keep-out and outside-region cells of a page. On a grid rebuilt from
/// a document (`rebuilt`) the keep-out was blocked for the planner, so all of it is
/// drawn, and with `stay_inside` everything outside the region is shaded.
fn shades(
    grid: &Grid,
    unreachable: &[Cell],
    zones: &Zones,
    rebuilt: bool,
) -> Result<Shades, HtmlError> {
    let mut cells: Vec<usize> = Vec::with_capacity(unreachable.len());
    for (k, &c) in unreachable.iter().enumerate() {
        if !grid.contains(c) {
            return Err(outside_grid(grid, "unreachable cell", k, c));
        }
        cells.push(grid.index(c));
    }
    cells.sort_unstable();
    cells.dedup();
    let (mut keepout, mut outside) = zone_cells(grid, zones);
    let whole_keepout = rebuilt && zones.keepout.is_some();
    if let (true, Some(k)) = (whole_keepout, &zones.keepout) {
        let cells: Vec<usize> = (0..k.len()).filter(|&i| k[i]).collect();
        keepout = runs_of_indices(&cells);
    }
    if rebuilt
        && zones.stay_inside
        && let Some(r) = &zones.region
    {
        let kept = |i: usize| zones.keepout.as_ref().is_some_and(|k| k[i]);
        let cells: Vec<usize> = (0..r.len()).filter(|&i| !r[i] && !kept(i)).collect();
        outside = runs_of_indices(&cells);
    }
    Ok(Shades {
        unreachable: base64(&index_runs(&runs_of_indices(&cells))),
        keepout: base64(&index_runs(&keepout)),
        outside: base64(&index_runs(&outside)),
        whole_keepout,
    })
}

/// Runs `(first index, length)` of row-major indices.
type IndexRuns = Vec<(usize, usize)>;

/// Runs of the free keep-out cells and of the free cells outside the region.
fn zone_cells(grid: &Grid, zones: &Zones) -> (IndexRuns, IndexRuns) {
    let (mut keepout, mut outside) = (Vec::new(), Vec::new());
    for (r, a, b, shade) in zone_runs_of(grid, zones) {
        let at = r as usize * grid.cols() as usize;
        let run = (at + a as usize, (b - a) as usize);
        match shade {
            ZoneShade::KeptOut => keepout.push(run),
            ZoneShade::OutsideRegion => outside.push(run),
        }
    }
    (keepout, outside)
}

/// The map frame: the options' or else the document's.
fn frame_of(
    opts: &HtmlOptions,
    resolution_m: Option<f64>,
    origin: Option<[f64; 3]>,
) -> Option<Frame> {
    let meta = opts
        .frame
        .map(|m| (m.resolution_m, m.origin))
        .or(resolution_m.zip(origin));
    meta.map(|(resolution_m, origin)| Frame {
        resolution_m,
        origin,
    })
}

/// The cover flag of every path index, from the document's runs.
fn cover_flags(runs: &[[usize; 2]], len: usize) -> Result<Vec<bool>, HtmlError> {
    let mut flags = vec![false; len];
    let mut next = 0;
    for &[first, last] in runs {
        if first < next || first > last || last >= len {
            return Err(HtmlError::Cover { first, last, len });
        }
        for f in &mut flags[first..=last] {
            *f = true;
        }
        next = last + 1;
    }
    Ok(flags)
}

/// The metrics panel's rows as they are made.
#[derive(Default)]
struct Rows(Vec<[String; 2]>);

impl Rows {
    fn add(&mut self, label: impl Into<String>, value: impl Into<String>) {
        self.0.push([label.into(), value.into()]);
    }
}

/// The metrics panel of a single plan.
fn metric_rows(
    doc: &PlanDocument,
    grid: &Grid,
    cover: &[bool],
    frame: Option<&Frame>,
    whole_keepout: bool,
) -> Vec<[String; 2]> {
    let m = &doc.metrics;
    let mut rows = Rows::default();
    rows.add(
        "planner",
        format!("{} ({}-connected)", doc.planner, doc.connectivity),
    );
    rows.add("options", options_text(&doc.options));
    rows.add("start", format!("{}", doc.start));
    rows.add(
        "length",
        format!("{:.3} over {} steps", m.total_path, m.steps),
    );
    rows.add("lower bound", format!("{}", m.lower_bound));
    rows.add("length / LB", format!("{:.3}", m.length_over_lower_bound));
    let (c, t) = cover_and_transit(&doc.path, cover);
    rows.add("cover", format!("length {c:.3}"));
    rows.add("transit", format!("length {t:.3}"));
    rows.add(
        "turns",
        format!("{} ({:.0} degrees)", m.turns, m.turn_degrees),
    );
    rows.add("revisits", format!("{}", m.revisits));
    let what = match doc.zones.as_ref().and_then(|z| z.region.as_ref()) {
        Some(_) => "region cells",
        None => "free cells",
    };
    rows.add(
        "coverage",
        format!(
            "{:.2} % of {} reachable {what}",
            m.coverage_pct, m.reachable_cells
        ),
    );
    if doc.unreachable.count > 0 {
        rows.add(
            "unreachable",
            format!("{} free cells", doc.unreachable.count),
        );
    }
    if let Some(z) = &doc.zones {
        zone_rows(&mut rows, z, whole_keepout);
    }
    if m.collisions > 0 {
        rows.add("collisions", format!("{}", m.collisions));
    }
    map_rows(&mut rows, grid, frame);
    rows.add("validator", doc.validation.clone());
    rows.0
}

/// The metrics panel of a team plan: the team's figures, then a line per robot.
fn team_metric_rows(
    doc: &TeamDocument,
    grid: &Grid,
    frame: Option<&Frame>,
    whole_keepout: bool,
) -> Vec<[String; 2]> {
    let mut rows = Rows::default();
    let k = doc.robots.len();
    rows.add(
        "planner",
        format!(
            "{} ({}-connected), {k} robot{}",
            doc.planner,
            doc.connectivity,
            if k == 1 { "" } else { "s" }
        ),
    );
    rows.add("options", options_text(&doc.options));
    let longest = doc
        .robots
        .iter()
        .enumerate()
        .max_by(|(a, x), (b, y)| x.length.total_cmp(&y.length).then(b.cmp(a)))
        .map_or(0, |(i, _)| i);
    rows.add(
        "makespan",
        format!(
            "{:.3} (robot {longest}), {} steps",
            doc.makespan, doc.makespan_steps
        ),
    );
    let b = &doc.lower_bound;
    rows.add(
        "lower bound",
        format!(
            "{} (cells term {}, distance term {:.3})",
            number(b.value),
            number(b.cells_term),
            b.distance_term
        ),
    );
    rows.add("makespan / LB", format!("{:.3}", doc.makespan_over_bound));
    rows.add(
        "total",
        format!("length {:.3} over {k} walks", doc.total_length),
    );
    for (i, r) in doc.robots.iter().enumerate() {
        rows.add(
            format!("robot {i}"),
            format!(
                "length {:.3} over {} steps, {} turns, {} cells covered (area {}), start {}",
                r.length, r.steps, r.turns, r.cells_covered, r.area_cells, r.start
            ),
        );
    }
    rows.add(
        "conflicts",
        format!(
            "{} vertex conflicts at unit speed (counted, not avoided)",
            doc.vertex_conflicts
        ),
    );
    if !doc.unreachable.is_empty() {
        rows.add(
            "unreachable",
            format!("{} free cells no start reaches", doc.unreachable.len()),
        );
    }
    if doc.keepout.is_some() {
        let z = ZoneRuns {
            region: None,
            keepout: doc.keepout.clone(),
            stay_inside: false,
        };
        zone_rows(&mut rows, &z, whole_keepout);
    }
    map_rows(&mut rows, grid, frame);
    rows.add("validator", doc.validation.clone());
    rows.0
}

/// A whole number without decimals, else with three.
fn number(x: f64) -> String {
    if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.3}")
    }
}

/// The planning options in one line.
fn options_text(o: &PlanOptions) -> String {
    let heuristic = serde_json::to_value(o.heuristic)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default();
    let mut text = format!(
        "effort {}, turn weight {}, heuristic {heuristic}",
        o.effort, o.turn_weight
    );
    if o.return_home {
        text.push_str(", return home");
    }
    if let Some(e) = o.end.filter(|_| !o.return_home) {
        let _ = write!(text, ", end {e}");
    }
    text
}

/// The walked lengths of the cover steps and of the transit steps.
fn cover_and_transit(path: &[Cell], cover: &[bool]) -> (f64, f64) {
    let (mut c, mut t) = (0.0, 0.0);
    for (k, w) in path.windows(2).enumerate() {
        let d = w[0].euclidean(w[1]);
        if cover[k + 1] { c += d } else { t += d }
    }
    (c, t)
}

/// The zones' rows: their sizes and, when the keep-out is drawn whole, why.
fn zone_rows(rows: &mut Rows, z: &ZoneRuns, whole_keepout: bool) {
    let count = |runs: &Option<Vec<[u32; 3]>>| {
        runs.as_ref().map(|r| {
            r.iter()
                .map(|&[_, a, b]| u64::from(b.saturating_sub(a)) + 1)
                .sum::<u64>()
        })
    };
    let mut parts = Vec::new();
    if let Some(n) = count(&z.region) {
        let inside = if z.stay_inside {
            ", transit inside it"
        } else {
            ""
        };
        parts.push(format!("region {n} cells{inside}"));
    }
    if let Some(n) = count(&z.keepout) {
        parts.push(format!("keep-out {n} cells"));
    }
    rows.add("zones", parts.join("; "));
    if whole_keepout {
        rows.add(
            "note",
            "the map under the keep-out is not in the plan: the keep-out is drawn whole (give the map to draw it)",
        );
    }
}

/// The map's size and frame.
fn map_rows(rows: &mut Rows, grid: &Grid, frame: Option<&Frame>) {
    rows.add(
        "map",
        format!(
            "{} x {}, {} free",
            grid.rows(),
            grid.cols(),
            grid.free_count()
        ),
    );
    if let Some(f) = frame {
        rows.add(
            "frame",
            format!(
                "{} m per cell, origin ({}, {}, {})",
                f.resolution_m, f.origin[0], f.origin[1], f.origin[2]
            ),
        );
    }
}

/// The map as bits or as runs of free cells, whichever is shorter.
fn encode_grid(grid: &Grid) -> Encoded {
    let mut bits = vec![0u8; grid.len().div_ceil(8)];
    let mut free_runs: Vec<(usize, usize)> = Vec::new();
    for i in 0..grid.len() {
        if grid.is_free_index(i) {
            bits[i / 8] |= 1 << (i % 8);
            match free_runs.last_mut() {
                Some((a, n)) if *a + *n == i => *n += 1,
                _ => free_runs.push((i, 1)),
            }
        }
    }
    let runs = index_runs(&free_runs);
    if runs.len() < bits.len() {
        Encoded {
            enc: "runs",
            data: base64(&runs),
        }
    } else {
        Encoded {
            enc: "bits",
            data: base64(&bits),
        }
    }
}

/// Sorted distinct indices as runs `(first, length)`.
fn runs_of_indices(sorted: &[usize]) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for &i in sorted {
        match out.last_mut() {
            Some((a, n)) if *a + *n == i => *n += 1,
            _ => out.push((i, 1)),
        }
    }
    out
}

/// Runs `(first, length)` in increasing order as varint pairs (skipped, length).
fn index_runs(runs: &[(usize, usize)]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut at = 0;
    for &(a, n) in runs {
        varint(&mut out, a.saturating_sub(at) as u64);
        varint(&mut out, n as u64);
        at = a + n;
    }
    out
}

/// Alternating run lengths of `false` and `true`, starting with `false`.
fn encode_flags(flags: &[bool]) -> Vec<u8> {
    let mut out = Vec::new();
    let (mut want, mut n) = (false, 0u64);
    for &f in flags {
        if f != want {
            varint(&mut out, n);
            want = f;
            n = 0;
        }
        n += 1;
    }
    varint(&mut out, n);
    out
}

/// The code of a one-cell step (east = 0, then clockwise on screen), if it is one.
fn step_code(a: Cell, b: Cell) -> Option<u64> {
    let dr = i64::from(b.row) - i64::from(a.row);
    let dc = i64::from(b.col) - i64::from(a.col);
    Some(match (dr, dc) {
        (0, 1) => 0,
        (1, 1) => 1,
        (1, 0) => 2,
        (1, -1) => 3,
        (0, -1) => 4,
        (-1, -1) => 5,
        (-1, 0) => 6,
        (-1, 1) => 7,
        _ => return None,
    })
}

/// The walk as runs of step codes, with jumps (a planner's straight transitions, or a
/// cell repeated) spelled out.
fn encode_walk(path: &[Cell]) -> Vec<u8> {
    let mut out = Vec::with_capacity(path.len() / 2 + 16);
    let mut run: Option<(u64, u64)> = None;
    let flush = |out: &mut Vec<u8>, run: &mut Option<(u64, u64)>| {
        if let Some((code, n)) = run.take() {
            varint(out, n * 16 + code);
        }
    };
    for w in path.windows(2) {
        match step_code(w[0], w[1]) {
            Some(code) => match &mut run {
                Some((c, n)) if *c == code => *n += 1,
                _ => {
                    flush(&mut out, &mut run);
                    run = Some((code, 1));
                }
            },
            None => {
                flush(&mut out, &mut run);
                varint(&mut out, 16 + 8);
                let dr = i64::from(w[1].row) - i64::from(w[0].row);
                let dc = i64::from(w[1].col) - i64::from(w[0].col);
                varint(&mut out, zigzag(dr));
                varint(&mut out, zigzag(dc));
            }
        }
    }
    flush(&mut out, &mut run);
    out
}

fn zigzag(v: i64) -> u64 {
    ((v << 1) ^ (v >> 63)) as u64
}

fn varint(out: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        out.push((v as u8 & 0x7f) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

/// Standard base64 with padding.
fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                s.push(char::from(ABC[(n >> (18 - 6 * k)) as usize & 63]));
            } else {
                s.push('=');
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unbase64(s: &str) -> Vec<u8> {
        const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut out = Vec::new();
        let (mut acc, mut bits) = (0u32, 0);
        for ch in s.bytes().filter(|&b| b != b'=') {
            let v = ABC.iter().position(|&a| a == ch).unwrap() as u32;
            acc = (acc << 6) | v;
            bits += 6;
            if bits >= 8 {
                bits -= 8;
                out.push((acc >> bits) as u8);
            }
        }
        out
    }

    fn unvarints(b: &[u8]) -> Vec<u64> {
        let mut out = Vec::new();
        let (mut x, mut shift) = (0u64, 0);
        for &byte in b {
            x |= u64::from(byte & 0x7f) << shift;
            shift += 7;
            if byte & 0x80 == 0 {
                out.push(x);
                x = 0;
                shift = 0;
            }
        }
        out
    }

    #[test]
    fn base64_matches_the_standard() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
        let all: Vec<u8> = (0..=255).collect();
        assert_eq!(unbase64(&base64(&all)), all);
    }

    #[test]
    fn varints_and_zigzag() {
        let mut b = Vec::new();
        for v in [0, 1, 127, 128, 300, u64::from(u32::MAX)] {
            varint(&mut b, v);
        }
        assert_eq!(unvarints(&b), [0, 1, 127, 128, 300, u64::from(u32::MAX)]);
        assert_eq!([0, -1, 1, -2, 2].map(zigzag), [0, 1, 2, 3, 4]);
    }

    /// Decode a walk the way the viewer does.
    fn decode_walk(start: Cell, b: &[u8]) -> Vec<Cell> {
        const DR: [i64; 8] = [0, 1, 1, 1, 0, -1, -1, -1];
        const DC: [i64; 8] = [1, 1, 0, -1, -1, -1, 0, 1];
        let v = unvarints(b);
        let (mut r, mut c) = (i64::from(start.row), i64::from(start.col));
        let mut out = vec![start];
        let mut k = 0;
        let unzig = |z: u64| ((z >> 1) as i64) ^ -((z & 1) as i64);
        while k < v.len() {
            let (code, n) = ((v[k] % 16) as usize, v[k] / 16);
            k += 1;
            if code < 8 {
                for _ in 0..n {
                    r += DR[code];
                    c += DC[code];
                    out.push(Cell::new(r as u32, c as u32));
                }
            } else {
                r += unzig(v[k]);
                c += unzig(v[k + 1]);
                k += 2;
                out.push(Cell::new(r as u32, c as u32));
            }
        }
        out
    }

    #[test]
    fn walks_round_trip_with_jumps() {
        let c = |r, c| Cell::new(r, c);
        let path = vec![
            c(5, 5),
            c(5, 6),
            c(5, 7),
            c(6, 8),
            c(6, 8),
            c(2, 1),
            c(1, 0),
            c(0, 0),
            c(0, 1),
        ];
        let enc = encode_walk(&path);
        assert_eq!(decode_walk(path[0], &enc), path);
        // a straight run of 1000 steps is two bytes
        let line: Vec<Cell> = (0..=1000).map(|k| c(3, k)).collect();
        assert_eq!(encode_walk(&line).len(), 2);
    }

    #[test]
    fn flags_and_runs() {
        let f = [true, true, false, true];
        assert_eq!(unvarints(&encode_flags(&f)), [0, 2, 1, 1]);
        assert_eq!(unvarints(&encode_flags(&[])), [0]);
        assert_eq!(
            unvarints(&index_runs(&runs_of_indices(&[3, 4, 5, 9]))),
            [3, 3, 3, 1]
        );
        assert!(cover_flags(&[[0, 2], [2, 3]], 5).is_err());
        assert!(cover_flags(&[[0, 5]], 5).is_err());
        assert_eq!(
            cover_flags(&[[1, 1], [3, 4]], 5).unwrap(),
            [false, true, false, true, true]
        );
    }

    #[test]
    fn the_grid_takes_the_shorter_encoding() {
        let open = Grid::from_ascii(&format!("{}\n", ".".repeat(200)).repeat(50)).unwrap();
        assert_eq!(encode_grid(&open).enc, "runs");
        let checker: String = (0..20)
            .map(|r| {
                (0..20)
                    .map(|c| if (r + c) % 2 == 0 { '.' } else { '#' })
                    .collect::<String>()
                    + "\n"
            })
            .collect();
        assert_eq!(
            encode_grid(&Grid::from_ascii(&checker).unwrap()).enc,
            "bits"
        );
    }

    /// The data block of a page, as JSON.
    fn data_of(page: &str) -> serde_json::Value {
        let open = "<script id=\"boustro-data\" type=\"application/json\">";
        let at = page.find(open).unwrap() + open.len();
        let len = page[at..].find("</script>").unwrap();
        serde_json::from_str(&page[at..at + len]).unwrap()
    }

    /// The area label of every cell (0 for blocked cells and cells of no area), from
    /// the pairs (label, cells) over the free cells.
    fn decode_areas(grid: &Grid, b: &[u8]) -> Vec<u64> {
        let mut free = (0..grid.len()).filter(|&k| grid.is_free_index(k));
        let mut out = vec![0; grid.len()];
        for pair in unvarints(b).chunks(2) {
            for _ in 0..pair[1] {
                out[free.next().unwrap()] = pair[0];
            }
        }
        assert!(free.next().is_none(), "the areas end before the free cells");
        out
    }

    #[test]
    fn a_team_page_holds_every_robot_walk_area_and_colour() {
        use crate::team::{TeamOptions, plan_team};
        let grid = Grid::from_ascii("........\n.##.....\n........\n.....#..").unwrap();
        let starts = [Cell::new(0, 0), Cell::new(3, 7), Cell::new(2, 3)];
        let team = plan_team(&grid, &starts, &TeamOptions::default()).unwrap();
        let page = team_html(&grid, &team, &HtmlOptions::default());
        assert!(page.contains("<title>Boustro team plan</title>"));
        let d = data_of(&page);
        // the team's walks replace the single walk's fields
        assert!(d.get("walk").is_none() && d.get("cells").is_none());
        let robots = d["robots"].as_array().unwrap();
        assert_eq!(robots.len(), 3);
        let areas = decode_areas(&grid, &unbase64(d["areas"].as_str().unwrap()));
        for (i, (r, p)) in robots.iter().zip(&team.robots).enumerate() {
            let cells = &p.path.cells;
            assert_eq!(r["cells"], cells.len());
            assert_eq!(r["start"], serde_json::json!([cells[0].row, cells[0].col]));
            let end = cells[cells.len() - 1];
            assert_eq!(r["end"], serde_json::json!([end.row, end.col]));
            let walk = unbase64(r["walk"].as_str().unwrap());
            assert_eq!(decode_walk(cells[0], &walk), *cells, "robot {i}");
            let cover = unbase64(r["cover"].as_str().unwrap());
            assert_eq!(cover, encode_flags(&p.cover_flags(&grid)), "robot {i}");
            let want: Vec<usize> = (0..grid.len())
                .filter(|&k| team.split.area_of[k] == i as u32)
                .collect();
            let area: Vec<usize> = (0..grid.len())
                .filter(|&k| areas[k] == i as u64 + 1)
                .collect();
            assert_eq!(area, want, "robot {i}'s area");
            let (colour, tint) = robot_colours(i);
            assert_eq!(
                (r["colour"].as_str(), r["tint"].as_str()),
                (Some(colour.as_str()), Some(tint.as_str()))
            );
        }
        // the metrics panel: the makespan, its bound, the total, a line per robot
        let labels: Vec<&str> = d["metrics"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m[0].as_str().unwrap())
            .collect();
        for want in [
            "makespan",
            "lower bound",
            "makespan / LB",
            "total",
            "robot 0",
            "robot 1",
            "robot 2",
        ] {
            assert!(labels.contains(&want), "no {want:?} in {labels:?}");
        }
        // a single plan's page keeps its walk at the top level
        let one = plan_html(&grid, &team.robots[0], &HtmlOptions::default());
        let d1 = data_of(&one);
        assert!(d1.get("robots").is_none() && d1.get("walk").is_some());
    }

    #[test]
    fn a_bad_team_document_names_its_robot() {
        use crate::team::{TeamOptions, plan_team};
        let grid = Grid::from_ascii("......\n......").unwrap();
        let team = plan_team(
            &grid,
            &[Cell::new(0, 0), Cell::new(1, 5)],
            &TeamOptions::default(),
        )
        .unwrap();
        let doc = TeamDocument::new(&grid, &team, &team.validate(&grid), None);
        let opts = HtmlOptions::default();
        let mut bad = doc.clone();
        bad.robots[1].path[0] = Cell::new(0, 1);
        let e = team_document_html(&bad, Some(&grid), &opts).unwrap_err();
        assert!(matches!(&e, HtmlError::Robot { robot: 1, .. }), "{e}");
        assert!(
            e.to_string()
                .starts_with("robot 1: the plan's path begins at"),
            "{e}"
        );
        let mut bad = doc.clone();
        bad.robots[0].area.push([0, 0, 9]);
        let e = team_document_grid(&bad, u64::MAX).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("robot 0: area run (row 0, columns 0-9)"),
            "{e}"
        );
        let mut bad = doc;
        bad.robots.clear();
        assert_eq!(
            team_document_html(&bad, Some(&grid), &opts),
            Err(HtmlError::NoRobots)
        );
    }

    #[test]
    fn the_template_has_its_marks_once() {
        assert_eq!(TEMPLATE.matches(DATA_MARK).count(), 1);
        assert_eq!(TEMPLATE.matches(TITLE_MARK).count(), 2);
        // a title holding a mark is not filled again
        let page = fill("__BOUSTRO_DATA__", "[]");
        assert_eq!(page.matches(DATA_MARK).count(), 2);
        assert!(!page.contains(TITLE_MARK));
    }
}

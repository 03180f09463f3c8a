//! One self-contained, interactive HTML page of a plan ([`plan_html`], [`document_html`])
//! or of a team plan ([`team_html`], [`team_document_html`]: every robot's walk in its
//! colour, all moving together one step a tick).
//!
//! The page needs nothing but a browser: no network, no CDN. It holds one JSON block of
//! compactly encoded data and a viewer (`viewer.html` in this directory, included at build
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
//!
//! One file a part: this one the public functions, their options and errors and the
//! page's assembly; `page.rs` the data the viewer reads and what both pages share;
//! `single.rs` a single plan's data and metrics; `team.rs` a team's; `encode.rs` the
//! encodings; `tests.rs` their tests.

mod encode;
mod page;
mod single;
mod team;

use crate::output::json::PlanDocument;
use crate::output::team::TeamDocument;
use crate::plan::Plan;
use crate::team::TeamPlan;
use boustro_grid::{Cell, Grid, GridError};
use boustro_io::MapMeta;
use page::{PageData, outside_grid};
use single::page_data;
use team::{area_runs, team_page_data};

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

#[cfg(test)]
mod tests;

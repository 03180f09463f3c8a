//! The data the viewer reads, and the parts both pages share: the walk, the shaded
//! cells, the map frame and the metrics panel's common rows.

use super::HtmlError;
use super::HtmlOptions;
use super::encode::{Encoded, base64, encode_flags, encode_walk, index_runs, runs_of_indices};
use super::team::RobotData;
use crate::Zones;
use crate::output::json::ZoneRuns;
use crate::output::{ZoneShade, zone_runs_of};
use crate::plan::PlanOptions;
use boustro_grid::{Cell, Grid};
use serde::Serialize;
use std::fmt::Write as _;

/// The map frame.
#[derive(Serialize)]
pub(super) struct Frame {
    pub(super) resolution_m: f64,
    pub(super) origin: [f64; 3],
}

/// Everything the viewer reads.
#[derive(Serialize)]
pub(super) struct PageData {
    /// The format of this block.
    pub(super) format: u32,
    pub(super) rows: u32,
    pub(super) cols: u32,
    pub(super) connectivity: u32,
    pub(super) grid: Encoded,
    pub(super) unreachable: String,
    pub(super) keepout: String,
    pub(super) outside: String,
    /// One walk (its fields at the top level), or a team's (`robots`).
    #[serde(flatten)]
    pub(super) walks: Walks,
    pub(super) frame: Option<Frame>,
    pub(super) planner: String,
    /// The metrics panel, `[label, value]`.
    pub(super) metrics: Vec<[String; 2]>,
}

/// The walks of a page.
#[derive(Serialize)]
#[serde(untagged)]
pub(super) enum Walks {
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
pub(super) struct WalkData {
    pub(super) start: [u32; 2],
    pub(super) end: [u32; 2],
    /// Cells in the walk (steps + 1).
    pub(super) cells: usize,
    pub(super) walk: String,
    pub(super) cover: String,
}

/// The shaded cells of a page, encoded, and whether the keep-out is drawn whole.
pub(super) struct Shades {
    pub(super) unreachable: String,
    pub(super) keepout: String,
    pub(super) outside: String,
    pub(super) whole_keepout: bool,
}

/// The map must be the size the plan was made for.
pub(super) fn check_size(grid: &Grid, rows: u32, cols: u32) -> Result<(), HtmlError> {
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

pub(super) fn outside_grid(grid: &Grid, what: &'static str, index: usize, cell: Cell) -> HtmlError {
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
pub(super) fn walk_data(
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

/// The unreachable, keep-out and outside-region cells of a page. On a grid rebuilt from
/// a document (`rebuilt`) the keep-out was blocked for the planner, so all of it is
/// drawn, and with `stay_inside` everything outside the region is shaded.
pub(super) fn shades(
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
pub(super) fn frame_of(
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
pub(super) fn cover_flags(runs: &[[usize; 2]], len: usize) -> Result<Vec<bool>, HtmlError> {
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
pub(super) struct Rows(pub(super) Vec<[String; 2]>);

impl Rows {
    pub(super) fn add(&mut self, label: impl Into<String>, value: impl Into<String>) {
        self.0.push([label.into(), value.into()]);
    }
}

/// The planning options in one line.
pub(super) fn options_text(o: &PlanOptions) -> String {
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

/// The zones' rows: their sizes and, when the keep-out is drawn whole, why.
pub(super) fn zone_rows(rows: &mut Rows, z: &ZoneRuns, whole_keepout: bool) {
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
pub(super) fn map_rows(rows: &mut Rows, grid: &Grid, frame: Option<&Frame>) {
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

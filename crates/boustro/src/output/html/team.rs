//! A team's page: its robots, their areas and the team's metrics panel.

use super::HtmlError;
use super::HtmlOptions;
use super::encode::{base64, encode_grid, varint};
use super::page::{
    Frame, PageData, Rows, WalkData, Walks, check_size, frame_of, map_rows, options_text, shades,
    walk_data, zone_rows,
};
use crate::output::json::ZoneRuns;
use crate::output::team::{RobotRecord, TeamDocument, robot_colours};
use boustro_grid::Grid;
use serde::Serialize;

/// One robot of a team: its walk and its colours (strong: the walk; light: its area).
#[derive(Serialize)]
pub(super) struct RobotData {
    #[serde(flatten)]
    pub(super) walk: WalkData,
    pub(super) colour: String,
    pub(super) tint: String,
}

/// The team page's data; `rebuilt`: `grid` comes from the document's areas.
pub(super) fn team_page_data(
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
pub(super) fn area_runs(grid: &Grid, runs: &[[u32; 3]]) -> Result<Vec<(usize, usize)>, HtmlError> {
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

//! A single plan's page: its data and its metrics panel.

use super::HtmlError;
use super::HtmlOptions;
use super::encode::encode_grid;
use super::page::{
    Frame, PageData, Rows, Walks, check_size, frame_of, map_rows, options_text, shades, walk_data,
    zone_rows,
};
use crate::output::json::PlanDocument;
use boustro_grid::{Cell, Grid};

/// The page's data; `rebuilt`: `grid` comes from the document's segments, so keep-out
/// cells are blocked in it whatever the map holds.
pub(super) fn page_data(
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

/// The walked lengths of the cover steps and of the transit steps.
fn cover_and_transit(path: &[Cell], cover: &[bool]) -> (f64, f64) {
    let (mut c, mut t) = (0.0, 0.0);
    for (k, w) in path.windows(2).enumerate() {
        let d = w[0].euclidean(w[1]);
        if cover[k + 1] { c += d } else { t += d }
    }
    (c, t)
}

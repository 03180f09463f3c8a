//! Raster zone masks: a ROS YAML mask (its own resolution and origin, resampled onto the
//! map grid by geometry) and a plain PNG/PGM image of the map's size, classified as
//! map_server would (marked = occupied).

use super::{
    CellMask, ZoneKind, cannot_read, check_meta, local_m, map_extent, open_cells, snap, zone_err,
};
use crate::load::{Format, LoadOptions, UnknownCells, load};
use crate::raster::read_raster;
use crate::ros::{Occupancy, RosMapInfo, RosMode};
use crate::{LoadError, MapMeta};
use boustro_grid::{Cell, Grid};
use std::ops::Range;
use std::path::Path;

/// A reader's error with the zone's wording when a file (the mask or its image, named in
/// the error) cannot be read; other errors as they are.
fn unreadable(kind: ZoneKind, what: &'static str) -> impl Fn(LoadError) -> LoadError {
    move |e| match e {
        LoadError::Io { path, source } => cannot_read(&path, kind, &source, what),
        other => other,
    }
}

/// A `.yaml` zone: the ROS mask read like a map and resampled onto the map grid.
pub(super) fn zone_from_yaml(
    path: &Path,
    kind: ZoneKind,
    rows: u32,
    cols: u32,
    meta: &MapMeta,
) -> Result<CellMask, LoadError> {
    check_meta(path, meta)?;
    let opts = LoadOptions {
        format: Some(Format::Ros),
        // marked = occupied: unknown pixels are not marked
        unknown: UnknownCells::Free,
        ..LoadOptions::default()
    };
    let mask_map = load(path, &opts).map_err(unreadable(kind, "ROS YAML mask"))?;
    let mmeta = mask_map.meta.unwrap_or(*meta);
    let turn = angle_between(mmeta.origin[2], meta.origin[2]);
    if turn.abs() > 1e-9 {
        return Err(zone_err(
            path,
            format!(
                "the mask's frame is rotated by {:.3} degrees from the map's (origin yaw {} rad, the map's {} rad), so it cannot be resampled onto the map grid (expected a mask with the same origin yaw as the map)",
                turn.to_degrees(),
                mmeta.origin[2],
                meta.origin[2]
            ),
        ));
    }
    let grid = &mask_map.grid;
    let marked = grid.rows() as u64 * grid.cols() as u64 - grid.free_count() as u64;
    let out = resample(grid, &mmeta, meta, rows, cols, kind);
    let extents = || {
        format!(
            "the mask {} and the map {}",
            map_extent(&mmeta, grid.rows(), grid.cols()),
            map_extent(meta, rows, cols)
        )
    };
    check_marked(path, kind, marked, &out, extents)?;
    Ok(out)
}

fn check_marked(
    path: &Path,
    kind: ZoneKind,
    marked: u64,
    out: &CellMask,
    extents: impl Fn() -> String,
) -> Result<(), LoadError> {
    if out.count() > 0 {
        return Ok(());
    }
    match (kind, marked) {
        (ZoneKind::Region, 0) => Err(zone_err(
            path,
            "empty region: the mask marks no pixel (expected occupied pixels, black with `negate: 0`, where the robot should cover)",
        )),
        (ZoneKind::Region, n) => Err(zone_err(
            path,
            format!(
                "empty region: none of the mask's {n} marked pixels holds a map cell centre; {} (expected a mask over the map)",
                extents()
            ),
        )),
        (ZoneKind::Keepout | ZoneKind::Covered, 0) => Ok(()),
        (ZoneKind::Covered, n) => Err(zone_err(
            path,
            format!(
                "none of the covered mask's {n} marked pixels holds a map cell centre; {} (expected a mask over the map)",
                extents()
            ),
        )),
        (ZoneKind::Keepout, n) => Err(zone_err(
            path,
            format!(
                "all {n} marked pixels of the keep-out mask lie outside the map; {} (expected a mask over the map)",
                extents()
            ),
        )),
    }
}

/// `a - b` in `(-pi, pi]`.
fn angle_between(a: f64, b: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let d = (a - b).rem_euclid(tau);
    if d > std::f64::consts::PI { d - tau } else { d }
}

/// Resample the blocked (= marked) cells of `mask` in frame `mmeta` onto the map grid of
/// `rows x cols` in frame `meta` (same yaw). Region: a map cell is marked when its centre
/// lies in a marked mask cell (half-open cells); keep-out: when its square overlaps one
/// with positive area.
fn resample(
    mask: &Grid,
    mmeta: &MapMeta,
    meta: &MapMeta,
    rows: u32,
    cols: u32,
    kind: ZoneKind,
) -> CellMask {
    let mut out = CellMask::new(rows, cols);
    let (mrows, mcols) = (mask.rows(), mask.cols());
    // the mask's origin in the map's local axes, metres
    let (dx, dy) = local_m(meta, mmeta.origin[0], mmeta.origin[1]);
    let (res, mres) = (meta.resolution_m, mmeta.resolution_m);
    match kind {
        ZoneKind::Region | ZoneKind::Covered => {
            // mask column of each map column's centre, mask row of each map row's centre
            let lookup = |centre_m: f64, offset: f64, n: u32| -> Option<u32> {
                let i = ((centre_m - offset) / mres).floor();
                (i >= 0.0 && i < n as f64).then_some(i as u32)
            };
            let mcol: Vec<Option<u32>> = (0..cols)
                .map(|c| lookup((c as f64 + 0.5) * res, dx, mcols))
                .collect();
            for r in 0..rows {
                let up = (rows - 1 - r) as f64;
                let Some(mup) = lookup((up + 0.5) * res, dy, mrows) else {
                    continue;
                };
                let mr = mrows - 1 - mup;
                for (c, mc) in mcol.iter().enumerate() {
                    let marked = mc.is_some_and(|mc| !mask.is_free(Cell::new(mr, mc)));
                    if marked {
                        out.set(Cell::new(r, c as u32), true);
                    }
                }
            }
        }
        ZoneKind::Keepout => {
            // the map cells (open squares) each mask column and row overlaps
            let span = |i: u32, offset: f64, n: u32| -> Range<u32> {
                let lo = snap((offset + i as f64 * mres) / res);
                let hi = snap((offset + (i as f64 + 1.0) * mres) / res);
                if hi > lo { open_cells(lo, hi, n) } else { 0..0 }
            };
            let col_span: Vec<Range<u32>> = (0..mcols).map(|c| span(c, dx, cols)).collect();
            for mr in 0..mrows {
                let ups = span(mrows - 1 - mr, dy, rows);
                if ups.is_empty() {
                    continue;
                }
                for (mc, cs) in col_span.iter().enumerate() {
                    if cs.is_empty() || mask.is_free(Cell::new(mr, mc as u32)) {
                        continue;
                    }
                    for up in ups.clone() {
                        for c in cs.clone() {
                            out.set(Cell::new(rows - 1 - up, c), true);
                        }
                    }
                }
            }
        }
    }
    out
}

/// A `.png`/`.pgm` zone: one pixel per map cell.
pub(super) fn zone_from_image(
    path: &Path,
    kind: ZoneKind,
    rows: u32,
    cols: u32,
) -> Result<CellMask, LoadError> {
    let raster =
        read_raster(path, Grid::DEFAULT_CELL_LIMIT).map_err(unreadable(kind, "PNG or PGM mask"))?;
    if raster.width != cols || raster.height != rows {
        return Err(zone_err(
            path,
            format!(
                "the {} mask is {} x {} pixels (width x height) but the map is {cols} x {rows} cells (expected a plain image of exactly the map's size, or a ROS YAML mask with its own resolution and origin)",
                kind.name(),
                raster.width,
                raster.height
            ),
        ));
    }
    // map_server's defaults for an image without a YAML
    let info = RosMapInfo {
        image: path.to_path_buf(),
        resolution: 1.0,
        origin: [0.0; 3],
        negate: false,
        occupied_thresh: 0.65,
        free_thresh: 0.25,
        mode: RosMode::Trinary,
    };
    let cells: Vec<bool> = raster
        .pixels()
        .map(|(colour, alpha)| {
            info.classify(info.pixel_mean(colour, alpha), alpha) == Occupancy::Occupied
        })
        .collect();
    let out = CellMask::from_cells(rows, cols, cells).ok_or_else(|| {
        zone_err(
            path,
            "the decoded pixels do not match the image size (expected a complete image)",
        )
    })?;
    let marked = out.count() as u64;
    check_marked(path, kind, marked, &out, String::new)?;
    Ok(out)
}

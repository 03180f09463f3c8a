//! Checked polygons onto the map grid: corners from map-frame metres to the map's local
//! axes in cells, then per-row scanline filling of the cell centres inside (even-odd) and,
//! for keep-out, the cells whose open squares an edge passes through (the [module
//! docs](super) say why these two give "square overlaps the interior").

use super::geojson::{Polygon, ring_name};
use super::{CellMask, ZoneKind, local_m, open_cells, snap, zone_err};
use crate::{LoadError, MapMeta};
use boustro_grid::Cell;
use std::path::Path;

/// Local coordinates (in cells) farther than this from the map origin are refused.
const MAX_CELL_COORD: f64 = 1e9;

/// A point in the map's local axes, in cells: `u` along the columns from the map's left
/// edge, `w` up from its bottom edge.
#[derive(Clone, Copy, Debug)]
pub(super) struct Pt {
    u: f64,
    w: f64,
}

/// Map-frame metres to the map's local axes in cells.
fn local_cells(meta: &MapMeta, x: f64, y: f64) -> (f64, f64) {
    let (lx, ly) = local_m(meta, x, y);
    (lx / meta.resolution_m, ly / meta.resolution_m)
}

/// The rings of `p` in the map's local axes, in cells (corners snapped onto nearby cell
/// lines); an error for a corner absurdly far from the map.
pub(super) fn polygon_cells(
    path: &Path,
    meta: &MapMeta,
    p: &Polygon,
) -> Result<Vec<Vec<Pt>>, LoadError> {
    p.rings
        .iter()
        .enumerate()
        .map(|(r, ring)| {
            ring.iter()
                .enumerate()
                .map(|(i, &(x, y))| to_cells(path, meta, p, r, i, x, y))
                .collect()
        })
        .collect()
}

fn to_cells(
    path: &Path,
    meta: &MapMeta,
    p: &Polygon,
    r: usize,
    i: usize,
    x: f64,
    y: f64,
) -> Result<Pt, LoadError> {
    let (u, w) = local_cells(meta, x, y);
    if !(u.abs() <= MAX_CELL_COORD && w.abs() <= MAX_CELL_COORD) {
        return Err(zone_err(
            path,
            format!(
                "{}: corner {} ({x}, {y}) is more than {MAX_CELL_COORD:e} map cells from the map's origin (expected coordinates in the map frame's metres, near the map)",
                ring_name(&p.label, r),
                i + 1
            ),
        ));
    }
    Ok(Pt {
        u: snap(u),
        w: snap(w),
    })
}

/// The first column `c` in `0..=cols` whose centre `c + 0.5` is at or right of `x`
/// (`cols` if none is).
fn first_centre_at_or_after(x: f64, cols: u32) -> u32 {
    let n = cols as i64;
    let mut c = ((x - 0.5).ceil().clamp(-1.0, n as f64 + 1.0) as i64).clamp(0, n);
    while c > 0 && (c - 1) as f64 + 0.5 >= x {
        c -= 1;
    }
    while c < n && (c as f64 + 0.5) < x {
        c += 1;
    }
    c as u32
}

/// Fill the polygon of `rings` (cells, local axes) into `out`: the cells whose centres
/// are inside (even-odd), and for keep-out also the cells whose open squares an edge
/// passes through. Returns how many map cells the polygon touches (centre inside or an
/// edge through the open square, counted with repeats): 0 means it misses the map.
pub(super) fn rasterise(rings: &[Vec<Pt>], kind: ZoneKind, out: &mut CellMask) -> u64 {
    if out.rows == 0 || out.cols == 0 {
        return 0;
    }
    fill_centres(rings, out) + walk_edges(rings, kind, out)
}

/// Mark the cells whose centres are inside `rings` (even-odd), row by row from the edges'
/// crossings with the rows' centre lines; returns how many were marked (with repeats).
fn fill_centres(rings: &[Vec<Pt>], out: &mut CellMask) -> u64 {
    let (rows, cols) = (out.rows, out.cols);
    let mut touched = 0u64;
    let (wlo, whi) = rings
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.w), hi.max(p.w))
        });
    // row with up-index k has its centre line at w = k + 0.5
    let last = rows as i64 - 1;
    let k0 = ((wlo - 0.5).floor().clamp(-1.0, rows as f64) as i64).clamp(0, last);
    let k1 = ((whi - 0.5).ceil().clamp(-1.0, rows as f64) as i64).clamp(0, last);
    if k0 <= k1 {
        let mut crossings: Vec<Vec<f64>> = vec![Vec::new(); (k1 - k0 + 1) as usize];
        for ring in rings {
            for e in ring.windows(2) {
                let [a, b] = [e[0], e[1]];
                if a.w == b.w {
                    continue;
                }
                let (lo, hi) = (a.w.min(b.w), a.w.max(b.w));
                let ka = ((lo - 0.5).floor().clamp(-1.0, rows as f64) as i64).max(k0);
                let kb = ((hi - 0.5).ceil().clamp(-1.0, rows as f64) as i64).min(k1);
                for k in ka..=kb {
                    let v = k as f64 + 0.5;
                    if (a.w > v) != (b.w > v) {
                        let x = a.u + (v - a.w) * (b.u - a.u) / (b.w - a.w);
                        if let Some(list) = crossings.get_mut((k - k0) as usize) {
                            list.push(x);
                        }
                    }
                }
            }
        }
        for (i, xs) in crossings.iter_mut().enumerate() {
            xs.sort_by(f64::total_cmp);
            let row = (last - (k0 + i as i64)) as u32;
            for pair in xs.chunks_exact(2) {
                let c0 = first_centre_at_or_after(pair[0], cols);
                let c1 = first_centre_at_or_after(pair[1], cols);
                for c in c0..c1 {
                    out.set(Cell::new(row, c), true);
                }
                touched += (c1.max(c0) - c0) as u64;
            }
        }
    }
    touched
}

/// Count the cells whose open squares `(c, c+1) x (k, k+1)` an edge of `rings` passes
/// through, marking them for [`ZoneKind::Keepout`]; returns the count (with repeats).
fn walk_edges(rings: &[Vec<Pt>], kind: ZoneKind, out: &mut CellMask) -> u64 {
    let (rows, cols) = (out.rows, out.cols);
    let mut touched = 0u64;
    for ring in rings {
        for e in ring.windows(2) {
            let [a, b] = [e[0], e[1]];
            let (lo, hi) = (a.w.min(b.w), a.w.max(b.w));
            let strips = open_cells(lo, hi, rows);
            for k in strips {
                let (ua, ub) = if a.w == b.w {
                    (a.u, b.u)
                } else {
                    // the part of the edge with w in [k, k+1]
                    let at = |w: f64| {
                        if w == a.w {
                            a.u
                        } else if w == b.w {
                            b.u
                        } else {
                            a.u + (w - a.w) * (b.u - a.u) / (b.w - a.w)
                        }
                    };
                    (at((k as f64).max(lo)), at((k as f64 + 1.0).min(hi)))
                };
                let cs = open_cells(ua.min(ub), ua.max(ub), cols);
                touched += cs.len() as u64;
                if kind == ZoneKind::Keepout {
                    let row = rows - 1 - k;
                    for c in cs {
                        out.set(Cell::new(row, c), true);
                    }
                }
            }
        }
    }
    touched
}

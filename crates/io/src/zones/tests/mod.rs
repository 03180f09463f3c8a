//! Tests of the zone readers: GeoJSON examples and errors (`geojson.rs`), property tests
//! against brute-force definitions (`properties.rs`), raster masks and planned cells
//! (`raster.rs`); the helpers they share are here.

mod geojson;
mod properties;
mod raster;

use super::geojson::check_ring;
use super::*;
use crate::reduce::{ReduceOptions, reduce};
use boustro_grid::Grid;
use proptest::prelude::*;
use std::path::PathBuf;

type Ring = Vec<(f64, f64)>;

/// A unique folder per test, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(test: &str) -> Self {
        let d =
            std::env::temp_dir().join(format!("boustro-io-zones-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        TempDir(d)
    }
    fn file(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn ring_json(ring: &[(f64, f64)]) -> String {
    let pts: Vec<String> = ring
        .iter()
        .map(|(x, y)| format!("[{x:?}, {y:?}]"))
        .collect();
    format!("[{}]", pts.join(", "))
}

fn polygon_json(rings: &[Ring]) -> String {
    let rs: Vec<String> = rings.iter().map(|r| ring_json(r)).collect();
    format!(
        r#"{{"type": "Polygon", "coordinates": [{}]}}"#,
        rs.join(", ")
    )
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Ring {
    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]
}

fn geo(text: &str, kind: ZoneKind, rows: u32, cols: u32, meta: &MapMeta) -> CellMask {
    zone_from_geojson(text, Path::new("z.geojson"), kind, rows, cols, meta)
        .unwrap_or_else(|e| panic!("{e}"))
}

fn geo_err(text: &str, kind: ZoneKind, rows: u32, cols: u32, meta: &MapMeta) -> String {
    let e = zone_from_geojson(text, Path::new("z.geojson"), kind, rows, cols, meta)
        .expect_err("an error")
        .to_string();
    assert!(!e.contains('\n'), "one line: {e}");
    assert!(e.contains("expected"), "says what was expected: {e}");
    e
}

fn ascii(m: &CellMask) -> String {
    m.as_slice()
        .chunks(m.cols().max(1) as usize)
        .map(|r| {
            let mut s: String = r.iter().map(|&b| if b { '#' } else { '.' }).collect();
            s.push('\n');
            s
        })
        .collect()
}

/// Even-odd point in polygon (PNPOLY) over all rings.
fn inside(rings: &[Ring], x: f64, y: f64) -> bool {
    let mut inn = false;
    for ring in rings {
        for e in ring.windows(2) {
            let ((xi, yi), (xj, yj)) = (e[0], e[1]);
            if (yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi {
                inn = !inn;
            }
        }
    }
    inn
}

/// Whether the closed segment `ab` meets the open box `(x0, x1) x (y0, y1)`
/// (Liang-Barsky with strict bounds).
fn segment_meets_open_box(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> bool {
    let (mut t_in, mut t_out) = (f64::NEG_INFINITY, f64::INFINITY);
    for (p, d, lo, hi) in [(a.0, b.0 - a.0, x0, x1), (a.1, b.1 - a.1, y0, y1)] {
        if d == 0.0 {
            if !(p > lo && p < hi) {
                return false;
            }
        } else {
            let (ta, tb) = ((lo - p) / d, (hi - p) / d);
            t_in = t_in.max(ta.min(tb));
            t_out = t_out.min(ta.max(tb));
        }
    }
    t_in < t_out && t_in < 1.0 && t_out > 0.0
}

/// A star-shaped (so simple) polygon around `(cx, cy)`: corners at increasing angles.
fn star(cx: f64, cy: f64, radii: &[f64], phase: f64, jitter: &[f64]) -> Ring {
    let n = radii.len();
    let step = std::f64::consts::TAU / n as f64;
    let mut ring: Ring = radii
        .iter()
        .zip(jitter)
        .enumerate()
        .map(|(i, (&r, &j))| {
            let a = phase + (i as f64 + 0.4 * j) * step;
            (cx + r * a.cos(), cy + r * a.sin())
        })
        .collect();
    ring.push(ring[0]);
    ring
}

/// A star's radii, phase and angle jitters, as [`star_strategy`] draws them.
type Star = (Vec<f64>, f64, Vec<f64>);

/// A star polygon of `outer` (radii in cells) around the point `at` of a `rows x cols`
/// map (fractions of its width and height), with a star hole of `hole` (radii as
/// fractions of the smallest outer radius), in map-frame metres.
fn star_rings(
    meta: &MapMeta,
    rows: u32,
    cols: u32,
    at: (f64, f64),
    outer: &Star,
    hole: Option<&Star>,
) -> Vec<Ring> {
    let res = meta.resolution_m;
    let (cx, cy) = meta.local_to_map(at.0 * cols as f64 * res, at.1 * rows as f64 * res);
    let radii: Vec<f64> = outer.0.iter().map(|r| r * res).collect();
    let mut rings = vec![star(cx, cy, &radii, outer.1, &outer.2)];
    if let Some((hr, hp, hj)) = hole {
        let rmin = outer.0.iter().cloned().fold(f64::INFINITY, f64::min);
        let hr: Vec<f64> = hr.iter().map(|r| r * rmin * res).collect();
        rings.push(star(cx, cy, &hr, *hp, hj));
    }
    rings
}

/// Whether the unit square with lower-left corner `(u, k)` overlaps the interior of
/// `rings` (local axes, in cells), exactly: its centre is inside or an edge passes
/// through the open square.
fn square_overlaps(rings: &[Ring], u: f64, k: f64) -> bool {
    let open = (u, u + 1.0, k, k + 1.0);
    inside(rings, u + 0.5, k + 0.5)
        || rings.iter().any(|ring| {
            ring.windows(2)
                .any(|e| segment_meets_open_box(e[0], e[1], open))
        })
}

/// Whether one of 8 x 8 sample points spread over that square is inside `rings`.
fn square_sampled_inside(rings: &[Ring], u: f64, k: f64) -> bool {
    let at = |i: u32| (i as f64 + 0.5) / 8.0;
    (0..8).any(|i| (0..8).any(|j| inside(rings, u + at(i), k + at(j))))
}

fn star_strategy(
    n: std::ops::Range<usize>,
    radius: std::ops::Range<f64>,
) -> impl Strategy<Value = Star> {
    n.prop_flat_map(move |n| {
        (
            proptest::collection::vec(radius.clone(), n),
            0.0..std::f64::consts::TAU,
            proptest::collection::vec(-1.0..1.0f64, n),
        )
    })
}

/// A star polygon with its corners moved to the nearest multiple of half a cell, in a
/// frame where every coordinate is a dyadic number: every test is then exact, and
/// centres on edges, edges on cell boundaries and edges through cell corners happen
/// all the time.
fn lattice_polygon(rows: u32, cols: u32, meta: &MapMeta, at: (f64, f64), outer: &Star) -> Ring {
    let (cu, cw) = (at.0 * cols as f64, at.1 * rows as f64);
    let res = meta.resolution_m;
    star(cu, cw, &outer.0, outer.1, &outer.2)
        .into_iter()
        .map(|(u, w)| {
            let (u, w) = ((u * 2.0).round() / 2.0, (w * 2.0).round() / 2.0);
            (meta.origin[0] + u * res, meta.origin[1] + w * res)
        })
        .collect()
}

fn pgm(rows: u32, cols: u32, pixel: impl Fn(usize) -> u8) -> Vec<u8> {
    let mut bytes = format!("P5\n# zone\n{cols} {rows}\n255\n").into_bytes();
    bytes.extend((0..rows as usize * cols as usize).map(pixel));
    bytes
}

fn yaml(image: &str, res: f64, origin: [f64; 3], negate: u8) -> String {
    format!(
        "image: {image}\nresolution: {res}\norigin: [{}, {}, {}]\nnegate: {negate}\noccupied_thresh: 0.65\nfree_thresh: 0.25\n",
        origin[0], origin[1], origin[2]
    )
}

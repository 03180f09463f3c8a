//! `boustro plan` with zones (issue #14) on a small ROS map built in a temporary folder:
//! a GeoJSON region and the raster mask of the same polygon plan the same walk; a
//! GeoJSON keep-out strip is never entered (checked against this file's own
//! rectangle-versus-cell overlap test); `--start-pose` and `--end-pose` start and end
//! the walk in the planned cells holding them; CSV and JSON waypoints say cover or
//! transit; `--tool-size` keeps a planned cell in the region only when all its map cells
//! are; `--stay-inside` keeps the walk in the region. Every run exits 0 and validates.

mod common;
use common::{boustro, stderr, stdout, tempdir};

use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

// ------------------------------------------------------------------ the map

const ROWS: u32 = 16;
const COLS: u32 = 20;
const RES: f64 = 0.1;
const ORIGIN: (f64, f64) = (-1.0, -2.0);

/// Is fine cell `(r, c)` occupied? A wall around the map and a 3 x 3 pillar at rows
/// 6-8, columns 12-14.
fn occupied(r: u32, c: u32) -> bool {
    r == 0
        || c == 0
        || r == ROWS - 1
        || c == COLS - 1
        || ((6..9).contains(&r) && (12..15).contains(&c))
}

/// The map-frame centre of fine cell `(r, c)` (row 0 at the top, as in the image).
fn centre(r: u32, c: u32) -> (f64, f64) {
    (
        ORIGIN.0 + (f64::from(c) + 0.5) * RES,
        ORIGIN.1 + (f64::from(ROWS - r) - 0.5) * RES,
    )
}

fn write_pgm(path: &Path, rows: u32, cols: u32, pixel: impl Fn(u32, u32) -> u8) {
    let mut pgm = format!("P5\n# zones test\n{cols} {rows}\n255\n").into_bytes();
    for r in 0..rows {
        for c in 0..cols {
            pgm.push(pixel(r, c));
        }
    }
    std::fs::write(path, pgm).unwrap();
}

fn write_yaml(path: &Path, image: &str) {
    std::fs::write(
        path,
        format!(
            "image: {image}\nresolution: {RES}\norigin: [{:?}, {:?}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
            ORIGIN.0, ORIGIN.1
        ),
    )
    .unwrap();
}

/// The map: 16 x 20 cells of 0.1 m at origin (-1, -2).
fn write_map(dir: &Path) -> PathBuf {
    write_pgm(&dir.join("map.pgm"), ROWS, COLS, |r, c| {
        if occupied(r, c) { 0 } else { 254 }
    });
    let yaml = dir.join("map.yaml");
    write_yaml(&yaml, "map.pgm");
    yaml
}

// ------------------------------------------------------------------ zones

/// The region: a U (two arms and a bottom bar around a notch from the top) with its
/// top-left corner cut by a slanted edge. No vertex or edge passes through a cell centre
/// (centres are at odd multiples of 0.05 m; the edges at .x3 and .x7, the slant on
/// y - x = -0.04); [`centres_clear_of_edges`] checks it.
const REGION: [(f64, f64); 9] = [
    (-0.83, -1.87),
    (0.67, -1.87),
    (0.67, -0.57),
    (0.23, -0.57),
    (0.23, -1.37),
    (-0.33, -1.37),
    (-0.33, -0.57),
    (-0.53, -0.57),
    (-0.83, -0.87),
];

/// A U with the same left arm and a right arm one cell wide (column 16), for
/// `--stay-inside`: a closed walk from the left arm's top covers the thin arm and then
/// either crosses the notch or walks the arm and the bar back.
const THIN: [(f64, f64); 9] = [
    (-0.83, -1.87),
    (0.73, -1.87),
    (0.73, -0.57),
    (0.57, -0.57),
    (0.57, -1.57),
    (-0.33, -1.57),
    (-0.33, -0.57),
    (-0.53, -0.57),
    (-0.83, -0.87),
];

/// The keep-out strip: x 0.43..0.57 m, from y -1.52 m to beyond the top of the map.
const STRIP: (f64, f64, f64, f64) = (0.43, -1.52, 0.57, -0.2);

fn ring_json(pts: &[(f64, f64)]) -> String {
    let mut v: Vec<String> = pts.iter().map(|(x, y)| format!("[{x:?}, {y:?}]")).collect();
    v.push(v[0].clone());
    format!(
        "{{\"type\": \"Feature\", \"properties\": {{\"name\": \"zone\"}}, \"geometry\": {{\"type\": \"Polygon\", \"coordinates\": [[{}]]}}}}\n",
        v.join(", ")
    )
}

/// Even-odd point-in-polygon test.
fn inside(poly: &[(f64, f64)], (x, y): (f64, f64)) -> bool {
    let mut odd = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a.1 > y) != (b.1 > y) && x < a.0 + (y - a.1) * (b.0 - a.0) / (b.1 - a.1) {
            odd = !odd;
        }
    }
    odd
}

fn segment_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let t = (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    ((p.0 - a.0 - t * dx).powi(2) + (p.1 - a.1 - t * dy).powi(2)).sqrt()
}

/// Fine cells whose centre is inside the region polygon, row-major.
fn fine_region() -> Vec<bool> {
    fine_cells(&REGION)
}

/// Fine cells whose centre is inside `poly`, row-major.
fn fine_cells(poly: &[(f64, f64)]) -> Vec<bool> {
    (0..ROWS)
        .flat_map(|r| (0..COLS).map(move |c| inside(poly, centre(r, c))))
        .collect()
}

/// Write the region as GeoJSON and as a ROS YAML + PGM mask drawn by cell centres
/// (marked 0 = black, the rest 254), of the map's geometry.
fn write_region(dir: &Path) -> (PathBuf, PathBuf) {
    let geo = dir.join("region.geojson");
    std::fs::write(&geo, ring_json(&REGION)).unwrap();
    let fine = fine_region();
    write_pgm(&dir.join("region-mask.pgm"), ROWS, COLS, |r, c| {
        if fine[(r * COLS + c) as usize] {
            0
        } else {
            254
        }
    });
    let yaml = dir.join("region-mask.yaml");
    write_yaml(&yaml, "region-mask.pgm");
    (geo, yaml)
}

fn write_strip(dir: &Path) -> PathBuf {
    let (x0, y0, x1, y1) = STRIP;
    let p = dir.join("keepout.geojson");
    std::fs::write(&p, ring_json(&[(x0, y0), (x1, y0), (x1, y1), (x0, y1)])).unwrap();
    p
}

// ------------------------------------------------------------------ runs

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A finished run: its summary, JSON document, CSV and planned grid.
struct Run {
    out: String,
    doc: Value,
    csv: String,
    /// The planned grid's free cells (from `--export-grid`), row-major.
    free: Vec<bool>,
}

impl Run {
    fn rows(&self) -> u32 {
        self.doc["rows"].as_u64().unwrap() as u32
    }
    fn cols(&self) -> u32 {
        self.doc["cols"].as_u64().unwrap() as u32
    }
    fn res(&self) -> f64 {
        self.doc["resolution_m"].as_f64().unwrap()
    }
    fn origin(&self) -> (f64, f64) {
        let o = &self.doc["origin"];
        (o[0].as_f64().unwrap(), o[1].as_f64().unwrap())
    }
    fn path(&self) -> Vec<(u32, u32)> {
        self.doc["path"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| (c[0].as_u64().unwrap() as u32, c[1].as_u64().unwrap() as u32))
            .collect()
    }
    /// Cover flags of the path from the JSON's cover runs.
    fn cover(&self) -> Vec<bool> {
        let mut f = vec![false; self.path().len()];
        for run in self.doc["cover"].as_array().unwrap() {
            let (a, b) = (
                run[0].as_u64().unwrap() as usize,
                run[1].as_u64().unwrap() as usize,
            );
            assert!(a <= b && b < f.len(), "cover run {run}");
            for x in &mut f[a..=b] {
                assert!(!*x, "cover runs overlap: {}", self.doc["cover"]);
                *x = true;
            }
        }
        f
    }
    /// The distinct cells of the cover waypoints.
    fn cover_cells(&self) -> BTreeSet<(u32, u32)> {
        self.path()
            .into_iter()
            .zip(self.cover())
            .filter(|&(_, f)| f)
            .map(|(c, _)| c)
            .collect()
    }
    /// The map-frame square of planned cell `(r, c)`: (x0, y0, x1, y1).
    fn square(&self, (r, c): (u32, u32)) -> (f64, f64, f64, f64) {
        let (ox, oy, res) = (self.origin().0, self.origin().1, self.res());
        let x0 = ox + f64::from(c) * res;
        let y0 = oy + f64::from(self.rows() - 1 - r) * res;
        (x0, y0, x0 + res, y0 + res)
    }
    /// The planned cell holding map-frame position `(x, y)`.
    fn cell_at(&self, (x, y): (f64, f64)) -> (u32, u32) {
        let (ox, oy, res) = (self.origin().0, self.origin().1, self.res());
        let c = ((x - ox) / res).floor() as u32;
        let r = self.rows() - 1 - ((y - oy) / res).floor() as u32;
        (r, c)
    }
    fn is_free(&self, (r, c): (u32, u32)) -> bool {
        self.free[(r * self.cols() + c) as usize]
    }
    /// The CSV's `kind` column.
    fn csv_kinds(&self) -> Vec<String> {
        let mut lines = self.csv.lines();
        assert_eq!(lines.next(), Some("x,y,yaw,kind"), "{}", self.csv);
        lines
            .map(|l| l.rsplit(',').next().unwrap().to_string())
            .collect()
    }
}

/// Plan `map` with `args`, writing JSON, CSV and the planned grid: must exit 0 and
/// validate.
fn plan(dir: &Path, tag: &str, map: &Path, args: &[&str]) -> Run {
    let (json, csv, grid) = (
        dir.join(format!("{tag}.json")),
        dir.join(format!("{tag}.csv")),
        dir.join(format!("{tag}.map")),
    );
    let mut all = vec![
        "plan",
        s(map),
        "--json",
        s(&json),
        "--csv",
        s(&csv),
        "--export-grid",
        s(&grid),
    ];
    all.extend_from_slice(args);
    let o = boustro(&all);
    let out = stdout(&o);
    assert!(
        o.status.success(),
        "{tag}: boustro {}\nstdout: {out}\nstderr: {}",
        all.join(" "),
        stderr(&o)
    );
    assert!(out.contains("\nvalidator   valid"), "{tag}: {out}");
    assert_eq!(stderr(&o), "", "{tag}: no warning");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["valid"], true, "{tag}");
    let planned = std::fs::read_to_string(&grid).unwrap();
    let free = planned
        .lines()
        .skip(4)
        .flat_map(|l| l.bytes().map(|b| b == b'.'))
        .collect::<Vec<_>>();
    let run = Run {
        out,
        doc,
        csv: std::fs::read_to_string(&csv).unwrap(),
        free,
    };
    assert_eq!(
        run.free.len(),
        (run.rows() * run.cols()) as usize,
        "{tag}: {planned}"
    );
    // every waypoint's kind agrees with the cover runs, in JSON and CSV alike
    let cover = run.cover();
    let wps = run.doc["waypoints"].as_array().unwrap();
    assert_eq!(wps.len(), cover.len(), "{tag}: one waypoint per path cell");
    let kinds = run.csv_kinds();
    assert_eq!(kinds.len(), cover.len(), "{tag}");
    for (k, (&f, w)) in cover.iter().zip(wps).enumerate() {
        let want = if f { "cover" } else { "transit" };
        assert_eq!(w["kind"], want, "{tag}: waypoint {k}");
        assert_eq!(kinds[k], want, "{tag}: CSV row {k}");
    }
    // and every path cell is free on the planned grid
    for c in run.path() {
        assert!(run.is_free(c), "{tag}: path cell {c:?} is blocked");
    }
    run
}

/// The summary line starting with `key`.
fn line<'a>(out: &'a str, key: &str) -> &'a str {
    out.lines()
        .find(|l| l.starts_with(key))
        .unwrap_or_else(|| panic!("no {key:?} line: {out}"))
}

/// The planned cells in the region at tool size `k` fine cells (blocks aligned to the
/// map's bottom edge): those whose `k x k` fine cells all have their centres inside.
fn planned_region(k: u32) -> BTreeSet<(u32, u32)> {
    assert_eq!(ROWS % k, 0, "no partial top row in this map");
    let fine = fine_region();
    let mut set = BTreeSet::new();
    for r in 0..ROWS / k {
        for c in 0..COLS / k {
            let all = (r * k..(r + 1) * k)
                .all(|fr| (c * k..(c + 1) * k).all(|fc| fine[(fr * COLS + fc) as usize]));
            if all {
                set.insert((r, c));
            }
        }
    }
    set
}

#[test]
fn region_cells_are_clear_of_the_polygon_edges() {
    // the geometry of this file's expectations: every fine centre is at least 0.01 m
    // from every edge of the region and of the keep-out strip, so no rounding decides
    let (x0, y0, x1, y1) = STRIP;
    let strip = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
    for poly in [&REGION[..], &THIN[..], &strip[..]] {
        for r in 0..ROWS {
            for c in 0..COLS {
                for i in 0..poly.len() {
                    let d = segment_distance(centre(r, c), poly[i], poly[(i + 1) % poly.len()]);
                    assert!(d > 0.01, "centre of {r},{c} is {d} m from edge {i}");
                }
            }
        }
    }
    let n = fine_region().iter().filter(|&&b| b).count();
    assert!((100..200).contains(&n), "{n} fine cells in the region");
    // the thin arm is column 16, rows 2-11
    let thin = fine_cells(&THIN);
    for r in 0..ROWS {
        let bar = (12..15).contains(&r);
        assert_eq!(thin[(r * COLS + 15) as usize], bar, "row {r}");
        assert_eq!(
            thin[(r * COLS + 16) as usize],
            (2..15).contains(&r),
            "row {r}"
        );
        assert!(!thin[(r * COLS + 17) as usize], "row {r}");
    }
}

/// The GeoJSON polygon and its raster mask, drawn by cell centres, give the same walk
/// bit for bit and the same summary; the cover waypoints are exactly the region's free
/// cells (by this file's point-in-polygon test).
#[test]
fn geojson_region_and_its_mask_plan_the_same_walk() {
    let d = tempdir("same");
    let map = write_map(&d);
    let (geo, mask) = write_region(&d);
    let a = plan(&d, "geo", &map, &["--region", s(&geo)]);
    let b = plan(&d, "mask", &map, &["--region", s(&mask)]);
    assert_eq!(a.doc["path"], b.doc["path"]);
    assert_eq!(a.doc["cover"], b.doc["cover"]);
    assert_eq!(a.doc["length"], b.doc["length"]);
    assert_eq!(a.out, b.out, "the same summary");
    let expected: BTreeSet<(u32, u32)> = planned_region(1)
        .into_iter()
        .filter(|&(r, c)| !occupied(r, c))
        .collect();
    assert_eq!(a.cover_cells(), expected);
    assert_eq!(
        a.cover().iter().filter(|&&f| f).count(),
        expected.len(),
        "each covered once"
    );
    assert!(
        line(&a.out, "zones ").contains(&format!("region {} free planned cells", expected.len()))
            && line(&a.out, "zones ").contains("transit may leave it"),
        "{}",
        a.out
    );
    assert!(
        line(&a.out, "coverage ").contains(&format!(
            "100.00 % of {} reachable region cells",
            expected.len()
        )),
        "{}",
        a.out
    );
    // the default start (lower left) is outside the region: the walk begins in transit
    assert!(!a.cover()[0]);
    let (cover_len, transit_len) = {
        let l = line(&a.out, "cover ");
        let nums: Vec<f64> = l
            .split(|ch: char| !(ch.is_ascii_digit() || ch == '.'))
            .filter_map(|t| t.parse().ok())
            .collect();
        (nums[0], nums[1])
    };
    let total = a.doc["length"].as_f64().unwrap();
    assert!((cover_len + transit_len - total).abs() < 2e-3, "{}", a.out);
}

/// No path cell is a planned cell whose square overlaps the keep-out strip (an exact
/// rectangle-versus-square test on the plan's own frame), at the map's resolution and
/// at a 0.2 m tool; the walk still covers both sides, around the strip's bottom end.
#[test]
fn keepout_strip_is_never_entered() {
    let d = tempdir("strip");
    let map = write_map(&d);
    let strip = write_strip(&d);
    for (tag, extra) in [("k1", &[][..]), ("k2", &["--tool-size", "0.2"][..])] {
        let run = plan(
            &d,
            tag,
            &map,
            &[&["--keepout", s(&strip)][..], extra].concat(),
        );
        let (sx0, sy0, sx1, sy1) = STRIP;
        let forbidden: BTreeSet<(u32, u32)> = (0..run.rows())
            .flat_map(|r| (0..run.cols()).map(move |c| (r, c)))
            .filter(|&c| {
                let (x0, y0, x1, y1) = run.square(c);
                x0 < sx1 && sx0 < x1 && y0 < sy1 && sy0 < y1
            })
            .collect();
        let forbidden_free = forbidden.iter().filter(|&&c| run.is_free(c)).count();
        assert!(forbidden_free >= 3, "{tag}: {forbidden:?}");
        let path = run.path();
        for (k, c) in path.iter().enumerate() {
            assert!(
                !forbidden.contains(c),
                "{tag}: waypoint {k} {c:?} is in the keep-out"
            );
        }
        // both sides of the strip are covered: every free planned cell outside it is
        let visited: BTreeSet<(u32, u32)> = path.iter().copied().collect();
        for r in 0..run.rows() {
            for c in 0..run.cols() {
                let cell = (r, c);
                if run.is_free(cell) && !forbidden.contains(&cell) {
                    assert!(visited.contains(&cell), "{tag}: {cell:?} not covered");
                }
            }
        }
        assert!(
            line(&run.out, "zones ")
                .contains(&format!("keep-out {forbidden_free} free planned cells")),
            "{tag}: {}",
            run.out
        );
        assert!(!run.out.contains("unreachable"), "{tag}: {}", run.out);
        // the strip in two files, split across a row (y -0.93 m, 0.02 m from the
        // centres): `--keepout` twice forbids their union, the same cells
        let (a, b) = (d.join("strip-a.geojson"), d.join("strip-b.geojson"));
        let lower = [(sx0, sy0), (sx1, sy0), (sx1, -0.93), (sx0, -0.93)];
        let upper = [(sx0, -0.93), (sx1, -0.93), (sx1, sy1), (sx0, sy1)];
        std::fs::write(&a, ring_json(&lower)).unwrap();
        std::fs::write(&b, ring_json(&upper)).unwrap();
        let both = [&["--keepout", s(&a), "--keepout", s(&b)][..], extra].concat();
        let two = plan(&d, &format!("{tag}-two"), &map, &both);
        assert_eq!(two.doc["path"], run.doc["path"], "{tag}");
        assert_eq!(line(&two.out, "zones "), line(&run.out, "zones "), "{tag}");
        // one half alone forbids fewer cells
        let half = plan(
            &d,
            &format!("{tag}-half"),
            &map,
            &[&["--keepout", s(&a)][..], extra].concat(),
        );
        let forbidden_by = |r: &Run| -> usize {
            let z = line(&r.out, "zones ");
            let at = z.find("keep-out ").unwrap() + "keep-out ".len();
            z[at..].split(' ').next().unwrap().parse().unwrap()
        };
        let distinct = |r: &Run| r.path().into_iter().collect::<BTreeSet<_>>().len();
        assert!(
            forbidden_by(&half) < forbidden_by(&run) && distinct(&half) > distinct(&run),
            "{tag}: the lower half alone forbids fewer cells and leaves more to cover"
        );
    }
}

/// A map whose default start (the lower-left free cell, 14,1) lies in the keep-out:
/// with no `--start` or `--start-pose` given, the start should be chosen outside it
/// (and with `--stay-inside` inside the region) rather than the run refused.
#[test]
fn default_start_respects_the_zones() {
    let d = tempdir("default-start");
    let map = write_map(&d);
    let corner = d.join("corner.geojson");
    std::fs::write(
        &corner,
        ring_json(&[
            (-0.93, -1.93),
            (-0.67, -1.93),
            (-0.67, -1.67),
            (-0.93, -1.67),
        ]),
    )
    .unwrap();
    let run = plan(&d, "corner", &map, &["--keepout", s(&corner)]);
    let (r, c) = run.path()[0];
    assert!(
        !(13..=14).contains(&r) || !(1..=3).contains(&c),
        "start {r},{c} in the keep-out"
    );
    // the region is the U, which the lower-left cell is not in
    let (geo, _) = write_region(&d);
    let run = plan(&d, "inside", &map, &["--region", s(&geo), "--stay-inside"]);
    let fine = fine_region();
    let (r, c) = run.path()[0];
    assert!(
        fine[(r * COLS + c) as usize],
        "start {r},{c} outside the region"
    );
}

/// `--start-pose` and `--end-pose` start and end the walk in the planned cells holding
/// them (inside and outside the region); a start outside the region begins in transit.
#[test]
fn start_and_end_poses() {
    let d = tempdir("poses");
    let map = write_map(&d);
    let (geo, _) = write_region(&d);
    let strip = write_strip(&d);
    // positions at cell centres, away from the cell boundaries
    let start = (-0.05, -0.75); // in the notch: outside the region
    let ends = [(0.35, -0.65), (-0.05, -0.95), (0.85, -1.75)];
    for (k, end) in ends.into_iter().enumerate() {
        let tag = format!("pose{k}");
        let sp = format!("--start-pose={},{}", start.0, start.1);
        let ep = format!("--end-pose={},{}", end.0, end.1);
        let run = plan(
            &d,
            &tag,
            &map,
            &["--region", s(&geo), "--keepout", s(&strip), &sp, &ep],
        );
        let path = run.path();
        let (s_cell, e_cell) = (run.cell_at(start), run.cell_at(end));
        assert_eq!(path[0], s_cell, "{tag}");
        assert_eq!(*path.last().unwrap(), e_cell, "{tag}");
        assert!(
            line(&run.out, "planner ").ends_with(&format!("start {},{}", s_cell.0, s_cell.1)),
            "{tag}: {}",
            run.out
        );
        assert_eq!(
            line(&run.out, "end "),
            format!("end         {},{}", e_cell.0, e_cell.1)
        );
        let fine = fine_region();
        let in_region = |(r, c): (u32, u32)| fine[(r * COLS + c) as usize];
        assert!(!in_region(s_cell), "the start is outside the region");
        let kinds = run.csv_kinds();
        assert_eq!(kinds[0], "transit", "{tag}: {}", run.csv);
        assert!(kinds.iter().any(|k| k == "cover"), "{tag}");
        // an end outside the region is reached in transit
        if !in_region(e_cell) {
            assert_eq!(kinds.last().unwrap(), "transit", "{tag}: end {e_cell:?}");
        }
        // CSV rows are the JSON waypoints, in metres: the first is the start's centre
        let first: Vec<f64> = run
            .csv
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .take(2)
            .map(|f| f.parse().unwrap())
            .collect();
        let (x0, y0, x1, y1) = run.square(s_cell);
        assert!(
            (first[0] - (x0 + x1) / 2.0).abs() < 1e-6 && (first[1] - (y0 + y1) / 2.0).abs() < 1e-6,
            "{tag}: {first:?}"
        );
    }
}

/// At a 0.2 m tool a planned cell is in the region only when all its 2 x 2 map cells
/// are: the cover waypoints are exactly those planned cells (free on the planned grid).
#[test]
fn tool_size_region_needs_every_map_cell() {
    let d = tempdir("tool");
    let map = write_map(&d);
    let (geo, mask) = write_region(&d);
    let run = plan(
        &d,
        "tool",
        &map,
        &["--tool-size", "0.2", "--region", s(&geo)],
    );
    assert_eq!((run.rows(), run.cols()), (8, 10));
    assert!((run.res() - 0.2).abs() < 1e-12);
    let expected: BTreeSet<(u32, u32)> = planned_region(2)
        .into_iter()
        .filter(|&c| run.is_free(c))
        .collect();
    // the rule bites: some free planned cells hold region map cells but not only those
    let fine = fine_region();
    let partial = (0..8u32)
        .flat_map(|r| (0..10u32).map(move |c| (r, c)))
        .filter(|&(r, c)| {
            run.is_free((r, c))
                && !expected.contains(&(r, c))
                && (2 * r..2 * r + 2)
                    .any(|fr| (2 * c..2 * c + 2).any(|fc| fine[(fr * COLS + fc) as usize]))
        })
        .count();
    assert!(partial >= 4, "{partial} partial cells");
    assert!(expected.len() >= 10, "{expected:?}");
    assert_eq!(run.cover_cells(), expected);
    assert!(
        line(&run.out, "zones ").contains(&format!("region {} free planned cells", expected.len())),
        "{}",
        run.out
    );
    // the mask reads the same
    let m = plan(
        &d,
        "toolmask",
        &map,
        &["--tool-size", "0.2", "--region", s(&mask)],
    );
    assert_eq!(m.doc["path"], run.doc["path"]);
    assert_eq!(m.out, run.out);
}

/// `--stay-inside`: the walk never leaves the region, even where crossing the notch
/// would be shorter (as the walk without it does).
#[test]
fn stay_inside_keeps_the_walk_in_the_region() {
    let d = tempdir("inside");
    let map = write_map(&d);
    let geo = d.join("thin.geojson");
    std::fs::write(&geo, ring_json(&THIN)).unwrap();
    let fine = fine_cells(&THIN);
    let in_region = |(r, c): (u32, u32)| fine[(r * COLS + c) as usize];
    // the top of the left arm, going home at the end: from the top of the thin arm
    // back, the short way crosses the notch
    let sp = "--start-pose=-0.45,-0.75";
    let free_run = plan(
        &d,
        "free",
        &map,
        &["--region", s(&geo), sp, "--return-home"],
    );
    assert!(
        free_run.path().iter().any(|&c| !in_region(c)),
        "without --stay-inside the walk crosses the notch"
    );
    for extra in [
        &["--return-home"][..],
        &[][..],
        &["--connectivity", "4"][..],
    ] {
        let args = [&["--region", s(&geo), "--stay-inside", sp][..], extra].concat();
        let run = plan(&d, "inside", &map, &args);
        let path = run.path();
        assert!(in_region(path[0]));
        for (k, &c) in path.iter().enumerate() {
            assert!(
                in_region(c),
                "{extra:?}: waypoint {k} {c:?} leaves the region"
            );
        }
        assert!(
            run.csv_kinds()
                .iter()
                .all(|k| k == "cover" || k == "transit")
        );
        assert!(
            line(&run.out, "zones ").contains("transit inside it"),
            "{}",
            run.out
        );
        let expected: BTreeSet<(u32, u32)> = (0..ROWS)
            .flat_map(|r| (0..COLS).map(move |c| (r, c)))
            .filter(|&(r, c)| in_region((r, c)) && !occupied(r, c))
            .collect();
        assert_eq!(run.cover_cells(), expected, "{extra:?}");
    }
}

/// The shared maps (`BOUSTRO_SHARED_MAPS`, default `../shared/maps` beside the
/// workspace); a test using one prints "SKIPPED: ..." and passes when it is absent.
fn shared(rel: &str) -> Option<PathBuf> {
    let p = boustro::grid::io::shared_maps_dir(&common::repo()).join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "SKIPPED: {} not found (set BOUSTRO_SHARED_MAPS to the shared maps folder)",
            p.display()
        );
        None
    }
}

/// A real ROS map (TurtleBot3's, 0.05 m): a GeoJSON region (the half x < 0.03 m) and a
/// keep-out given as a ROS YAML mask of another resolution (0.1 m) and origin (shifted
/// by a quarter of its cell), resampled conservatively: no map cell whose square
/// overlaps a marked mask pixel is entered, and the cover waypoints are exactly the
/// region's cells reachable around the keep-out (this file's own flood fill).
#[test]
fn turtlebot3_region_and_resampled_keepout_mask() {
    let Some(map) = shared("ros/turtlebot3/map.yaml") else {
        return;
    };
    let d = tempdir("tb3");
    let region = d.join("half.geojson");
    std::fs::write(
        &region,
        ring_json(&[(-3.03, -3.03), (0.03, -3.03), (0.03, 3.03), (-3.03, 3.03)]),
    )
    .unwrap();
    // 60 x 60 pixels of 0.1 m from (-2.975, -2.975): columns 17-19 and rows 0-35
    // marked, the rectangle x -1.275..-0.975 m, y -0.575..3.025 m
    write_pgm(&d.join("keepout.pgm"), 60, 60, |r, c| {
        if (17..=19).contains(&c) && r <= 35 {
            0
        } else {
            254
        }
    });
    let keepout = d.join("keepout.yaml");
    std::fs::write(
        &keepout,
        "image: keepout.pgm\nresolution: 0.1\norigin: [-2.975, -2.975, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    let run = plan(
        &d,
        "tb3",
        &map,
        &["--region", s(&region), "--keepout", s(&keepout)],
    );
    let (rows, cols) = (run.rows(), run.cols());
    assert_eq!((rows, cols), (384, 384));
    let (kx0, ky0, kx1, ky1) = (-1.275, -0.575, -0.975, 3.025);
    let cells = || (0..rows).flat_map(move |r| (0..cols).map(move |c| (r, c)));
    let forbidden = |c: (u32, u32)| {
        let (x0, y0, x1, y1) = run.square(c);
        x0 < kx1 && kx0 < x1 && y0 < ky1 && ky0 < y1
    };
    let in_region = |c: (u32, u32)| {
        let (x0, y0, x1, y1) = run.square(c);
        let (x, y) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        (-3.03..0.03).contains(&x) && (-3.03..3.03).contains(&y)
    };
    let kept_out = cells().filter(|&c| run.is_free(c) && forbidden(c)).count();
    assert!(kept_out > 100, "{kept_out}");
    let path = run.path();
    for (k, &c) in path.iter().enumerate() {
        assert!(!forbidden(c), "waypoint {k} {c:?} is in the keep-out");
    }
    // reachable from the start around the keep-out (four-neighbour flood fill)
    let idx = |(r, c): (u32, u32)| (r * cols + c) as usize;
    let mut seen = vec![false; (rows * cols) as usize];
    let mut stack = vec![path[0]];
    seen[idx(path[0])] = true;
    while let Some((r, c)) = stack.pop() {
        for (dr, dc) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
            let (nr, nc) = (i64::from(r) + dr, i64::from(c) + dc);
            if nr < 0 || nc < 0 || nr >= i64::from(rows) || nc >= i64::from(cols) {
                continue;
            }
            let n = (nr as u32, nc as u32);
            if !seen[idx(n)] && run.is_free(n) && !forbidden(n) {
                seen[idx(n)] = true;
                stack.push(n);
            }
        }
    }
    let expected: BTreeSet<(u32, u32)> =
        cells().filter(|&c| seen[idx(c)] && in_region(c)).collect();
    assert!(expected.len() > 1000, "{}", expected.len());
    assert_eq!(run.cover_cells(), expected);
    let unreachable = cells()
        .filter(|&c| run.is_free(c) && in_region(c) && !forbidden(c) && !seen[idx(c)])
        .count();
    assert_eq!(run.doc["unreachable"]["count"], unreachable);
    assert!(
        line(&run.out, "zones ").contains(&format!("keep-out {kept_out} free planned cells")),
        "{}",
        run.out
    );
}

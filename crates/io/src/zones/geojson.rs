//! GeoJSON zone files read into checked polygons: the structure (`Polygon`,
//! `MultiPolygon`, `Feature`, `FeatureCollection`), the rings (closed, at least 3
//! distinct corners, finite coordinates) and that no ring crosses itself. Every error is
//! one line naming the polygon, ring and position.

use super::{ZoneKind, zone_err};
use crate::LoadError;
use crate::error::utf8_error_at;
use serde_json::Value;
use std::path::Path;

/// Rings with more edges than this are not checked for crossing themselves (the check
/// compares every pair of edges).
const MAX_CHECKED_EDGES: usize = 5_000;

/// The file's bytes as text; an error with the line and column of the first byte that is
/// not UTF-8.
pub(super) fn geojson_text<'a>(bytes: &'a [u8], path: &Path) -> Result<&'a str, LoadError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let (line, column) = utf8_error_at(bytes, &e);
        LoadError::Zone {
            path: path.to_path_buf(),
            line: Some(line as u64),
            column: Some(column as u64),
            message: "the file is not UTF-8 text (expected GeoJSON)".into(),
        }
    })
}

/// The polygons of GeoJSON `text`, each ring checked (closed, simple); an error when there
/// is none.
pub(super) fn read_polygons(
    text: &str,
    path: &Path,
    kind: ZoneKind,
) -> Result<Vec<Polygon>, LoadError> {
    let value: Value = serde_json::from_str(text).map_err(|e| json_err(path, &e))?;
    let mut polygons = Vec::new();
    collect(&value, path, Level::Top, None, &mut polygons)?;
    if polygons.is_empty() && kind != ZoneKind::Covered {
        return Err(zone_err(
            path,
            format!(
                "the GeoJSON has no polygon (expected at least one Polygon or MultiPolygon for the {})",
                kind.name()
            ),
        ));
    }
    for p in &polygons {
        for (r, ring) in p.rings.iter().enumerate() {
            check_simple(path, p, r, ring)?;
        }
    }
    Ok(polygons)
}

fn json_err(path: &Path, e: &serde_json::Error) -> LoadError {
    let mut message = e.to_string();
    if let Some(i) = message.find(" at line ") {
        message.truncate(i);
    }
    let message = if message.contains("number out of range") {
        "a number is out of range (expected finite coordinates in metres)".to_string()
    } else {
        format!(
            "invalid GeoJSON: {message} (expected a GeoJSON Polygon, MultiPolygon, Feature or FeatureCollection)"
        )
    };
    LoadError::Zone {
        path: path.to_path_buf(),
        line: Some(e.line() as u64).filter(|&l| l > 0),
        column: Some(e.column() as u64).filter(|&c| c > 0),
        message,
    }
}

/// A polygon as read: closed rings in map-frame metres (consecutive repeated positions
/// removed), the first ring the outer one.
#[derive(Debug)]
pub(super) struct Polygon {
    /// "polygon 2" or "polygon 2 (feature 3)".
    pub(super) label: String,
    /// The rings, the outer one first.
    pub(super) rings: Vec<Vec<(f64, f64)>>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Level {
    Top,
    Feature,
    Geometry,
}

const TYPES: &str = "a Polygon or MultiPolygon, or a Feature or FeatureCollection of them";
const EXPECTED_TYPES: &str =
    "expected a Polygon or MultiPolygon, or a Feature or FeatureCollection of them";

fn json_kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

fn collect(
    v: &Value,
    path: &Path,
    level: Level,
    feature: Option<usize>,
    out: &mut Vec<Polygon>,
) -> Result<(), LoadError> {
    let at = match feature {
        Some(f) => format!("feature {f}: "),
        None => String::new(),
    };
    let Value::Object(obj) = v else {
        return Err(zone_err(
            path,
            format!(
                "{at}the GeoJSON value is {} (expected an object with a \"type\": {TYPES})",
                json_kind(v),
            ),
        ));
    };
    let ty = match obj.get("type") {
        Some(Value::String(s)) => s.as_str(),
        Some(other) => {
            return Err(zone_err(
                path,
                format!(
                    "{at}\"type\" is {} (expected a string: Polygon, MultiPolygon, Feature or FeatureCollection)",
                    json_kind(other)
                ),
            ));
        }
        None => {
            return Err(zone_err(
                path,
                format!("{at}the GeoJSON object has no \"type\" ({EXPECTED_TYPES})"),
            ));
        }
    };
    let label = |n: usize| match feature {
        Some(f) => format!("polygon {n} (feature {f})"),
        None => format!("polygon {n}"),
    };
    match ty {
        "Polygon" => {
            let coords = coordinates(obj, path, &at, "Polygon")?;
            let rings = polygon(coords, path, &label(out.len() + 1))?;
            out.push(Polygon {
                label: label(out.len() + 1),
                rings,
            });
        }
        "MultiPolygon" => {
            let coords = coordinates(obj, path, &at, "MultiPolygon")?;
            let Value::Array(polys) = coords else {
                return Err(zone_err(
                    path,
                    format!(
                        "{at}the MultiPolygon's coordinates are {} (expected an array of polygons, each an array of rings)",
                        json_kind(coords)
                    ),
                ));
            };
            for p in polys {
                let rings = polygon(p, path, &label(out.len() + 1))?;
                out.push(Polygon {
                    label: label(out.len() + 1),
                    rings,
                });
            }
        }
        "Feature" if level != Level::Geometry => match obj.get("geometry") {
            Some(g @ Value::Object(_)) => {
                collect(g, path, Level::Geometry, feature, out)?;
            }
            Some(Value::Null) | None => {
                return Err(zone_err(
                    path,
                    format!(
                        "{at}the Feature has no geometry (expected a Polygon or MultiPolygon geometry)"
                    ),
                ));
            }
            Some(other) => {
                return Err(zone_err(
                    path,
                    format!(
                        "{at}the Feature's geometry is {} (expected a Polygon or MultiPolygon object)",
                        json_kind(other)
                    ),
                ));
            }
        },
        "FeatureCollection" if level == Level::Top => match obj.get("features") {
            Some(Value::Array(features)) => {
                for (i, f) in features.iter().enumerate() {
                    let is_feature =
                        matches!(f.get("type"), Some(Value::String(s)) if s == "Feature");
                    if !is_feature {
                        return Err(zone_err(
                            path,
                            format!(
                                "feature {}: not a GeoJSON Feature (expected {{\"type\": \"Feature\", \"geometry\": ...}} in \"features\")",
                                i + 1
                            ),
                        ));
                    }
                    collect(f, path, Level::Feature, Some(i + 1), out)?;
                }
            }
            _ => {
                return Err(zone_err(
                    path,
                    "the FeatureCollection has no \"features\" array (expected \"features\": [ ... ])",
                ));
            }
        },
        other => {
            let inside = match level {
                Level::Top => "",
                Level::Feature => " here",
                Level::Geometry => " as a geometry",
            };
            return Err(zone_err(
                path,
                format!("{at}GeoJSON type `{other}`{inside} cannot be a zone ({EXPECTED_TYPES})"),
            ));
        }
    }
    Ok(())
}

fn coordinates<'a>(
    obj: &'a serde_json::Map<String, Value>,
    path: &Path,
    at: &str,
    ty: &str,
) -> Result<&'a Value, LoadError> {
    obj.get("coordinates").ok_or_else(|| {
        zone_err(
            path,
            format!("{at}the {ty} has no \"coordinates\" (expected \"coordinates\": [ ... ])"),
        )
    })
}

/// "the outer ring of polygon 2", "hole 1 of polygon 2" (`r` counts from the outer ring).
pub(super) fn ring_name(label: &str, r: usize) -> String {
    if r == 0 {
        format!("the outer ring of {label}")
    } else {
        format!("hole {r} of {label}")
    }
}

fn polygon(v: &Value, path: &Path, label: &str) -> Result<Vec<Vec<(f64, f64)>>, LoadError> {
    let Value::Array(rings) = v else {
        return Err(zone_err(
            path,
            format!(
                "{label}: the coordinates are {} (expected an array of rings, each an array of [x, y] positions)",
                json_kind(v)
            ),
        ));
    };
    if rings.is_empty() {
        return Err(zone_err(
            path,
            format!("{label} has no ring (expected an outer ring of at least 4 positions)"),
        ));
    }
    rings
        .iter()
        .enumerate()
        .map(|(r, ring)| {
            let name = ring_name(label, r);
            let Value::Array(positions) = ring else {
                return Err(zone_err(
                    path,
                    format!(
                        "{name} is {} (expected an array of [x, y] positions)",
                        json_kind(ring)
                    ),
                ));
            };
            let pts = positions
                .iter()
                .enumerate()
                .map(|(i, p)| position(p, path, &name, i))
                .collect::<Result<Vec<_>, _>>()?;
            check_ring(path, &name, pts)
        })
        .collect()
}

fn position(v: &Value, path: &Path, name: &str, i: usize) -> Result<(f64, f64), LoadError> {
    let bad = |what: String| {
        zone_err(
            path,
            format!(
                "{name}: position {} {what} (expected [x, y], two finite numbers in metres)",
                i + 1
            ),
        )
    };
    let Value::Array(xs) = v else {
        return Err(bad(format!("is {}", json_kind(v))));
    };
    match xs.as_slice() {
        [x, y, ..] => match (x.as_f64(), y.as_f64()) {
            (Some(x), Some(y)) => Ok((x, y)),
            _ => Err(bad("is not a pair of numbers".into())),
        },
        _ => Err(bad(format!("has {} value(s)", xs.len()))),
    }
}

/// Check a ring's length, closure and coordinates; drop consecutive repeated positions.
pub(super) fn check_ring(
    path: &Path,
    name: &str,
    pts: Vec<(f64, f64)>,
) -> Result<Vec<(f64, f64)>, LoadError> {
    if let Some((i, &(x, y))) = pts
        .iter()
        .enumerate()
        .find(|(_, (x, y))| !(x.is_finite() && y.is_finite()))
    {
        return Err(zone_err(
            path,
            format!(
                "{name}: position {} is ({x}, {y}) (expected finite coordinates in metres)",
                i + 1
            ),
        ));
    }
    if pts.len() < 4 {
        return Err(zone_err(
            path,
            format!(
                "{name} has {} position(s) (expected at least 4, the first repeated as the last: a closed ring, as GeoJSON requires)",
                pts.len()
            ),
        ));
    }
    let (first, last) = match (pts.first(), pts.last()) {
        (Some(&f), Some(&l)) => (f, l),
        _ => return Err(zone_err(path, format!("{name} is empty"))),
    };
    if first != last {
        return Err(zone_err(
            path,
            format!(
                "{name} is not closed: it starts at ({}, {}) and ends at ({}, {}) (expected the last position to repeat the first, as GeoJSON requires)",
                first.0, first.1, last.0, last.1
            ),
        ));
    }
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(pts.len());
    for p in pts {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    // out is closed (first == last) and has no repeated neighbours
    if out.len() < 4 {
        return Err(zone_err(
            path,
            format!(
                "{name} has only {} distinct corner(s) (expected at least 3 distinct corners)",
                out.len().saturating_sub(1)
            ),
        ));
    }
    Ok(out)
}

fn orient(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

fn on_segment(a: (f64, f64), b: (f64, f64), p: (f64, f64)) -> bool {
    p.0 >= a.0.min(b.0) && p.0 <= a.0.max(b.0) && p.1 >= a.1.min(b.1) && p.1 <= a.1.max(b.1)
}

/// Where closed segments `ab` and `cd` meet, if they do (one point of it).
fn segments_meet(a: (f64, f64), b: (f64, f64), c: (f64, f64), d: (f64, f64)) -> Option<(f64, f64)> {
    let (d1, d2) = (orient(a, b, c), orient(a, b, d));
    let (d3, d4) = (orient(c, d, a), orient(c, d, b));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        let t = d3 / (d3 - d4);
        return Some((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
    }
    if d1 == 0.0 && on_segment(a, b, c) {
        return Some(c);
    }
    if d2 == 0.0 && on_segment(a, b, d) {
        return Some(d);
    }
    if d3 == 0.0 && on_segment(c, d, a) {
        return Some(a);
    }
    if d4 == 0.0 && on_segment(c, d, b) {
        return Some(b);
    }
    None
}

/// A ring must not cross or touch itself: no two non-adjacent edges meet, and no two
/// adjacent edges fold back over each other. Skipped above [`MAX_CHECKED_EDGES`] edges.
fn check_simple(path: &Path, p: &Polygon, r: usize, ring: &[(f64, f64)]) -> Result<(), LoadError> {
    let n = ring.len().saturating_sub(1); // edges; ring is closed
    if n > MAX_CHECKED_EDGES {
        return Ok(());
    }
    // relative to the first corner, for precision with large map coordinates
    let (x0, y0) = ring.first().copied().unwrap_or((0.0, 0.0));
    let pts: Vec<(f64, f64)> = ring.iter().map(|&(x, y)| (x - x0, y - y0)).collect();
    let edge = |i: usize| -> ((f64, f64), (f64, f64)) {
        match (pts.get(i), pts.get(i + 1)) {
            (Some(&a), Some(&b)) => (a, b),
            _ => ((0.0, 0.0), (0.0, 0.0)),
        }
    };
    let fail = |i: usize, j: usize, at: (f64, f64), how: &str| {
        zone_err(
            path,
            format!(
                "{} crosses itself near ({:.3}, {:.3}) m: edges {} and {} {how} (expected a simple ring that does not cross or touch itself; split it into separate polygons)",
                ring_name(&p.label, r),
                at.0 + x0,
                at.1 + y0,
                i + 1,
                j + 1
            ),
        )
    };
    // adjacent edges (including the last and the first) folding back
    for i in 0..n {
        let j = (i + 1) % n;
        let (a, b) = edge(i);
        let (_, c) = edge(j);
        let back = (b.0 - a.0) * (c.0 - b.0) + (b.1 - a.1) * (c.1 - b.1) < 0.0;
        if orient(a, b, c) == 0.0 && back {
            return Err(fail(
                i.min(j),
                i.max(j),
                b,
                "overlap (the ring folds back on itself)",
            ));
        }
    }
    let bbox: Vec<(f64, f64, f64, f64)> = (0..n)
        .map(|i| {
            let (a, b) = edge(i);
            (a.0.min(b.0), a.0.max(b.0), a.1.min(b.1), a.1.max(b.1))
        })
        .collect();
    for i in 0..n {
        let (a, b) = edge(i);
        let bi = bbox.get(i).copied().unwrap_or_default();
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through the closing corner
            }
            let bj = bbox.get(j).copied().unwrap_or_default();
            if bi.1 < bj.0 || bj.1 < bi.0 || bi.3 < bj.2 || bj.3 < bi.2 {
                continue;
            }
            let (c, d) = edge(j);
            if let Some(at) = segments_meet(a, b, c, d) {
                return Err(fail(i, j, at, "intersect"));
            }
        }
    }
    Ok(())
}

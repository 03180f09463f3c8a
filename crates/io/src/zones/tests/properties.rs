use super::*;
use proptest::test_runner::TestCaseError;

/// The zone of a lattice polygon; an empty mask when it is refused with one of the
/// `allowed` messages, and the case rejected when rounding its corners made a ring
/// invalid.
fn lattice_zone(
    rings: &[Ring],
    kind: ZoneKind,
    rows: u32,
    cols: u32,
    meta: &MapMeta,
    allowed: &[&str],
) -> Result<CellMask, TestCaseError> {
    match zone_from_geojson(
        &polygon_json(rings),
        Path::new("l.geojson"),
        kind,
        rows,
        cols,
        meta,
    ) {
        Ok(m) => Ok(m),
        Err(e) => {
            let e = e.to_string();
            prop_assume!(!(e.contains("crosses itself") || e.contains("distinct corner")));
            prop_assert!(allowed.iter().any(|a| e.contains(a)), "{}", e);
            Ok(CellMask::new(rows, cols))
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// The scanline region equals a brute-force even-odd test of every cell centre,
    /// in any map frame, with and without a hole.
    #[test]
    fn region_is_the_brute_force_centre_test(
        rows in 1u32..30, cols in 1u32..30,
        res in prop_oneof![Just(0.05), Just(0.1), Just(0.3), Just(1.0)],
        ox in -5.0..5.0f64, oy in -5.0..5.0f64,
        yaw in prop_oneof![Just(0.0), -3.2..3.2f64],
        at in (0.0..1.0f64, 0.0..1.0f64),
        outer in star_strategy(3..14, 0.5..12.0),
        hole in proptest::option::of(star_strategy(3..8, 0.05..0.3)),
    ) {
        let meta = MapMeta::new(res, [ox, oy, yaw]);
        let rings = star_rings(&meta, rows, cols, at, &outer, hole.as_ref());
        let brute: Vec<bool> = (0..rows)
            .flat_map(|r| (0..cols).map(move |c| Cell::new(r, c)))
            .map(|c| {
                let (x, y) = meta.cell_centre(rows, c);
                inside(&rings, x, y)
            })
            .collect();
        match zone_from_geojson(&polygon_json(&rings), Path::new("p.geojson"), ZoneKind::Region, rows, cols, &meta) {
            Ok(m) => prop_assert_eq!(m.as_slice(), brute.as_slice()),
            Err(e) => {
                // no centre inside; the polygon may even miss the map
                let e = e.to_string();
                prop_assert!(e.contains("empty region") || e.contains("wholly outside"), "{}", e);
                prop_assert!(brute.iter().all(|&b| !b));
            }
        }
    }

    /// Keep-out marks exactly the cells whose squares overlap the polygon's interior:
    /// a superset of the region, equal to "centre inside or the boundary passes through
    /// the open square" (exact), and every square with a sampled point inside is marked.
    #[test]
    fn keepout_is_the_squares_that_overlap(
        rows in 1u32..24, cols in 1u32..24,
        res in prop_oneof![Just(0.05), Just(0.25), Just(1.0)],
        ox in -5.0..5.0f64, oy in -5.0..5.0f64,
        yaw in prop_oneof![Just(0.0), -3.2..3.2f64],
        at in (0.0..1.0f64, 0.0..1.0f64),
        outer in star_strategy(3..10, 0.3..8.0),
        hole in proptest::option::of(star_strategy(3..7, 0.1..0.4)),
    ) {
        let meta = MapMeta::new(res, [ox, oy, yaw]);
        let rings = star_rings(&meta, rows, cols, at, &outer, hole.as_ref());
        let text = polygon_json(&rings);
        // a polygon that misses the map is an error; then nothing may overlap it
        let keepout = zone_from_geojson(&text, Path::new("p.geojson"), ZoneKind::Keepout, rows, cols, &meta)
            .map_err(|e| e.to_string());
        if let Err(e) = &keepout {
            prop_assert!(e.contains("wholly outside"), "{}", e);
        }
        let outside = keepout.is_err();
        let keepout = keepout.unwrap_or_else(|_| CellMask::new(rows, cols));
        let region = zone_from_geojson(&text, Path::new("p.geojson"), ZoneKind::Region, rows, cols, &meta)
            .unwrap_or_else(|_| CellMask::new(rows, cols));
        // the same polygon in the map's local axes, in cells, computed here
        let (s, c) = yaw.sin_cos();
        let local: Vec<Ring> = rings.iter().map(|r| r.iter().map(|&(x, y)| {
            let (dx, dy) = (x - ox, y - oy);
            ((c * dx + s * dy) / res, (-s * dx + c * dy) / res)
        }).collect()).collect();
        for r in 0..rows {
            for col in 0..cols {
                let cell = Cell::new(r, col);
                let k = (rows - 1 - r) as f64;
                let u = col as f64;
                let marked = keepout.contains(cell);
                prop_assert!(!region.contains(cell) || marked, "region cell {} not forbidden", cell);
                let exact = square_overlaps(&local, u, k);
                prop_assert_eq!(marked, exact, "cell {} (polygon outside: {})", cell, outside);
                let sampled = square_sampled_inside(&local, u, k);
                prop_assert!(!sampled || marked, "cell {} overlaps but is not marked", cell);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// On the half-cell lattice the region is still exactly the even-odd centre test
    /// (a centre on a left edge is in, on a right edge out, as PNPOLY decides).
    #[test]
    fn lattice_region_is_the_brute_force_centre_test(
        rows in 1u32..16, cols in 1u32..16,
        res in prop_oneof![Just(0.25), Just(0.5), Just(1.0), Just(2.0)],
        ox in (-8i32..8).prop_map(|v| v as f64 * 0.25),
        oy in (-8i32..8).prop_map(|v| v as f64 * 0.25),
        at in (0.0..1.0f64, 0.0..1.0f64),
        outer in star_strategy(3..9, 1.0..7.0),
    ) {
        let meta = MapMeta::new(res, [ox, oy, 0.0]);
        let rings = vec![lattice_polygon(rows, cols, &meta, at, &outer)];
        // rounding the corners may leave no centre inside
        let got = lattice_zone(&rings, ZoneKind::Region, rows, cols, &meta, &["empty region", "wholly outside"])?;
        for r in 0..rows {
            for c in 0..cols {
                let (x, y) = meta.cell_centre(rows, Cell::new(r, c));
                prop_assert_eq!(got.contains(Cell::new(r, c)), inside(&rings, x, y), "cell {},{}", r, c);
            }
        }
    }

    /// On the half-cell lattice keep-out is exactly "centre inside or the boundary
    /// through the open square": an edge along a cell boundary or through a corner
    /// does not mark the cell beside it.
    #[test]
    fn lattice_keepout_is_the_squares_that_overlap(
        rows in 1u32..16, cols in 1u32..16,
        res in prop_oneof![Just(0.25), Just(0.5), Just(1.0)],
        ox in (-8i32..8).prop_map(|v| v as f64 * 0.25),
        oy in (-8i32..8).prop_map(|v| v as f64 * 0.25),
        at in (0.0..1.0f64, 0.0..1.0f64),
        outer in star_strategy(3..9, 1.0..7.0),
    ) {
        let meta = MapMeta::new(res, [ox, oy, 0.0]);
        let rings = vec![lattice_polygon(rows, cols, &meta, at, &outer)];
        // outside the map: then no cell may overlap it (checked below)
        let got = lattice_zone(&rings, ZoneKind::Keepout, rows, cols, &meta, &["wholly outside"])?;
        let local: Vec<Ring> = rings.iter().map(|r| r.iter().map(|&(x, y)| ((x - ox) / res, (y - oy) / res)).collect()).collect();
        for r in 0..rows {
            for c in 0..cols {
                let (u, k) = (c as f64, (rows - 1 - r) as f64);
                let exact = square_overlaps(&local, u, k);
                prop_assert_eq!(got.contains(Cell::new(r, c)), exact, "cell {},{}", r, c);
                prop_assert!(!square_sampled_inside(&local, u, k) || exact, "cell {},{} overlaps", r, c);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Arbitrary text is an error or a mask, never a panic.
    #[test]
    fn arbitrary_text_never_panics(text in ".{0,200}", bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        let meta = MapMeta::new(0.5, [0.0, 0.0, 0.0]);
        for t in [text.as_str(), &String::from_utf8_lossy(&bytes)] {
            for kind in [ZoneKind::Region, ZoneKind::Keepout] {
                let _ = zone_from_geojson(t, Path::new("f.geojson"), kind, 5, 7, &meta);
            }
        }
    }

    /// GeoJSON-shaped input with wild numbers and shapes is an error or a mask.
    #[test]
    fn wild_polygons_never_panic(
        rings in proptest::collection::vec(
            proptest::collection::vec(
                (prop_oneof![-1e12..1e12f64, -5.0..5.0f64, Just(0.0), Just(1e300), Just(-1e300), Just(2.5)],
                 prop_oneof![-1e12..1e12f64, -5.0..5.0f64, Just(0.0), Just(-1e300), Just(2.5)]),
                0..9),
            0..4),
        close in any::<bool>(),
        wrap in 0u8..4,
        rows in 0u32..6, cols in 0u32..6,
        yaw in -7.0..7.0f64,
    ) {
        let rings: Vec<Ring> = rings.into_iter().map(|mut r| {
            if close && !r.is_empty() { r.push(r[0]); }
            r
        }).collect();
        let p = polygon_json(&rings);
        let text = match wrap {
            0 => p,
            1 => format!(r#"{{"type": "Feature", "geometry": {p}}}"#),
            2 => format!(r#"{{"type": "FeatureCollection", "features": [{{"type": "Feature", "geometry": {p}}}]}}"#),
            _ => format!(r#"{{"type": "MultiPolygon", "coordinates": [{}]}}"#, &p[33..p.len() - 1]),
        };
        let meta = MapMeta::new(0.5, [1.0, -1.0, yaw]);
        for kind in [ZoneKind::Region, ZoneKind::Keepout] {
            if let Ok(m) = zone_from_geojson(&text, Path::new("w.geojson"), kind, rows, cols, &meta) {
                prop_assert_eq!(m.as_slice().len(), (rows * cols) as usize);
            }
        }
    }
}

use super::*;

#[test]
fn a_square_marks_the_cells_whose_centres_are_inside() {
    // 5 rows x 6 columns of 0.5 m from (1, 2): the square spans 1.2..3.8 columns and
    // 0.6..2.8 rows up, so the centres of columns 1-3 and rows up 1-2 (rows 3 and 2)
    let meta = MapMeta::new(0.5, [1.0, 2.0, 0.0]);
    let text = polygon_json(&[rect(1.6, 2.3, 2.9, 3.4)]);
    let region = geo(&text, ZoneKind::Region, 5, 6, &meta);
    assert_eq!(ascii(&region), "......\n......\n.###..\n.###..\n......\n");
    // keep-out: every square the square overlaps, rows up 0-2
    let keepout = geo(&text, ZoneKind::Keepout, 5, 6, &meta);
    assert_eq!(ascii(&keepout), "......\n......\n.###..\n.###..\n.###..\n");
    // a square on the cell boundaries marks exactly its cells, both ways (0.3 m on a
    // 0.1 m grid is not 3 cells in floating point, and must not spill over)
    let meta = MapMeta::new(0.1, [0.0, 0.0, 0.0]);
    let text = polygon_json(&[rect(0.1, 0.1, 0.3, 0.4)]);
    for kind in [ZoneKind::Region, ZoneKind::Keepout] {
        assert_eq!(
            ascii(&geo(&text, kind, 5, 4, &meta)),
            "....\n.##.\n.##.\n.##.\n....\n",
            "{kind:?}"
        );
    }
}

#[test]
fn a_rotated_map_frame_is_undone_before_rasterising() {
    // a quarter turn: the map's columns run along +y, its rows up along -x
    let meta = MapMeta::new(1.0, [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
    // local u in 0..2 (y 0..2), local w in 0..1 (x -1..0): the bottom row's first two
    let text = polygon_json(&[rect(-1.0, 0.0, 0.0, 2.0)]);
    let m = geo(&text, ZoneKind::Region, 3, 3, &meta);
    assert_eq!(ascii(&m), "...\n...\n##.\n");
    assert_eq!(geo(&text, ZoneKind::Keepout, 3, 3, &meta), m);
}

#[test]
fn holes_are_not_in_the_region() {
    let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
    // a hole on the cell boundaries: out of both the region and the keep-out
    let text = polygon_json(&[rect(0.0, 0.0, 6.0, 6.0), rect(2.0, 2.0, 4.0, 4.0)]);
    let want = "######\n######\n##..##\n##..##\n######\n######\n";
    assert_eq!(ascii(&geo(&text, ZoneKind::Region, 6, 6, &meta)), want);
    assert_eq!(ascii(&geo(&text, ZoneKind::Keepout, 6, 6, &meta)), want);
    // a hole from 1.2 to 4.8: its centres 1.5..4.5 are out of the region, but only
    // the squares wholly inside it are out of the keep-out
    let text = polygon_json(&[rect(0.0, 0.0, 6.0, 6.0), rect(1.2, 1.2, 4.8, 4.8)]);
    assert_eq!(
        ascii(&geo(&text, ZoneKind::Region, 6, 6, &meta)),
        "######\n#....#\n#....#\n#....#\n#....#\n######\n"
    );
    assert_eq!(ascii(&geo(&text, ZoneKind::Keepout, 6, 6, &meta)), want);
}

#[test]
fn multipolygons_features_and_collections_are_accepted() {
    let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
    let (a, b) = (rect(0.0, 0.0, 2.0, 2.0), rect(1.0, 1.0, 4.0, 3.0));
    let (pa, pb) = (
        polygon_json(std::slice::from_ref(&a)),
        polygon_json(std::slice::from_ref(&b)),
    );
    let multi = format!(
        r#"{{"type": "MultiPolygon", "coordinates": [[{}], [{}]]}}"#,
        ring_json(&a),
        ring_json(&b)
    );
    let feature = |g: &str| {
        format!(r#"{{"type": "Feature", "properties": {{"name": "x"}}, "geometry": {g}}}"#)
    };
    let collection = format!(
        r#"{{"type": "FeatureCollection", "features": [{}, {}]}}"#,
        feature(&pa),
        feature(&pb)
    );
    // overlapping polygons are united (the overlap is not cancelled by even-odd)
    let want = "....\n.###\n####\n##..\n";
    for text in [&multi, &collection, &feature(&multi)] {
        assert_eq!(
            ascii(&geo(text, ZoneKind::Region, 4, 4, &meta)),
            want,
            "{text}"
        );
    }
    assert_eq!(
        ascii(&geo(&feature(&pa), ZoneKind::Region, 4, 4, &meta)),
        "....\n....\n##..\n##..\n"
    );
    // a collection with one feature to keep out, a third coordinate (altitude) ignored
    let with_z = r#"{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry":
        {"type": "Polygon", "coordinates": [[[3, 3, 9], [4, 3, 9], [4, 4, 9], [3, 4, 9], [3, 3, 9]]]}}]}"#;
    assert_eq!(
        ascii(&geo(with_z, ZoneKind::Keepout, 4, 4, &meta)),
        "...#\n....\n....\n....\n"
    );
}

#[test]
fn every_bad_geojson_is_a_one_line_error() {
    let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
    let g = |t: &str| geo_err(t, ZoneKind::Region, 4, 4, &meta);
    let poly = |coords: &str| format!(r#"{{"type": "Polygon", "coordinates": [{coords}]}}"#);
    // syntax, with line and column
    let e = g("{\n  \"type\": \"Polygon\",\n  \"coordinates\": [[[0, 0],, [1, 1]]]\n}");
    assert!(
        e.starts_with("z.geojson:3:") && e.contains("invalid GeoJSON"),
        "{e}"
    );
    let e = g("");
    assert!(e.contains("invalid GeoJSON"), "{e}");
    // the wrong type
    for (t, word) in [
        (r#"{"type": "Point", "coordinates": [1, 2]}"#, "`Point`"),
        (
            r#"{"type": "LineString", "coordinates": [[1, 2], [3, 4]]}"#,
            "`LineString`",
        ),
        (
            r#"{"type": "GeometryCollection", "geometries": []}"#,
            "`GeometryCollection`",
        ),
        (
            r#"{"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}}"#,
            "`Point`",
        ),
        (r#"{"type": "Feature", "geometry": null}"#, "no geometry"),
        (
            r#"{"type": "FeatureCollection", "features": [{"type": "Polygon", "coordinates": []}]}"#,
            "feature 1: not a GeoJSON Feature",
        ),
        (r#"{"type": "FeatureCollection"}"#, "no \"features\""),
        (
            r#"{"type": "FeatureCollection", "features": []}"#,
            "no polygon",
        ),
        (r#"{"coordinates": []}"#, "no \"type\""),
        (r#"[1, 2]"#, "is an array"),
        (r#"{"type": 3}"#, "\"type\" is a number"),
        (r#"{"type": "Polygon"}"#, "no \"coordinates\""),
        (r#"{"type": "Polygon", "coordinates": []}"#, "has no ring"),
        (
            r#"{"type": "Polygon", "coordinates": [[[0, 0], [1, "a"], [1, 1], [0, 0]]]}"#,
            "position 2 is not a pair of numbers",
        ),
        (
            r#"{"type": "Polygon", "coordinates": [[[0, 0], [1], [1, 1], [0, 0]]]}"#,
            "position 2 has 1 value",
        ),
    ] {
        let e = g(t);
        assert!(e.contains(word), "{t}: {e}");
    }
    // rings: too short, not closed, degenerate
    let e = g(&poly("[[0, 0], [1, 0], [0, 0]]"));
    assert!(
        e.contains("the outer ring of polygon 1 has 3 position(s)") && e.contains("at least 4"),
        "{e}"
    );
    let e = g(&poly("[[0, 0], [3, 0], [3, 3], [0, 3]]"));
    assert!(
        e.contains("is not closed") && e.contains("ends at (0, 3)"),
        "{e}"
    );
    let e = g(&poly("[[0, 0], [3, 0], [3, 0], [0, 0]]"));
    assert!(e.contains("distinct corner"), "{e}");
    // non-finite: JSON cannot write them, an overflowing number is out of range
    let e = g(&poly("[[0, 0], [1e999, 0], [3, 3], [0, 0]]"));
    assert!(e.contains("finite") && e.starts_with("z.geojson:1:"), "{e}");
    let e = check_ring(
        Path::new("z.geojson"),
        "hole 1 of polygon 1",
        vec![(0.0, 0.0), (f64::NAN, 1.0), (1.0, 1.0), (0.0, 0.0)],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("position 2 is (NaN, 1)") && e.contains("finite"),
        "{e}"
    );
    // far too far away
    let e = g(&poly("[[0, 0], [1e300, 0], [3, 3], [0, 0]]"));
    assert!(e.contains("map cells from the map's origin"), "{e}");
    // self-intersection: a bow tie, a ring touching itself, a ring folding back
    let e = g(&poly("[[0, 0], [4, 4], [4, 0], [0, 4], [0, 0]]"));
    assert!(
        e.contains("the outer ring of polygon 1 crosses itself near (2.000, 2.000) m")
            && e.contains("edges 1 and 3 intersect"),
        "{e}"
    );
    let ok_outer = "[[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]]";
    let e = g(&poly(&format!(
        "{ok_outer}, [[1, 1], [3, 1], [2, 2], [3, 3], [1, 3], [2, 2], [1, 1]]"
    )));
    assert!(
        e.contains("hole 1 of polygon 1 crosses itself near (2.000, 2.000) m"),
        "{e}"
    );
    let e = g(&poly("[[0, 0], [4, 0], [2, 0], [2, 3], [0, 0]]"));
    assert!(
        e.contains("crosses itself near (4.000, 0.000) m") && e.contains("overlap"),
        "{e}"
    );
    // the second polygon of a multipolygon in a feature is named
    let e = g(&format!(
        r#"{{"type": "FeatureCollection", "features": [{{"type": "Feature", "geometry": {{"type": "Polygon", "coordinates": [{ok_outer}]}}}},
        {{"type": "Feature", "geometry": {{"type": "MultiPolygon", "coordinates": [[{ok_outer}], [[[0, 0], [4, 4], [4, 0], [0, 4], [0, 0]]]]}}}}]}}"#
    ));
    assert!(
        e.contains("the outer ring of polygon 3 (feature 2) crosses itself"),
        "{e}"
    );
    // wholly outside the map, for both kinds
    let far = poly("[[10, 10], [12, 10], [12, 12], [10, 10]]");
    for kind in [ZoneKind::Region, ZoneKind::Keepout] {
        let e = geo_err(&far, kind, 4, 4, &meta);
        assert!(
            e.contains("polygon 1 lies wholly outside the map")
                && e.contains("x 10.000..12.000 m")
                && e.contains("the map spans x 0.000..4.000 m, y 0.000..4.000 m")
                && e.contains("not longitude and latitude"),
            "{e}"
        );
    }
    // touching the map only along its edge is outside too
    let e = g(&poly("[[4, 0], [5, 0], [5, 4], [4, 4], [4, 0]]"));
    assert!(e.contains("wholly outside"), "{e}");
    // inside a cell but around no centre: an empty region, a one-cell keep-out
    let tiny = poly("[[1.1, 1.1], [1.3, 1.1], [1.3, 1.3], [1.1, 1.1]]");
    let e = g(&tiny);
    assert!(
        e.contains("empty region") && e.contains("no map cell centre"),
        "{e}"
    );
    assert_eq!(geo(&tiny, ZoneKind::Keepout, 4, 4, &meta).count(), 1);
    // a map frame that cannot work
    let bad = MapMeta::new(0.0, [0.0; 3]);
    let e = geo_err(&poly(ok_outer), ZoneKind::Region, 4, 4, &bad);
    assert!(e.contains("resolution 0"), "{e}");
}

#[test]
fn self_crossing_is_checked_up_to_5000_edges() {
    let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
    // a bow tie with many corners along its first edge
    let bow_tie = |n: usize| {
        let mut ring: Ring = (0..n)
            .map(|i| (4.0 * i as f64 / n as f64, 4.0 * i as f64 / n as f64))
            .collect();
        ring.extend([(4.0, 4.0), (4.0, 0.0), (0.0, 4.0), (0.0, 0.0)]);
        polygon_json(&[ring])
    };
    let small = bow_tie(4_997); // 5 000 edges
    assert!(geo_err(&small, ZoneKind::Keepout, 4, 4, &meta).contains("crosses itself"));
    let big = bow_tie(4_998); // 5 001 edges: not checked
    assert!(geo(&big, ZoneKind::Keepout, 4, 4, &meta).count() > 0);
}

#[test]
fn a_large_map_is_rasterised_quickly() {
    // 2000 x 2000 cells of 0.05 m, a 100-corner star polygon over most of it
    let meta = MapMeta::new(0.05, [-50.0, -50.0, 0.0]);
    let radii: Vec<f64> = (0..100)
        .map(|i| if i % 2 == 0 { 48.0 } else { 30.0 })
        .collect();
    let text = polygon_json(&[star(0.0, 0.0, &radii, 0.0, &[0.0; 100])]);
    let t = std::time::Instant::now();
    let region = geo(&text, ZoneKind::Region, 2000, 2000, &meta);
    let keepout = geo(&text, ZoneKind::Keepout, 2000, 2000, &meta);
    let took = t.elapsed();
    // the star's area (50 triangles of two sides 48 and 30 m) in cells
    let area = 100.0 * 0.5 * 48.0 * 30.0 * (std::f64::consts::TAU / 100.0).sin() / 0.0025;
    let n = region.count() as f64;
    assert!((n - area).abs() < 0.001 * area, "{n} vs {area}");
    assert!(keepout.count() > region.count());
    assert!(took.as_secs_f64() < 1.0, "took {took:?}");
}

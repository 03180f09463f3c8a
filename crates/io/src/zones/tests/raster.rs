use super::*;

#[test]
fn a_mask_drawn_from_a_polygon_by_centres_gives_the_same_region() {
    let d = TempDir::new("drawn");
    for yaw in [0.0, 0.4] {
        let meta = MapMeta::new(0.1, [-1.3, 0.7, yaw]);
        let (rows, cols) = (20, 30);
        let (cx, cy) = meta.local_to_map(1.4, 1.1);
        let radii = [0.9, 0.4, 1.2, 0.7, 1.0, 0.3, 0.8, 1.3, 0.6];
        let ring = star(
            cx,
            cy,
            &radii,
            0.3,
            &[0.1, -0.3, 0.5, 0.0, 0.2, -0.6, 0.4, 0.9, -0.2],
        );
        let text = polygon_json(&[ring]);
        let want = geo(&text, ZoneKind::Region, rows, cols, &meta);
        assert!(want.count() > 100 && want.count() < 600, "{}", want.count());
        let cells = want.as_slice().to_vec();
        let black = |i: usize| if cells[i] { 0 } else { 254 };
        d.file("region.pgm", pgm(rows, cols, black));
        let y = d.file("region.yaml", yaml("region.pgm", 0.1, meta.origin, 0));
        assert_eq!(
            load_zone(&y, ZoneKind::Region, rows, cols, Some(&meta)).unwrap(),
            want
        );
        // the same geometry resampled for keep-out changes nothing either
        assert_eq!(
            load_zone(&y, ZoneKind::Keepout, rows, cols, Some(&meta)).unwrap(),
            want
        );
        // negate: 1 marks the white pixels, as map_server would call them occupied
        d.file("white.pgm", pgm(rows, cols, |i| 255 - black(i)));
        let y = d.file("white.yaml", yaml("white.pgm", 0.1, meta.origin, 1));
        assert_eq!(
            load_zone(&y, ZoneKind::Region, rows, cols, Some(&meta)).unwrap(),
            want
        );
        // a plain image of the map's size, PGM or PNG, with or without a frame
        let p = d.file("plain.pgm", pgm(rows, cols, black));
        assert_eq!(
            load_zone(&p, ZoneKind::Region, rows, cols, None).unwrap(),
            want
        );
        assert_eq!(
            load_zone(&p, ZoneKind::Region, rows, cols, Some(&meta)).unwrap(),
            want
        );
        let img = image::GrayImage::from_fn(cols, rows, |c, r| {
            image::Luma([black((r * cols + c) as usize)])
        });
        let png = d.0.join("plain.png");
        img.save(&png).unwrap();
        assert_eq!(
            load_zone(&png, ZoneKind::Region, rows, cols, None).unwrap(),
            want
        );
    }
}

#[test]
fn plain_images_use_map_servers_default_threshold() {
    let d = TempDir::new("threshold");
    // p = (255 - v) / 255 > 0.65 means v < 89.25: 89 is marked, 90 is not; 205 (unknown
    // in a map) is not marked
    let p = d.file("t.pgm", b"P2\n4 1\n255\n89 90 205 0\n");
    let m = load_zone(&p, ZoneKind::Keepout, 1, 4, None).unwrap();
    assert_eq!(m.as_slice(), &[true, false, false, true]);
}

#[test]
fn a_coarser_shifted_keepout_mask_is_resampled_conservatively() {
    let d = TempDir::new("coarse");
    // the map: 4 x 4 cells of 1 m from (0, 0). The mask: 2 x 2 cells of 2 m from
    // (0.5, 1), marked bottom-left (x 0.5..2.5, y 1..3) and top-right (x 2.5..4.5,
    // y 3..5).
    let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
    d.file("k.pgm", b"P2\n2 2\n255\n254 0\n0 254\n");
    let y = d.file("k.yaml", yaml("k.pgm", 2.0, [0.5, 1.0, 0.0], 0));
    let keepout = load_zone(&y, ZoneKind::Keepout, 4, 4, Some(&meta)).unwrap();
    // bottom-left overlaps columns 0-2 (0.5..2.5) and rows up 1-2 (1..3, not row up 0
    // or 3, which only touch it); top-right columns 2-3 and row up 3
    assert_eq!(ascii(&keepout), "..##\n###.\n###.\n....\n");
    // as a region, by centres: bottom-left holds the centres 0.5, 1.5 (columns) and
    // 1.5, 2.5 (up); top-right 2.5, 3.5 and 3.5
    let region = load_zone(&y, ZoneKind::Region, 4, 4, Some(&meta)).unwrap();
    assert_eq!(ascii(&region), "..##\n##..\n##..\n....\n");
    // a mask 0.25 m finer than the map, one marked pixel at x 1.75..2, y 0.5..0.75:
    // forbids the one map cell it lies in, and no region cell has its centre there
    let mut px = vec![254u8; 16 * 16];
    px[(15 - 2) * 16 + 7] = 0;
    let mut bytes = b"P5\n16 16\n255\n".to_vec();
    bytes.extend(px);
    d.file("f.pgm", bytes);
    let y = d.file("f.yaml", yaml("f.pgm", 0.25, [0.0, 0.0, 0.0], 0));
    assert_eq!(
        ascii(&load_zone(&y, ZoneKind::Keepout, 4, 4, Some(&meta)).unwrap()),
        "....\n....\n....\n.#..\n"
    );
    let e = load_zone(&y, ZoneKind::Region, 4, 4, Some(&meta))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("empty region") && e.contains("1 marked pixels"),
        "{e}"
    );
    // an equal non-zero yaw is fine: the same mask in a map turned by 0.5 rad
    let turned = MapMeta::new(1.0, [0.0, 0.0, 0.5]);
    let (ox, oy) = turned.local_to_map(0.5, 1.0);
    let y = d.file("t.yaml", yaml("k.pgm", 2.0, [ox, oy, 0.5], 0));
    assert_eq!(
        load_zone(&y, ZoneKind::Keepout, 4, 4, Some(&turned)).unwrap(),
        keepout
    );
}

#[test]
fn planned_cells_need_all_fine_cells_for_the_region_and_any_for_keepout() {
    let tool_of_2 = ReduceOptions {
        tool_cells: 2,
        ..Default::default()
    };
    let grid = Grid::from_ascii("....\n....\n....\n....").unwrap();
    let r = reduce(&grid, None, &tool_of_2).unwrap();
    // blocks: top-left all 4 marked, top-right 1, bottom-left none, bottom-right 3
    let fine = CellMask::from_cells(
        4,
        4,
        "##.#|##..|..##|...#"
            .chars()
            .filter(|&c| c != '|')
            .map(|c| c == '#')
            .collect(),
    )
    .unwrap();
    assert_eq!(ascii(&fine.on_planned(ZoneKind::Region, &r)), "#.\n..\n");
    assert_eq!(ascii(&fine.on_planned(ZoneKind::Keepout, &r)), "##\n.#\n");
    // covered cells count as a region does: all fine cells done
    assert_eq!(ascii(&fine.on_planned(ZoneKind::Covered, &r)), "#.\n..\n");
    // 3 x 3 fine with k = 2: the top planned row holds fine row 0 only (aligned to the
    // bottom edge), so two marked fine cells fill the top-left planned cell
    let grid = Grid::from_ascii("...\n...\n...").unwrap();
    let r = reduce(&grid, None, &tool_of_2).unwrap();
    let fine = CellMask::from_cells(
        3,
        3,
        vec![true, true, false, true, false, false, false, false, false],
    )
    .unwrap();
    assert_eq!(ascii(&fine.on_planned(ZoneKind::Region, &r)), "#.\n..\n");
    assert_eq!(ascii(&fine.on_planned(ZoneKind::Keepout, &r)), "#.\n#.\n");
    // k = 1 is the identity for both
    let r = reduce(&grid, None, &ReduceOptions::default()).unwrap();
    assert_eq!(fine.on_planned(ZoneKind::Region, &r), fine);
    assert_eq!(fine.on_planned(ZoneKind::Keepout, &r), fine);
}

#[test]
fn every_bad_zone_file_is_a_one_line_error() {
    let d = TempDir::new("files");
    let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
    let err = |p: &Path, kind: ZoneKind, meta: Option<&MapMeta>| {
        let e = load_zone(p, kind, 4, 4, meta).unwrap_err().to_string();
        assert!(!e.contains('\n') && e.contains("expected"), "{e}");
        assert!(
            e.starts_with(&p.display().to_string()),
            "names the file: {e}"
        );
        e
    };
    // unreadable, each format
    for name in ["missing.geojson", "missing.yaml", "missing.pgm"] {
        let e = err(&d.0.join(name), ZoneKind::Keepout, Some(&meta));
        assert!(e.contains("cannot read the keep-out file"), "{e}");
    }
    let e = err(&d.file("zone.txt", "x"), ZoneKind::Region, Some(&meta));
    assert!(e.contains("unknown region file format"), "{e}");
    // GeoJSON (and a YAML mask) on a map without a frame
    let g = d.file("r.geojson", polygon_json(&[rect(0.0, 0.0, 1.0, 1.0)]));
    let e = err(&g, ZoneKind::Region, None);
    assert!(
        e.contains("a GeoJSON zone needs a map with a frame")
            && e.contains("mask of the map's size, 4 x 4 pixels"),
        "{e}"
    );
    let e = err(
        &d.file("m.yaml", yaml("m.pgm", 1.0, [0.0; 3], 0)),
        ZoneKind::Keepout,
        None,
    );
    assert!(
        e.contains("a ROS YAML zone needs a map with a frame"),
        "{e}"
    );
    // not UTF-8, with position
    let e = err(
        &d.file("bin.geojson", b"{\"type\": \"\xff\"}"),
        ZoneKind::Region,
        Some(&meta),
    );
    assert!(e.contains(":1:") && e.contains("not UTF-8"), "{e}");
    // a plain image of the wrong size, and an undecodable one
    let p = d.file("small.pgm", pgm(2, 3, |_| 0));
    let e = err(&p, ZoneKind::Keepout, Some(&meta));
    assert!(
        e.contains("is 3 x 2 pixels (width x height) but the map is 4 x 4 cells"),
        "{e}"
    );
    let e = err(
        &d.file("junk.png", b"not an image"),
        ZoneKind::Keepout,
        None,
    );
    assert!(e.contains("PNG"), "{e}");
    // an empty region: no marked pixel (plain and YAML); an empty keep-out is fine
    let white = d.file("white.pgm", pgm(4, 4, |_| 254));
    let e = err(&white, ZoneKind::Region, None);
    assert!(e.contains("empty region: the mask marks no pixel"), "{e}");
    assert_eq!(
        load_zone(&white, ZoneKind::Keepout, 4, 4, None)
            .unwrap()
            .count(),
        0
    );
    let y = d.file("white.yaml", yaml("white.pgm", 1.0, [0.0; 3], 0));
    let e = err(&y, ZoneKind::Region, Some(&meta));
    assert!(e.contains("empty region"), "{e}");
    // nothing covered yet is no error, plain or YAML
    for f in [&white, &y] {
        let m = load_zone(f, ZoneKind::Covered, 4, 4, Some(&meta)).unwrap();
        assert_eq!(m.count(), 0);
    }
    // a YAML mask wholly beside the map
    d.file("black.pgm", pgm(4, 4, |_| 0));
    let y = d.file("beside.yaml", yaml("black.pgm", 1.0, [4.0, 0.0, 0.0], 0));
    let e = err(&y, ZoneKind::Keepout, Some(&meta));
    assert!(
        e.contains("all 16 marked pixels of the keep-out mask lie outside the map")
            && e.contains("the mask spans x 4.000..8.000 m"),
        "{e}"
    );
    let e = err(&y, ZoneKind::Region, Some(&meta));
    assert!(
        e.contains("empty region: none of the mask's 16 marked pixels"),
        "{e}"
    );
    // a rotated mask
    let y = d.file("rot.yaml", yaml("black.pgm", 1.0, [0.0, 0.0, 0.1], 0));
    let e = err(&y, ZoneKind::Keepout, Some(&meta));
    assert!(
        e.contains("rotated by 5.730 degrees") && e.contains("cannot be resampled"),
        "{e}"
    );
    // a full turn is no rotation
    let y = d.file(
        "turn.yaml",
        yaml("black.pgm", 1.0, [0.0, 0.0, std::f64::consts::TAU], 0),
    );
    assert_eq!(
        load_zone(&y, ZoneKind::Keepout, 4, 4, Some(&meta))
            .unwrap()
            .count(),
        16
    );
    // a bad YAML mask is reported by the map reader (same messages as for maps)
    let y = d.file("bad.yaml", "image: black.pgm\nresolution: -1\n");
    let e = err(&y, ZoneKind::Keepout, Some(&meta));
    assert!(e.contains("`resolution` is -1"), "{e}");
    let y = d.file("noimg.yaml", yaml("none.pgm", 1.0, [0.0; 3], 0));
    let e = err(&y, ZoneKind::Keepout, Some(&meta));
    assert!(e.contains("named by `image:`"), "{e}");
    // GeoJSON errors through the file reader name the file
    let e = err(
        &d.file("bad.json", "{\"type\": \"Point\"}"),
        ZoneKind::Keepout,
        Some(&meta),
    );
    assert!(e.contains("`Point`"), "{e}");
}

//! `boustro plan` on robot maps: ROS map_server YAML, plain images, tool size, inflation,
//! and the robot outputs (waypoints in JSON, CSV, ROS path, GeoJSON, PNG, planned grid).
//! Tests on the shared maps (`BOUSTRO_SHARED_MAPS`, default `../shared/maps` beside the
//! workspace) print "SKIPPED: ..." and pass when those maps are absent.

mod common;
use common::{boustro, stderr, stdout, tempdir};

use std::path::{Path, PathBuf};
use std::process::Output;

use boustro_testkit::shared;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn assert_error(o: &Output, needle: &str) {
    assert_eq!(
        o.status.code(),
        Some(2),
        "stdout: {}\nstderr: {}",
        stdout(o),
        stderr(o)
    );
    let err = stderr(o);
    assert!(err.contains(needle), "stderr lacks {needle:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// A 12 x 12 room at 0.1 m per pixel with a 2 x 2 pillar, 205-grey unknown border.
fn write_room(dir: &Path) -> PathBuf {
    let mut pixels = Vec::new();
    for r in 0..12u32 {
        for c in 0..12u32 {
            let v = if r == 0 || c == 0 || r == 11 || c == 11 {
                205
            } else if (5..7).contains(&r) && (5..7).contains(&c) {
                0
            } else {
                254
            };
            pixels.push(v);
        }
    }
    let mut pgm = b"P5\n# CREATOR: test\n12 12\n255\n".to_vec();
    pgm.extend(pixels);
    std::fs::write(dir.join("room.pgm"), pgm).unwrap();
    let yaml = dir.join("room.yaml");
    std::fs::write(
        &yaml,
        "image: room.pgm\nresolution: 0.1\norigin: [-0.6, -0.6, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    yaml
}

#[test]
fn ros_room_at_tool_size_writes_every_output() {
    let d = tempdir("room");
    let yaml = write_room(&d);
    let (json, csv, ros, geo, png, grid) = (
        d.join("p.json"),
        d.join("p.csv"),
        d.join("p.yaml"),
        d.join("p.geojson"),
        d.join("p.png"),
        d.join("planned.map"),
    );
    let o = boustro(&[
        "plan",
        s(&yaml),
        "--tool-size",
        "0.2",
        "--json",
        s(&json),
        "--csv",
        s(&csv),
        "--ros-path",
        s(&ros),
        "--geojson",
        s(&geo),
        "--png",
        s(&png),
        "--export-grid",
        s(&grid),
        "--waypoints",
        "turns",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    // 10 x 10 free interior minus a 2 x 2 pillar = 96 free; blocks of 2 aligned to the
    // bottom-left corner: 6 x 6 coarse cells, the border ring blocked
    assert!(
        out.contains("12 x 12 cells of 0.1 m; 96 free, 4 occupied, 44 unknown"),
        "{out}"
    );
    assert!(
        out.contains("tool 0.2 m = 2 x 2 cells of 0.1 m; planned on 6 x 6 cells"),
        "{out}"
    );
    assert!(out.contains("uncoverable"), "{out}");
    assert!(out.contains("validator   valid"), "{out}");
    // the exported grid is the planned grid
    let planned = std::fs::read_to_string(&grid).unwrap();
    assert!(
        planned.starts_with("type octile\nheight 6\nwidth 6\nmap\n"),
        "{planned}"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["rows"], 6);
    assert_eq!(doc["resolution_m"], 0.2);
    assert_eq!(doc["origin"], serde_json::json!([-0.6, -0.6, 0.0]));
    assert_eq!(doc["valid"], true);
    let rows: Vec<&str> = planned.lines().skip(4).collect();
    for cell in doc["path"].as_array().unwrap() {
        let (r, c) = (
            cell[0].as_u64().unwrap() as usize,
            cell[1].as_u64().unwrap() as usize,
        );
        assert_eq!(
            rows[r].as_bytes()[c],
            b'.',
            "path cell {r},{c} is free in the exported grid"
        );
    }
    // waypoints: turning points, in metres, inside the room
    let wps = doc["waypoints"].as_array().unwrap();
    assert!(wps.len() >= 2 && wps.len() < doc["path"].as_array().unwrap().len());
    for w in wps {
        let (x, y) = (w["x"].as_f64().unwrap(), w["y"].as_f64().unwrap());
        assert!((-0.5..0.5).contains(&x) && (-0.5..0.5).contains(&y), "{w}");
        assert!(w["yaw"].as_f64().unwrap().abs() <= std::f64::consts::PI + 1e-12);
    }
    let first = &wps[0];
    let csv = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(csv.lines().next(), Some("x,y,yaw,kind"));
    assert_eq!(csv.lines().count(), wps.len() + 1);
    let fields: Vec<f64> = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .take(3)
        .map(|f| f.parse().unwrap())
        .collect();
    // no zones: every waypoint covers
    assert!(csv.lines().skip(1).all(|l| l.ends_with(",cover")), "{csv}");
    assert!((fields[0] - first["x"].as_f64().unwrap()).abs() < 1e-6);
    let ros = std::fs::read_to_string(&ros).unwrap();
    assert!(
        ros.starts_with("header:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: map\nposes:\n")
    );
    assert_eq!(ros.matches("orientation:").count(), wps.len());
    let geo: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&geo).unwrap()).unwrap();
    assert_eq!(geo["geometry"]["type"], "LineString");
    assert_eq!(
        geo["geometry"]["coordinates"].as_array().unwrap().len(),
        wps.len()
    );
    let png = std::fs::read(&png).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn unknown_free_and_tool_cells() {
    let d = tempdir("unknown");
    let yaml = write_room(&d);
    let json = d.join("p.json");
    let o = boustro(&["plan", s(&yaml), "--unknown", "free", "--json", s(&json)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    // the unknown ring is free now: 144 - 4 pillar cells
    assert_eq!(doc["metrics"]["free_cells"], 140);
    assert_eq!(doc["resolution_m"], 0.1);
    assert_eq!(
        doc["waypoints"].as_array().unwrap().len(),
        doc["path"].as_array().unwrap().len()
    );
    let o = boustro(&["plan", s(&yaml), "--tool-cells", "3", "--partial-cells"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("planned on 4 x 4 cells"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn plain_image_with_resolution() {
    let d = tempdir("image");
    // P2 with comments: a 4 x 4 white floor with one black pixel
    std::fs::write(
        d.join("floor.pgm"),
        "P2\n# a floor\n4 4\n# maxval\n255\n255 255 255 255\n255 255 255 0\n255 255 255 255\n255 255 255 255\n",
    )
    .unwrap();
    let csv = d.join("f.csv");
    let o = boustro(&[
        "plan",
        s(&d.join("floor.pgm")),
        "--resolution",
        "0.5",
        "--tool-size",
        "1.0",
        "--csv",
        s(&csv),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("planned on 2 x 2 cells (3 free)"), "{out}");
    assert!(out.contains("uncoverable 0.75 m² of 3.75 m² free"), "{out}");
    let csv = std::fs::read_to_string(&csv).unwrap();
    // three free coarse cells in an L: at least 3 waypoints after the header
    assert!(
        csv.starts_with("x,y,yaw,kind\n") && csv.lines().count() >= 4,
        "{csv}"
    );
    // waypoints without a resolution are refused before planning
    let o = boustro(&[
        "plan",
        s(&d.join("floor.pgm")),
        "--csv",
        s(&d.join("x.csv")),
    ]);
    assert_error(&o, "--csv needs map coordinates");
    assert!(!d.join("x.csv").exists());
    // .map output is unchanged: no map-frame keys in JSON
    let json = d.join("h1.json");
    let o = boustro(&["plan", "maps/h1.map", "--json", s(&json)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(
        doc.get("waypoints").is_none()
            && doc.get("resolution_m").is_none()
            && doc.get("origin").is_none()
    );
}

#[test]
fn bad_robot_inputs_exit_2_with_one_line() {
    let d = tempdir("bad");
    let yaml = write_room(&d);
    let bad = d.join("bad.yaml");
    std::fs::write(&bad, "image: room.pgm\nresolution: -1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n").unwrap();
    assert_error(&boustro(&["plan", s(&bad)]), "bad.yaml: `resolution` is -1");
    std::fs::write(&bad, "image: gone.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n").unwrap();
    assert_error(&boustro(&["plan", s(&bad)]), "cannot read the image");
    std::fs::write(&bad, ": : [\n").unwrap();
    assert_error(&boustro(&["plan", s(&bad)]), "bad.yaml:");
    std::fs::write(d.join("t.pgm"), b"P5\n8 8\n255\n\xfe\xfe").unwrap();
    assert_error(
        &boustro(&["plan", s(&d.join("t.pgm"))]),
        "t.pgm: cannot decode the image",
    );
    assert_error(
        &boustro(&["plan", s(&yaml), "--tool-size", "0.01"]),
        "smaller than one map cell",
    );
    assert_error(
        &boustro(&["plan", s(&yaml), "--resolution", "1"]),
        "--resolution is for maps without one",
    );
    assert_error(
        &boustro(&["plan", s(&yaml), "--free-threshold", "200"]),
        "--free-threshold is for plain images",
    );
    assert_error(
        &boustro(&["plan", "maps/h1.map", "--tool-size", "0.3"]),
        "--tool-size needs map coordinates",
    );
    assert_error(
        &boustro(&["plan", s(&yaml), "--png", s(&d.join("no/such/dir/x.png"))]),
        "does not exist",
    );
    assert_error(
        &boustro(&["plan", s(&yaml), "--tool-size", "5"]),
        "no free cell",
    );
}

#[test]
fn turtlebot3_example_from_the_help() {
    let Some(map) = shared("ros/turtlebot3/map.yaml") else {
        return;
    };
    let d = tempdir("tb3");
    let png = d.join("out.png");
    let ros = d.join("path.yaml");
    let o = boustro(&[
        "plan",
        s(&map),
        "--tool-size",
        "0.3",
        "--png",
        s(&png),
        "--ros-path",
        s(&ros),
        "--waypoints",
        "turns",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("384 x 384 cells of 0.05 m; 7939 free, 795 occupied, 138722 unknown"),
        "{out}"
    );
    assert!(out.contains("planned on 64 x 64 cells (167 free)"), "{out}");
    assert!(out.contains("validator   valid: 167 of 167"), "{out}");
    assert!(
        out.contains("uncoverable 4.82 m² of 19.85 m² free"),
        "{out}"
    );
    let img = std::fs::read(&png).unwrap();
    assert!(img.len() < 300_000);
    assert!(
        std::fs::read_to_string(&ros)
            .unwrap()
            .contains("frame_id: map")
    );
}

#[test]
fn depot_reads_its_thresholds() {
    let Some(map) = shared("ros/depot/depot.yaml") else {
        return;
    };
    let o = boustro(&["plan", s(&map), "--tool-size", "0.3", "--inflate", "0.1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    // grey 205 is free with the depot's free_thresh 0.25: no unknown cells at all
    assert!(
        out.contains("free_thresh 0.25): 307 x 604 cells of 0.05 m; 179481 free, 5947 occupied\n"),
        "{out}"
    );
    assert!(out.contains("validator   valid"), "{out}");
}

#[test]
fn coverage_png_map() {
    let Some(map) = shared("coverage/grid.yaml") else {
        return;
    };
    let o = boustro(&["plan", s(&map), "--tool-size", "0.25"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("validator   valid"), "{}", stdout(&o));
    assert!(
        stdout(&o).contains("planned on 60 x 60 cells (3232 free)"),
        "{}",
        stdout(&o)
    );
    // the PNG alone as a plain image, given the same resolution
    let o = boustro(&[
        "plan",
        s(&map.with_file_name("grid.png")),
        "--resolution",
        "0.05",
        "--tool-size",
        "0.25",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("planned on 60 x 60 cells (3232 free)"),
        "{}",
        stdout(&o)
    );
}

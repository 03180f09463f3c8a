//! `boustro plan MAP --robots K` end to end: the team JSON document, the pictures, the
//! per-robot waypoint files (`out-0.csv`, `out-1.csv`, ...), the summary lines, given and
//! spread starts, and the errors (exit code 2, one line, no panic). Single-robot plans
//! keep taking one `--start`.

mod common;
use common::{boustro, stderr, stdout, tempdir};

use std::path::Path;
use std::process::Output;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn assert_ok(o: &Output) {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stdout: {}\nstderr: {}",
        stdout(o),
        stderr(o)
    );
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
    assert!(err.contains("expected"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_team_writes_its_document_pictures_and_summary() {
    let dir = tempdir("team-outputs");
    let (json, svg, png) = (
        dir.join("team.json"),
        dir.join("team.svg"),
        dir.join("team.png"),
    );
    let o = boustro(&[
        "plan",
        "maps/h3.map",
        "--robots",
        "3",
        "--json",
        s(&json),
        "--svg",
        s(&svg),
        "--png",
        s(&png),
    ]);
    assert_ok(&o);
    let out = stdout(&o);
    for line in [
        "robots      3 (best, 8-connected), starts spread over the largest free area",
        "robot 0     start ",
        "robot 1     start ",
        "robot 2     start ",
        "makespan    ",
        "lower bound ",
        "makespan / bound ",
        "validator   valid: 3 robots cover 2213 of 2213 reachable cells, none twice",
    ] {
        assert!(out.contains(line), "summary lacks {line:?}:\n{out}");
    }
    assert!(!out.contains("robot 3 "), "{out}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["kind"], "team");
    assert_eq!(doc["valid"], true);
    let robots = doc["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 3);
    let mut cells = 0;
    let mut makespan: f64 = 0.0;
    for (i, r) in robots.iter().enumerate() {
        assert_eq!(r["robot"], i);
        assert_eq!(r["path"][0], r["start"]);
        assert_eq!(r["valid"], true);
        cells += r["cells_covered"].as_u64().unwrap();
        makespan = makespan.max(r["length"].as_f64().unwrap());
        assert!(!r["cover"].as_array().unwrap().is_empty());
        assert!(!r["area"].as_array().unwrap().is_empty());
    }
    assert_eq!(cells, 2213);
    assert_eq!(doc["makespan"].as_f64().unwrap(), makespan);
    let bound = doc["lower_bound"]["value"].as_f64().unwrap();
    assert!(bound > 0.0 && makespan >= bound);
    assert_eq!(doc["lower_bound"]["cells"], 2213);
    assert_eq!(doc["unreachable"].as_array().unwrap().len(), 14);
    // the summary's makespan is the document's
    assert!(
        out.contains(&format!("makespan    {makespan:.3} ")),
        "{out}"
    );
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("robot 2"), "{svg}");
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
}

#[test]
fn per_robot_waypoint_files_are_numbered() {
    let dir = tempdir("team-waypoints");
    let csv = dir.join("path.csv");
    let ros = dir.join("path.yaml");
    let geo = dir.join("path.geojson");
    let json = dir.join("team.json");
    let o = boustro(&[
        "plan",
        "maps/h2.map",
        "--resolution",
        "0.5",
        "--robots",
        "2",
        "--start",
        "14,0",
        "--start",
        "0,14",
        "--csv",
        s(&csv),
        "--ros-path",
        s(&ros),
        "--geojson",
        s(&geo),
        "--json",
        s(&json),
    ]);
    assert_ok(&o);
    assert!(stdout(&o).contains("starts given"), "{}", stdout(&o));
    assert!(!csv.exists(), "no single file without the robot's number");
    for i in 0..2 {
        let text = std::fs::read_to_string(dir.join(format!("path-{i}.csv"))).unwrap();
        assert!(text.starts_with("x,y,yaw,kind\n"), "{text}");
        assert!(text.lines().count() > 10);
        let y = std::fs::read_to_string(dir.join(format!("path-{i}.yaml"))).unwrap();
        assert!(y.contains("frame_id: map"));
        let g: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(format!("path-{i}.geojson"))).unwrap(),
        )
        .unwrap();
        assert_eq!(g["type"], "Feature");
    }
    assert!(!dir.join("path-2.csv").exists());
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["robots"][0]["start"], serde_json::json!([14, 0]));
    assert_eq!(doc["robots"][1]["start"], serde_json::json!([0, 14]));
    assert_eq!(doc["resolution_m"], 0.5);
    let wps = doc["robots"][1]["waypoints"].as_array().unwrap();
    assert_eq!(
        wps.len(),
        doc["robots"][1]["path"].as_array().unwrap().len()
    );
}

#[test]
fn start_poses_place_the_robots() {
    let dir = tempdir("team-poses");
    let json = dir.join("team.json");
    // cell (r, c) of a 15-row map at 1 m per cell has its centre at (c + 0.5, 14 - r + 0.5)
    let o = boustro(&[
        "plan",
        "maps/h2.map",
        "--resolution",
        "1",
        "--robots",
        "2",
        "--start-pose",
        "0.5,0.5",
        "--start-pose",
        "14.5,14.5",
        "--json",
        s(&json),
    ]);
    assert_ok(&o);
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["robots"][0]["start"], serde_json::json!([14, 0]));
    assert_eq!(doc["robots"][1]["start"], serde_json::json!([0, 14]));
}

#[test]
fn bad_team_input_is_one_line_and_exit_2() {
    assert_error(
        &boustro(&["plan", "maps/h2.map", "--start", "14,0", "--start", "0,14"]),
        "--start is given 2 times but there is one robot",
    );
    assert_error(
        &boustro(&["plan", "maps/h2.map", "--robots", "3", "--start", "14,0"]),
        "--robots 3 but --start is given once",
    );
    assert_error(
        &boustro(&[
            "plan",
            "maps/h2.map",
            "--robots",
            "2",
            "--start",
            "14,0",
            "--start",
            "14,0",
        ]),
        "robots 0 and 1 both start at 14,0",
    );
    assert_error(
        &boustro(&["plan", "maps/h1.map", "--robots", "0"]),
        "--robots 0",
    );
    assert_error(
        &boustro(&["plan", "maps/h1.map", "--robots", "500"]),
        "500 robots but the largest free area has",
    );
    assert_error(
        &boustro(&["plan", "maps/h2.map", "--robots", "2", "--end", "0,0"]),
        "--end is not available with --robots",
    );
    assert_error(
        &boustro(&["plan", "maps/h1.map", "maps/h2.map", "--robots", "2"]),
        "--robots plans one map",
    );
    assert_error(
        &boustro(&[
            "plan",
            "maps/h2.map",
            "--robots",
            "2",
            "--start",
            "14,0",
            "--start",
            "99,99",
        ]),
        "robot 1: start 99,99 is outside",
    );
}

#[test]
fn one_robot_still_takes_one_start() {
    let o = boustro(&["plan", "maps/h2.map", "--start", "14,0"]);
    assert_ok(&o);
    assert!(stdout(&o).contains("planner     best (8-connected), start 14,0"));
    // --robots 1 plans the same walk as the single robot's plan
    let dir = tempdir("team-one");
    let (a, b) = (dir.join("one.json"), dir.join("team.json"));
    assert_ok(&boustro(&[
        "plan",
        "maps/h2.map",
        "--start",
        "14,0",
        "--json",
        s(&a),
    ]));
    assert_ok(&boustro(&[
        "plan",
        "maps/h2.map",
        "--robots",
        "1",
        "--start",
        "14,0",
        "--json",
        s(&b),
    ]));
    let one: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&a).unwrap()).unwrap();
    let team: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&b).unwrap()).unwrap();
    assert_eq!(one["path"], team["robots"][0]["path"]);
}

#[test]
fn the_readme_team_example_is_the_binarys_output() {
    let readme = std::fs::read_to_string(common::repo().join("README.md")).unwrap();
    let intro = "Example (`boustro plan maps/h3.map --robots 4`):\n\n```\n";
    let at = readme.find(intro).expect("the README's team example") + intro.len();
    let block = &readme[at..at + readme[at..].find("```").unwrap()];
    let o = boustro(&["plan", "maps/h3.map", "--robots", "4"]);
    assert_ok(&o);
    assert_eq!(
        block,
        stdout(&o),
        "README.md's team example is stale: paste the output above"
    );
}

/// `--robots K --max-seconds S`: the summary says whether the limit cut the team plan.
#[test]
fn a_time_limit_on_a_team_is_reported() {
    let o = boustro(&["plan", "maps/h3.map", "--robots", "3", "--max-seconds", "0"]);
    assert_ok(&o);
    let out = stdout(&o);
    assert!(out.contains("time limit  0 s: reached, "), "{out}");
    assert!(out.contains("validator   valid"), "{out}");
    let o = boustro(&[
        "plan",
        "maps/h3.map",
        "--robots",
        "3",
        "--max-seconds",
        "3600",
    ]);
    assert_ok(&o);
    assert!(stdout(&o).contains("time limit  3600 s: not reached"));
}

//! The `boustro` binary end to end: outputs, JSON schema, and errors (exit code 2, one
//! clear line on stderr, no panic).

mod common;
use common::{boustro, stderr, stdout, tempdir};

use std::path::Path;
use std::process::Output;

/// A JSON file the binary wrote.
fn read_json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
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
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
}

#[test]
fn plan_prints_a_summary() {
    // the paper's method: its segments and transitions
    let o = boustro(&["plan", "maps/h2.map", "--planner", "paper"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("planner     paper (8-connected), start 14,0"),
        "{out}"
    );
    assert!(out.contains("segments    27"), "{out}");
    assert!(out.contains("transitions "), "{out}");
    assert!(out.contains("validator   valid: 189 of 189"), "{out}");
    // the default, best: its legs instead of the paper's segments
    let o = boustro(&["plan", "maps/h2.map"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("planner     best (8-connected), start 14,0"),
        "{out}"
    );
    for paper_line in ["segments ", "transitions "] {
        assert!(!out.lines().any(|l| l.starts_with(paper_line)), "{out}");
    }
    // every cell but the start is first entered by a cover run
    assert!(out.contains(" cover runs (188 new cells, length "), "{out}");
    assert!(out.contains("validator   valid: 189 of 189"), "{out}");
}

#[test]
fn plan_several_maps_prints_a_table() {
    let o = boustro(&["plan", "maps/h1.map", "maps/h2.map", "maps/h3.map"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert_eq!(
        out.lines().filter(|l| l.starts_with("| maps/h")).count(),
        3,
        "{out}"
    );
    assert!(!out.contains("| NO |"), "{out}");
}

#[test]
fn plan_json_follows_the_schema() {
    let dir = tempdir("json");
    let json = dir.join("h3.json");
    let svg = dir.join("h3.svg");
    let o = boustro(&[
        "plan",
        "maps/h3.map",
        "--start",
        "0,0",
        "--json",
        json.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc = read_json(&json);
    for key in [
        "rows",
        "cols",
        "start",
        "planner",
        "connectivity",
        "path",
        "length",
        "segments",
        "order",
        "transitions",
        "unreachable",
        "metrics",
    ] {
        assert!(doc.get(key).is_some(), "missing {key}");
    }
    assert_eq!(doc["start"], serde_json::json!([0, 0]));
    assert_eq!(doc["connectivity"], 8);
    assert_eq!(doc["unreachable"]["count"], 14);
    assert_eq!(doc["segments"].as_array().unwrap().len(), 77);
    let path = doc["path"].as_array().unwrap();
    let mut len = 0.0;
    for w in path.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let dr = (a[0].as_i64().unwrap() - b[0].as_i64().unwrap()).abs();
        let dc = (a[1].as_i64().unwrap() - b[1].as_i64().unwrap()).abs();
        assert!(dr <= 1 && dc <= 1 && dr + dc > 0, "{a} -> {b}");
        len += ((dr * dr + dc * dc) as f64).sqrt();
    }
    assert!((len - doc["length"].as_f64().unwrap()).abs() < 1e-9);
    assert!(doc["metrics"]["turns"].as_u64().unwrap() > 0);
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("#d62728"),
        "A* transitions are drawn red"
    );
    // same input, same output, bit for bit
    let json2 = dir.join("again.json");
    let o = boustro(&[
        "plan",
        "maps/h3.map",
        "--start",
        "0,0",
        "--json",
        json2.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert_eq!(
        std::fs::read(&json).unwrap(),
        std::fs::read(&json2).unwrap()
    );
}

#[test]
fn route_prints_length_and_cells() {
    let o = boustro(&["route", "maps/h1.map", "--from", "4,0", "--to", "0,4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let len: f64 = out
        .lines()
        .find_map(|l| l.strip_prefix("length "))
        .unwrap()
        .parse()
        .unwrap();
    // (1,2) blocks the pure diagonal: three diagonal and two straight steps
    assert!((len - (2.0 + 3.0 * 2f64.sqrt())).abs() < 1e-9, "{out}");
    assert!(out.lines().any(|l| l == "cells 6"), "{out}");
}

#[test]
fn stats_counts_cells_segments_components() {
    let o = boustro(&["stats", "maps/h3.map"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("free       2227") && out.contains("obstacle   273"),
        "{out}"
    );
    assert!(out.contains("segments   77"), "{out}");
    assert!(out.contains("components 4"), "{out}");
}

#[test]
fn errors_exit_2_with_one_clear_line() {
    assert_error(&boustro(&["plan", "maps/missing.map"]), "maps/missing.map");
    assert_error(
        &boustro(&["plan", "maps/h1.map", "--start", "9,9"]),
        "outside the 5 x 5 map",
    );
    assert_error(
        &boustro(&["plan", "maps/h1.map", "--start", "1,1"]),
        "is an obstacle",
    );
    assert_error(
        &boustro(&["plan", "maps/h1.map", "--start", "a,b"]),
        "expected ROW,COL",
    );
    assert_error(
        &boustro(&["plan", "maps/h1.map", "--planner", "nope"]),
        "unknown planner",
    );
    assert_error(
        &boustro(&["plan", "maps/h1.map", "--json", "/nonexistent-dir/x.json"]),
        "does not exist",
    );
    assert_error(
        &boustro(&["route", "maps/h1.map", "--from", "4,0", "--to", "7,7"]),
        "outside",
    );
    let dir = tempdir("bad");
    let bad = dir.join("bad.map");
    std::fs::write(&bad, "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n").unwrap();
    assert_error(
        &boustro(&["plan", bad.to_str().unwrap()]),
        "bad.map:6:2: unexpected character 'x'",
    );
    let split = dir.join("split.map");
    std::fs::write(&split, "type octile\nheight 1\nwidth 3\nmap\n.@.\n").unwrap();
    assert_error(
        &boustro(&[
            "route",
            split.to_str().unwrap(),
            "--from",
            "0,0",
            "--to",
            "0,2",
        ]),
        "no path",
    );
}

#[test]
fn failed_run_keeps_an_earlier_output_file() {
    let dir = tempdir("keep");
    let json = dir.join("plan.json");
    std::fs::write(&json, "precious").unwrap();
    let o = boustro(&[
        "plan",
        "maps/h1.map",
        "--start",
        "1,1",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&json).unwrap(), "precious");
    assert!(Path::new(&json).exists());
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

/// Names in `dir` that look like a temporary file of `files::write_atomic`.
fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect()
}

#[test]
fn failed_runs_keep_every_earlier_output_file() {
    let dir = tempdir("keep-all");
    let outputs = [
        ("--json", "plan.json"),
        ("--svg", "plan.svg"),
        ("--png", "plan.png"),
        ("--csv", "plan.csv"),
        ("--ros-path", "path.yaml"),
        ("--geojson", "plan.geojson"),
        ("--export-grid", "planned.map"),
    ];
    let mut args: Vec<String> = ["plan", "maps/h2.map", "--resolution", "0.1"]
        .map(String::from)
        .to_vec();
    for (flag, name) in outputs {
        args.push(flag.into());
        args.push(dir.join(name).to_string_lossy().into_owned());
    }
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
        a.extend(extra);
        boustro(&a)
    };
    // 1. a good run writes every output, completely, and leaves no temporary behind
    let o = run(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    let first: Vec<Vec<u8>> = outputs
        .iter()
        .map(|(_, n)| std::fs::read(dir.join(n)).unwrap())
        .collect();
    assert!(first.iter().all(|b| !b.is_empty()));
    assert!(first[1].ends_with(b"</svg>\n") || first[1].ends_with(b"</svg>"));
    assert!(first[2].starts_with(b"\x89PNG"));
    // 2. runs that fail (a start outside the map, a bad planner, a bad option, a map that does not parse)
    //    touch none of them
    let bad_map = dir.join("bad.map");
    std::fs::write(&bad_map, "type octile\nheight 1\nwidth 1\nmap\nx\n").unwrap();
    for extra in [
        &["--start", "99,99"][..],
        &["--planner", "nope"],
        &["--tool-cells", "0"],
    ] {
        let o = run(extra);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
    }
    let mut a: Vec<String> = args.clone();
    a[1] = bad_map.to_string_lossy().into_owned();
    let o = boustro(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    for ((_, name), before) in outputs.iter().zip(&first) {
        assert_eq!(
            &std::fs::read(dir.join(name)).unwrap(),
            before,
            "{name} changed"
        );
    }
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
}

#[test]
fn failed_route_keeps_an_earlier_output_file() {
    let dir = tempdir("keep-route");
    let json = dir.join("route.json");
    std::fs::write(&json, "precious").unwrap();
    let o = boustro(&[
        "route",
        "maps/h1.map",
        "--from",
        "4,0",
        "--to",
        "1,1",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&json).unwrap(), "precious");
    assert!(temporaries(&dir).is_empty());
}

#[test]
fn turn_weight_reaches_the_best_planner() {
    let turns = |w: &str| -> u64 {
        let o = boustro(&[
            "plan",
            "maps/h3.map",
            "--planner",
            "best",
            "--turn-weight",
            w,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = stdout(&o);
        assert!(out.contains("validator   valid"), "{out}");
        let line = out.lines().find(|l| l.starts_with("coverage")).unwrap();
        line.split(", ")
            .find_map(|p| p.strip_suffix(" turns"))
            .unwrap()
            .trim()
            .parse()
            .unwrap()
    };
    assert!(turns("4") <= turns("0.5"));
    assert_error(
        &boustro(&["plan", "maps/h1.map", "--turn-weight", "abc"]),
        "expected a number",
    );
}

#[test]
fn effort_chooses_the_budget_of_best() {
    // (length, turns) of h3 with these arguments
    let run = |args: &[&str]| -> (f64, u64) {
        let mut all = vec!["plan", "maps/h3.map"];
        all.extend_from_slice(args);
        let o = boustro(&all);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = stdout(&o);
        assert!(out.contains("validator   valid"), "{out}");
        let length = out
            .lines()
            .find_map(|l| l.strip_prefix("length"))
            .and_then(|l| l.split_whitespace().next())
            .unwrap()
            .parse()
            .unwrap();
        let turns = out
            .lines()
            .find(|l| l.starts_with("coverage"))
            .and_then(|l| l.split(", ").find_map(|p| p.strip_suffix(" turns")))
            .unwrap()
            .trim()
            .parse()
            .unwrap();
        (length, turns)
    };
    let paper = run(&["--planner", "paper"]);
    let fast = run(&["--planner", "best", "--effort", "fast"]);
    let normal = run(&["--planner", "best", "--effort", "normal"]);
    // best at its default effort is the default planner
    assert_eq!(run(&[]), normal);
    assert!(
        fast.0 <= paper.0 && normal.0 <= paper.0,
        "{paper:?} {fast:?} {normal:?}"
    );
    // the local search finds a walk the greedy walks alone do not
    assert_ne!(fast, normal);
    assert_eq!(run(&["--planner", "best"]), normal);
    assert_error(
        &boustro(&["plan", "maps/h1.map", "--effort", "max"]),
        "expected fast, normal or thorough",
    );
}

/// `--max-seconds`: a limit reached at once still gives a valid, complete walk, the
/// summary says the search was cut short and the JSON records the limit; without it the
/// JSON has no `max_seconds` (the same bytes as before the option existed); a negative
/// limit is one error line and exit 2.
#[test]
fn max_seconds_cuts_the_search_short_and_says_so() {
    let dir = tempdir("max-seconds");
    let (cut, full) = (dir.join("cut.json"), dir.join("full.json"));
    let o = boustro(&[
        "plan",
        "maps/h3.map",
        "--max-seconds",
        "0",
        "--json",
        cut.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("time limit  0 s: reached"), "{out}");
    assert!(out.contains("validator   valid: 2213 of 2213"), "{out}");
    let o = boustro(&["plan", "maps/h3.map", "--json", full.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stdout(&o).contains("time limit"));
    let (cut, full) = (read_json(&cut), read_json(&full));
    assert_eq!(cut["options"]["max_seconds"], 0.0);
    assert_eq!(cut["time_limit_reached"], true);
    assert!(full.get("time_limit_reached").is_none());
    assert!(
        full["options"].get("max_seconds").is_none(),
        "{}",
        full["options"]
    );
    assert!(cut["length"].as_f64() > full["length"].as_f64());
    let far = boustro(&["plan", "maps/h3.map", "--max-seconds", "3600"]);
    assert!(stdout(&far).contains("time limit  3600 s: not reached"));
    for bad in ["-1", "NaN", "soon"] {
        assert_error(
            &boustro(&["plan", "maps/h1.map", "--max-seconds", bad]),
            "expected a number of seconds of at least 0",
        );
    }
}

#[test]
fn json_records_the_options_the_plan_was_made_with() {
    let dir = tempdir("json-options");
    let json = dir.join("h1.json");
    let o = boustro(&[
        "plan",
        "maps/h1.map",
        "--planner",
        "best",
        "--effort",
        "fast",
        "--turn-weight",
        "0.5",
        "--connectivity",
        "4",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc = read_json(&json);
    let opts = &doc["options"];
    assert_eq!(opts["effort"], "fast");
    assert_eq!(opts["turn_weight"], 0.5);
    assert_eq!(opts["connectivity"], "Four");
    assert_eq!(opts["heuristic"], "euclidean");
    assert_eq!(doc["connectivity"], 4);
}

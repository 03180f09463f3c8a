//! `boustro resume`: the rest of an interrupted plan, from the binary.

mod common;
use common::{boustro, stderr, stdout, tempdir};
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn cells(doc: &serde_json::Value) -> Vec<(u64, u64)> {
    doc["path"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c[0].as_u64().unwrap(), c[1].as_u64().unwrap()))
        .collect()
}

/// The cells of the cover waypoints with index at most `upto`.
fn cover_cells(doc: &serde_json::Value, upto: usize) -> Vec<(u64, u64)> {
    let path = cells(doc);
    let mut out = Vec::new();
    for r in doc["cover"].as_array().unwrap() {
        let (a, b) = (
            r[0].as_u64().unwrap() as usize,
            r[1].as_u64().unwrap() as usize,
        );
        out.extend((a..=b.min(upto)).map(|k| path[k]));
    }
    out
}

#[test]
fn the_rest_covers_what_the_first_part_did_not() {
    let d = tempdir("rest");
    let map = d.join("h3.map");
    std::fs::copy(common::repo().join("maps/h3.map"), &map).unwrap();
    let (plan, rest) = (d.join("plan.json"), d.join("rest.json"));
    let o = boustro(&["plan", s(&map), "--json", s(&plan)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = json(&plan);
    let n = cells(&first).len();
    let done = n / 3;
    // the map file comes from the plan
    let o = boustro(&[
        "resume",
        s(&plan),
        "--done",
        &done.to_string(),
        "--json",
        s(&rest),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("validator   valid"), "{out}");
    assert!(out.contains("0 now blocked"), "{out}");
    let second = json(&rest);
    // it starts where the robot stopped, and between them every cell is covered once
    assert_eq!(cells(&second)[0], cells(&first)[done - 1]);
    let mut all = cover_cells(&first, done - 1);
    all.extend(cover_cells(&second, usize::MAX));
    let mut sorted = all.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), all.len(), "a cell covered twice");
    assert_eq!(sorted, {
        let mut v = cover_cells(&first, usize::MAX);
        v.sort_unstable();
        v
    });
    // the resumed plan is a plan too: resume it again
    let o = boustro(&[
        "resume",
        s(&rest),
        "--done",
        "5",
        "--json",
        s(&d.join("third.json")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));

    // the map changed on disk: its hash no longer matches
    let text = std::fs::read_to_string(&map).unwrap();
    let changed = text.replacen("..........", ".........@", 1);
    assert_ne!(text, changed);
    std::fs::write(&map, changed).unwrap();
    let o = boustro(&["resume", s(&plan), "--done", "3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("made for another map"),
        "{}",
        stderr(&o)
    );
    // given as the map now, it is planned on, and what it blocks is reported
    let o = boustro(&[
        "resume",
        s(&plan),
        "--done",
        "3",
        "--map",
        s(&map),
        "--json",
        s(&rest),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("validator   valid"), "{out}");
    assert!(!out.contains(" 0 now blocked"), "{out}");
}

#[test]
fn done_counts_the_waypoints_as_written() {
    let d = tempdir("turns");
    let plan = d.join("plan.json");
    let o = boustro(&[
        "plan",
        "maps/h2.map",
        "--resolution",
        "0.1",
        "--waypoints",
        "turns",
        "--json",
        s(&plan),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc = json(&plan);
    let wps = doc["waypoints"].as_array().unwrap();
    assert!(wps.len() < cells(&doc).len());
    let k = wps.len() / 2;
    let o = boustro(&[
        "resume",
        s(&plan),
        "--done",
        &k.to_string(),
        "--resolution",
        "0.1",
        "--json",
        s(&d.join("rest.json")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // the rest starts at the k-th waypoint written
    let rest = json(&d.join("rest.json"));
    let w = &rest["waypoints"][0];
    let (x, y) = (
        wps[k - 1]["x"].as_f64().unwrap(),
        wps[k - 1]["y"].as_f64().unwrap(),
    );
    assert!(
        (w["x"].as_f64().unwrap() - x).abs() < 1e-9 && (w["y"].as_f64().unwrap() - y).abs() < 1e-9
    );
    // and --done may not pass the end
    let o = boustro(&[
        "resume",
        s(&plan),
        "--done",
        &(wps.len() + 1).to_string(),
        "--resolution",
        "0.1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("past the end"), "{}", stderr(&o));
}

#[test]
fn outputs_never_overwrite_the_plan() {
    let d = tempdir("overwrite");
    let plan = d.join("plan.json");
    let o = boustro(&["plan", "maps/h1.map", "--json", s(&plan)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = std::fs::read(&plan).unwrap();
    for flag in ["--json", "--svg", "--html"] {
        let o = boustro(&["resume", s(&plan), "--done", "2", flag, s(&plan)]);
        assert_eq!(o.status.code(), Some(2), "{flag}");
        assert!(
            stderr(&o).contains("would overwrite the plan"),
            "{flag}: {}",
            stderr(&o)
        );
    }
    assert_eq!(std::fs::read(&plan).unwrap(), before);
}

/// A binary PGM of `rows x cols` pixels, black (marked) at `marked`, white elsewhere.
fn pgm(path: &Path, rows: usize, cols: usize, marked: &[(u64, u64)]) {
    let mut px = vec![255u8; rows * cols];
    for &(r, c) in marked {
        px[r as usize * cols + c as usize] = 0;
    }
    let mut bytes = format!("P5\n{cols} {rows}\n255\n").into_bytes();
    bytes.extend(px);
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn covered_masks_say_what_is_done_and_may_mark_nothing() {
    let d = tempdir("covered");
    let map = d.join("h3.map");
    std::fs::copy(common::repo().join("maps/h3.map"), &map).unwrap();
    let plan = d.join("plan.json");
    let o = boustro(&["plan", s(&map), "--json", s(&plan)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = json(&plan);
    let (rows, cols) = (
        first["rows"].as_u64().unwrap() as usize,
        first["cols"].as_u64().unwrap() as usize,
    );
    let mut every = cover_cells(&first, usize::MAX);
    every.sort_unstable();
    let stop = cells(&first).len() / 2;
    let done = cover_cells(&first, stop);
    let at = cells(&first)[stop];
    let at = format!("{},{}", at.0, at.1);
    // half done: the rest covers exactly the other cells, from where the robot is
    let (mask, rest) = (d.join("done.pgm"), d.join("rest.json"));
    pgm(&mask, rows, cols, &done);
    let o = boustro(&[
        "resume",
        s(&plan),
        "--covered",
        s(&mask),
        "--at",
        &at,
        "--json",
        s(&rest),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("validator   valid"), "{}", stdout(&o));
    let second = json(&rest);
    let mut all = done.clone();
    all.extend(cover_cells(&second, usize::MAX));
    all.sort_unstable();
    assert_eq!(all, every, "the two parts cover every cell once");
    // nothing done yet: an empty mask plans every cell again
    let (empty, again) = (d.join("nothing.pgm"), d.join("again.json"));
    pgm(&empty, rows, cols, &[]);
    let o = boustro(&[
        "resume",
        s(&plan),
        "--covered",
        s(&empty),
        "--at",
        &at,
        "--json",
        s(&again),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut fresh = cover_cells(&json(&again), usize::MAX);
    fresh.sort_unstable();
    assert_eq!(fresh, every);
    // a mask of another size is refused with one line
    pgm(&empty, rows + 1, cols, &[]);
    let o = boustro(&["resume", s(&plan), "--covered", s(&empty), "--at", &at]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(stderr(&o).trim().lines().count(), 1, "{}", stderr(&o));
}

/// A time limit belongs to the run, not to the plan: `resume` does not reuse the one the
/// plan was made with, and takes its own `--max-seconds`.
#[test]
fn resume_takes_its_own_time_limit_not_the_plans() {
    let d = tempdir("limit");
    let map = d.join("h3.map");
    std::fs::copy(common::repo().join("maps/h3.map"), &map).unwrap();
    let (plan, rest) = (d.join("plan.json"), d.join("rest.json"));
    let o = boustro(&["plan", s(&map), "--max-seconds", "0", "--json", s(&plan)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(json(&plan)["options"]["max_seconds"], 0.0);
    let resume = |extra: &[&str]| {
        let mut args = vec!["resume", s(&plan), "--done", "100", "--json", s(&rest)];
        args.extend_from_slice(extra);
        let o = boustro(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        (stdout(&o), json(&rest))
    };
    let (out, doc) = resume(&[]);
    assert!(!out.contains("time limit"), "{out}");
    assert!(doc["options"].get("max_seconds").is_none());
    assert!(out.contains("validator   valid"), "{out}");
    let (out, doc) = resume(&["--max-seconds", "0"]);
    assert!(out.contains("time limit  0 s: reached"), "{out}");
    assert_eq!(doc["time_limit_reached"], true);
}

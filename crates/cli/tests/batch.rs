//! `boustro batch` end to end: one JSON per map, the table in input order, the same
//! plans whatever the number of jobs, and clear refusals.

mod common;
use common::{boustro, repo, tempdir};

use std::process::Output;

/// The table's rows (map, then every column but the time).
fn rows(o: &Output) -> Vec<Vec<String>> {
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .skip(2)
        .map(|l| {
            let cells: Vec<String> = l.split('|').map(|c| c.trim().to_string()).collect();
            // | map | cells | length | length / LB | turns | time | valid |
            assert_eq!(cells.len(), 9, "{l}");
            assert!(cells[6].ends_with(" ms"), "{l}");
            [1, 2, 3, 4, 5, 7]
                .iter()
                .map(|&i| cells[i].clone())
                .collect()
        })
        .collect()
}

const MAPS: [&str; 3] = ["maps/h3.map", "maps/h1.map", "maps/h2.map"];

#[test]
fn batch_writes_one_json_per_map_in_input_order_whatever_the_jobs() {
    let mut tables = Vec::new();
    let mut jsons = Vec::new();
    for jobs in ["1", "2"] {
        let dir = tempdir(&format!("jobs{jobs}"));
        let out = dir.to_string_lossy().into_owned();
        let mut args = vec!["batch"];
        args.extend(MAPS);
        args.extend(["--jobs", jobs, "--out", &out]);
        let o = boustro(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        // no progress bar when stderr is not a terminal
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !err.contains("maps"),
            "progress shown off a terminal: {err}"
        );
        let table = rows(&o);
        let names: Vec<&str> = table.iter().map(|r| r[0].as_str()).collect();
        assert_eq!(names, MAPS, "table in input order");
        assert!(table.iter().all(|r| r[5] == "yes"), "{table:?}");
        let mut files: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        files.sort();
        assert_eq!(files, ["h1.json", "h2.json", "h3.json"]);
        let docs: Vec<String> = files
            .iter()
            .map(|f| std::fs::read_to_string(dir.join(f)).unwrap())
            .collect();
        for d in &docs {
            let v: serde_json::Value = serde_json::from_str(d).unwrap();
            // best is the default planner
            assert_eq!(v["planner"], "best");
        }
        tables.push(table);
        jsons.push(docs);
    }
    assert_eq!(tables[0], tables[1], "same table with 1 and 2 jobs");
    assert_eq!(jsons[0], jsons[1], "same plans with 1 and 2 jobs");
}

#[test]
fn batch_json_is_the_plan_commands_json() {
    let dir = tempdir("same");
    let single = dir.join("single.json");
    let o = boustro(&["plan", "maps/h2.map", "--json", &single.to_string_lossy()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = boustro(&["batch", "maps/h2.map", "--out", &dir.to_string_lossy()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(&single).unwrap(),
        std::fs::read_to_string(dir.join("h2.json")).unwrap()
    );
    // with the planning options plan has (one set of arguments for both)
    let flags = [
        "--start",
        "0,3",
        "--connectivity",
        "4",
        "--return-home",
        "--turn-weight",
        "1",
        "--heuristic",
        "octile",
        "--planner",
        "paper",
        "--resolution",
        "0.1",
    ];
    let o = boustro(
        &[
            &["plan", "maps/h2.map", "--json", &single.to_string_lossy()][..],
            &flags,
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = boustro(
        &[
            &["batch", "maps/h2.map", "--out", &dir.to_string_lossy()][..],
            &flags,
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&single).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(doc["start"], serde_json::json!([0, 3]));
    assert_eq!(doc["options"]["return_home"], true);
    assert_eq!(doc["connectivity"], 4);
    assert_eq!(text, std::fs::read_to_string(dir.join("h2.json")).unwrap());
}

#[test]
fn batch_refuses_duplicate_names_and_unknown_planners() {
    let dir = tempdir("dup");
    let copy = dir.join("h2.map");
    std::fs::copy(repo().join("maps/h2.map"), &copy).unwrap();
    let out = dir.join("plans");
    let o = boustro(&[
        "batch",
        "maps/h2.map",
        &copy.to_string_lossy(),
        "--out",
        &out.to_string_lossy(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("would both be written to"), "{err}");
    assert!(!out.exists(), "nothing written before refusing");
    let o = boustro(&["batch", "maps/h2.map", "--planner", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown planner"));
}

#[test]
fn batch_reports_a_bad_map_and_plans_the_others() {
    let dir = tempdir("bad");
    let bad = dir.join("bad.map");
    std::fs::write(&bad, "..x\n...\n").unwrap();
    let o = boustro(&["batch", "maps/h1.map", &bad.to_string_lossy()]);
    assert_eq!(o.status.code(), Some(2));
    let out = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines[2].starts_with("| maps/h1.map |") && lines[2].ends_with("| yes |"),
        "{out}"
    );
    assert!(lines[3].contains("| error |"), "{out}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("1 of 2 maps could not be planned"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// `--max-seconds` applies to each map's plan, and the table marks the plans it cut short.
#[test]
fn batch_marks_the_plans_a_time_limit_cut_short() {
    let table = |limit: &str| {
        let o = boustro(&[
            "batch",
            "maps/h3.map",
            "maps/h2.map",
            "--max-seconds",
            limit,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .skip(2)
            .map(|l| {
                l.split('|')
                    .map(|c| c.trim().to_string())
                    .collect::<Vec<_>>()
            })
            .collect::<Vec<_>>()
    };
    for row in table("0") {
        assert!(row[6].ends_with(" ms (time limit reached)"), "{row:?}");
        assert_eq!(row[7], "yes", "{row:?}");
    }
    for row in table("3600") {
        assert!(row[6].ends_with(" ms"), "{row:?}");
    }
}

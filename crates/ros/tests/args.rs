//! The node's command line as a process: bad options, ROS arguments, parameters and
//! params files end it before DDS starts, with one line on stderr and exit status 2.

use boustro_testkit::TempDir;
use std::path::{Path, PathBuf};
use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_boustro-ros-node"))
        .args(args)
        .env_remove("ROS_DOMAIN_ID")
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn params_file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_arguments_are_one_line_and_exit_2() {
    let dir = TempDir::new(&format!("boustro-ros-args-{}", std::process::id()));
    let bad_yaml = params_file(
        &dir,
        "bad.yaml",
        "/**:\n  ros__parameters:\n    tool_size: [0.3\n",
    );
    let flat = params_file(&dir, "flat.yaml", "tool_size: 0.3\n");
    let typed = params_file(
        &dir,
        "typed.yaml",
        "/**:\n  ros__parameters:\n    tool_size: abc\n",
    );
    let missing = std::env::temp_dir().join("boustro-ros-args-no-such-file.yaml");
    let (bad_yaml, flat, typed, missing) = (
        bad_yaml.to_str().unwrap(),
        flat.to_str().unwrap(),
        typed.to_str().unwrap(),
        missing.to_str().unwrap(),
    );
    let cases: Vec<(Vec<&str>, String)> = vec![
        (
            vec!["--ros-args", "-p", "tool_size:=abc"],
            r#"boustro-ros-node: --ros-args -p tool_size:=abc: parameter tool_size: expected a double, metres (0: one map cell), got the string "abc""#.into(),
        ),
        (
            vec!["--ros-args", "-p", "tool_sise:=0.3"],
            r#"boustro-ros-node: --ros-args -p tool_sise:=0.3: unknown parameter "tool_sise" (expected one of: tool_size, "#.into(),
        ),
        (
            vec!["--ros-args", "--params-file", missing],
            format!("boustro-ros-node: params file {missing}: cannot read it ("),
        ),
        (
            vec!["--ros-args", "--params-file", bad_yaml],
            format!("boustro-ros-node: params file {bad_yaml}:3:16: not YAML: "),
        ),
        (
            vec!["--ros-args", "--params-file", flat],
            format!("boustro-ros-node: params file {flat}: tool_size is the double 0.3 where a node name's mapping with ros__parameters belongs"),
        ),
        (
            vec!["--tool-size", "0.5", "--ros-args", "--params-file", typed],
            format!(r#"boustro-ros-node: params file {typed} (/**): parameter tool_size: expected a double"#),
        ),
        (
            vec!["--ros-args", "-p", "planner:=nonesuch"],
            "boustro-ros-node: --ros-args -p planner:=nonesuch: parameter planner: expected one of: ".into(),
        ),
        (
            vec!["--ros-args", "-p", "free_thresh:=0.9"],
            "boustro-ros-node: free_thresh 0.9 and occupied_thresh 0.65".into(),
        ),
        (
            vec!["--ros-args", "-r", "__node:=9bad"],
            r#"boustro-ros-node: node name "9bad" is not a valid ROS name"#.into(),
        ),
        (
            vec!["--ros-args", "-r", "map:=/a//b"],
            r#"boustro-ros-node: -r TO "/a//b" is not a valid ROS name"#.into(),
        ),
        (
            vec!["--ros-args", "--log-levl", "debug"],
            r#"boustro-ros-node: --ros-args: unknown ROS argument "--log-levl""#.into(),
        ),
        (
            vec!["--ros-args", "-p"],
            "boustro-ros-node: --ros-args -p needs a value".into(),
        ),
        // after `--` the node's own options again
        (
            vec!["--ros-args", "-p", "tool_size:=0.3", "--", "--tool-size", "abc"],
            "boustro-ros-node: invalid value 'abc' for '--tool-size <METERS>'".into(),
        ),
        (
            vec!["--planner", "nonesuch"],
            r#"boustro-ros-node: unknown planner "nonesuch" (expected one of: "#.into(),
        ),
    ];
    for (args, start) in cases {
        let (code, out, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(out, "", "{args:?}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with(&start),
            "{args:?}:\n{err}\nexpected to start with\n{start}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn help_names_the_ros_arguments() {
    let (code, out, _) = run(&["--help"]);
    assert_eq!(code, 0);
    for s in [
        "--ros-args",
        "--params-file FILE",
        "__node:=NAME",
        "--initialpose-topic",
    ] {
        assert!(out.contains(s), "{s}");
    }
}

use super::*;
use boustro::Effort;
use std::io::Write as _;

fn args(a: &[&str]) -> Vec<String> {
    std::iter::once("boustro-ros-node")
        .chain(a.iter().copied())
        .map(str::to_string)
        .collect()
}

fn split(a: &[&str]) -> Result<(Vec<String>, RosArgs), ParamError> {
    split_args(args(a))
}

fn err(a: &[&str]) -> String {
    split(a).unwrap_err().to_string()
}

fn rule(name: &str, value: ParamValue) -> Param {
    Param {
        name: name.to_string(),
        value,
        origin: Origin::Rule(format!("{name}:=...")),
    }
}

/// A params file in a fresh temporary directory.
struct TempFile {
    dir: PathBuf,
    path: PathBuf,
}

impl TempFile {
    fn new(name: &str, text: &str) -> TempFile {
        let dir =
            std::env::temp_dir().join(format!("boustro-ros-params-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("params.yaml");
        std::fs::File::create(&path)
            .unwrap()
            .write_all(text.as_bytes())
            .unwrap();
        TempFile { dir, path }
    }

    fn arg(&self) -> &str {
        self.path.to_str().unwrap()
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The settings after the command line's ROS parameters, for the node `fqn`.
fn settings(a: &[&str], fqn: &str) -> Result<Settings, ParamError> {
    let (_, ros) = split(a)?;
    let mut s = Settings::default();
    for p in ros.parameters(fqn)? {
        s.apply(&p)?;
    }
    Ok(s)
}

#[test]
fn the_node_gets_its_own_arguments_and_the_ros_arguments_apart() {
    let (own, ros) = split(&[
        "--plan-on-map",
        "--ros-args",
        "-p",
        "tool_size:=0.3",
        "--param",
        "planner:=paper",
        "-r",
        "__node:=cover",
        "--remap",
        "__ns:=/r1",
        "-r",
        "map:=/r1/map",
        "--params-file",
        "/x/p.yaml",
        "--log-level",
        "debug",
        "--disable-rosout-logs",
        "--",
        "--tool-size",
        "0.5",
        "--ros-args",
        "-r",
        "cover:coverage_path:=path",
    ])
    .unwrap();
    assert_eq!(own, args(&["--plan-on-map", "--tool-size", "0.5"]));
    assert_eq!(ros.node_name.as_deref(), Some("cover"));
    assert_eq!(ros.namespace.as_deref(), Some("/r1"));
    assert_eq!(
        ros.remaps,
        [
            Remap {
                node: None,
                from: "map".into(),
                to: "/r1/map".into()
            },
            Remap {
                node: Some("cover".into()),
                from: "coverage_path".into(),
                to: "path".into()
            }
        ]
    );
    assert_eq!(
        ros.sources,
        [
            ParamSource::Rule(Param {
                name: "tool_size".into(),
                value: ParamValue::Double(0.3),
                origin: Origin::Rule("tool_size:=0.3".into())
            }),
            ParamSource::Rule(Param {
                name: "planner".into(),
                value: ParamValue::String("paper".into()),
                origin: Origin::Rule("planner:=paper".into())
            }),
            ParamSource::File("/x/p.yaml".into()),
        ]
    );
    assert_eq!(ros.ignored, ["--log-level debug", "--disable-rosout-logs"]);
    // no ROS arguments at all
    let (own, ros) = split(&["--tool-size", "0.3"]).unwrap();
    assert_eq!(own, args(&["--tool-size", "0.3"]));
    assert_eq!(ros, RosArgs::default());
    // __name is __node's other spelling, a namespace gets its leading /
    let (_, ros) = split(&["--ros-args", "-r", "__name:=n", "-r", "__ns:=r2"]).unwrap();
    assert_eq!(
        (ros.node_name.as_deref(), ros.namespace.as_deref()),
        (Some("n"), Some("/r2"))
    );
}

#[test]
fn parameter_values_are_typed_as_yaml() {
    let value = |v: &str| match split(&["--ros-args", "-p", &format!("x:={v}")])
        .unwrap()
        .1
        .sources
        .remove(0)
    {
        ParamSource::Rule(p) => p.value,
        ParamSource::File(_) => unreachable!(),
    };
    assert_eq!(value("0.3"), ParamValue::Double(0.3));
    assert_eq!(value("3"), ParamValue::Integer(3));
    assert_eq!(value("-2"), ParamValue::Integer(-2));
    assert_eq!(value("true"), ParamValue::Bool(true));
    assert_eq!(value("False"), ParamValue::Bool(false));
    assert_eq!(value("best"), ParamValue::String("best".into()));
    assert_eq!(value("'0.3'"), ParamValue::String("0.3".into()));
    assert_eq!(
        value("/robot1/map"),
        ParamValue::String("/robot1/map".into())
    );
    assert_eq!(
        value("[1, 2]"),
        ParamValue::Array(vec![ParamValue::Integer(1), ParamValue::Integer(2)])
    );
    assert_eq!(value(""), ParamValue::Null);
    // launch_ros passes a `Parameter(name, value)` as `-p name:=` + PyYAML's `yaml.dump(value)`
    assert_eq!(value("0.3\n...\n"), ParamValue::Double(0.3));
    assert_eq!(value("true\n...\n"), ParamValue::Bool(true));
    assert_eq!(value("paper\n...\n"), ParamValue::String("paper".into()));
}

#[test]
fn bad_ros_arguments_are_one_line_errors() {
    assert_eq!(
        err(&["--ros-args", "-p"]),
        "--ros-args -p needs a value (expected NAME:=VALUE, for example tool_size:=0.3)"
    );
    assert_eq!(
        err(&["--ros-args", "--params-file"]),
        "--ros-args --params-file needs a value (expected a ROS 2 params YAML file)"
    );
    assert_eq!(
        err(&["--ros-args", "-p", "tool_size=0.3"]),
        "--ros-args -p tool_size=0.3: expected NAME:=VALUE, for example tool_size:=0.3"
    );
    assert_eq!(
        err(&["--ros-args", "-p", ":=3"]),
        "--ros-args -p :=3: no parameter name before := (expected NAME:=VALUE)"
    );
    assert!(
        err(&["--ros-args", "-p", "tool_size:=[1,"])
            .starts_with("--ros-args -p tool_size:=[1,: the value is not YAML ("),
        "{}",
        err(&["--ros-args", "-p", "tool_size:=[1,"])
    );
    assert_eq!(
        err(&["--ros-args", "-r", "map"]),
        "--ros-args -r map: expected FROM:=TO, for example map:=/robot1/map"
    );
    assert_eq!(
        err(&["--ros-args", "-r", "__nod:=x"]),
        "--ros-args -r __nod:=x: unknown special name (expected __node, __name or __ns, or a topic or service name)"
    );
    assert_eq!(
        err(&["--ros-args", "-r", "map:="]),
        "--ros-args -r map:=: an empty name (expected FROM:=TO, both names)"
    );
    assert_eq!(
        err(&["--ros-args", "--tool-size", "0.3"]),
        r#"--ros-args: unknown ROS argument "--tool-size" (expected -p/--param NAME:=VALUE, --params-file FILE, -r/--remap FROM:=TO, or -- to end the ROS arguments)"#
    );
    for e in [
        err(&["--ros-args", "-p"]),
        err(&["--ros-args", "-x"]),
        err(&["--ros-args", "-r", "a"]),
    ] {
        assert_eq!(e.lines().count(), 1, "{e}");
    }
}

#[test]
fn every_parameter_sets_its_option() {
    let s = settings(
        &[
            "--ros-args",
            "-p",
            "tool_size:=0.3",
            "-p",
            "inflate:=0.05",
            "-p",
            "planner:=paper",
            "-p",
            "effort:=fast",
            "-p",
            "max_seconds:=2.5",
            "-p",
            "connectivity:=4",
            "-p",
            "waypoints:=turns",
            "-p",
            "unknown:=free",
            "-p",
            "occupied_thresh:=0.7",
            "-p",
            "free_thresh:=0.2",
            "-p",
            "max_cells:=1000",
            "-p",
            "plan_on_map:=true",
            "-p",
            "map_topic:=/robot/map",
            "-p",
            "path_topic:=path",
            "-p",
            "service:=plan",
            "-p",
            "initialpose_topic:=pose",
            "-p",
            "use_sim_time:=false",
        ],
        "/boustro_coverage",
    )
    .unwrap();
    assert_eq!(
        s,
        Settings {
            plan: PlanDefaults {
                tool_size_m: Some(0.3),
                inflate_m: Some(0.05),
                planner: "paper".into(),
                effort: Effort::Fast,
                connectivity: Connectivity::Four,
                waypoints: WaypointMode::Turns,
                max_seconds: Some(2.5),
            },
            unknown: UnknownCells::Free,
            occupied_thresh: 0.7,
            free_thresh: 0.2,
            max_cells: 1000,
            plan_on_map: true,
            map_topic: "/robot/map".into(),
            path_topic: "path".into(),
            service: "plan".into(),
            initialpose_topic: "pose".into(),
        }
    );
    // every name of PARAMETERS is one of them
    assert_eq!(PARAMETERS.len(), 17);
    // an integer for a double, 0 for "none", a string for connectivity
    let mut s = Settings::default();
    s.apply(&rule("tool_size", ParamValue::Integer(1))).unwrap();
    assert_eq!(s.plan.tool_size_m, Some(1.0));
    s.apply(&rule("tool_size", ParamValue::Double(0.0)))
        .unwrap();
    assert_eq!(s.plan.tool_size_m, None);
    s.apply(&rule("connectivity", ParamValue::String("4".into())))
        .unwrap();
    assert_eq!(s.plan.connectivity, Connectivity::Four);
    // an integer for seconds, 0 a limit reached at once (as on the command line); a
    // negative limit is refused
    s.apply(&rule("max_seconds", ParamValue::Integer(3)))
        .unwrap();
    assert_eq!(s.plan.max_seconds, Some(3.0));
    s.apply(&rule("max_seconds", ParamValue::Double(0.0)))
        .unwrap();
    assert_eq!(s.plan.max_seconds, Some(0.0));
    assert!(
        s.apply(&rule("max_seconds", ParamValue::Double(-1.0)))
            .is_err()
    );
}

#[test]
fn wrong_parameters_are_errors_naming_the_parameter_and_its_type() {
    let e = |a: &[&str]| settings(a, "/boustro_coverage").unwrap_err().to_string();
    assert_eq!(
        e(&["--ros-args", "-p", "tool_size:=abc"]),
        r#"--ros-args -p tool_size:=abc: parameter tool_size: expected a double, metres (0: one map cell), got the string "abc""#
    );
    assert_eq!(
        e(&["--ros-args", "-p", "tool_size:='0.3'"]),
        r#"--ros-args -p tool_size:='0.3': parameter tool_size: expected a double, metres (0: one map cell), got the string "0.3""#
    );
    assert!(
        e(&["--ros-args", "-p", "tool_sise:=0.3"]).starts_with(
            r#"--ros-args -p tool_sise:=0.3: unknown parameter "tool_sise" (expected one of: tool_size, inflate, planner, effort, max_seconds, connectivity, waypoints, unknown, occupied_thresh, free_thresh, max_cells, plan_on_map, map_topic, path_topic, service, initialpose_topic, use_sim_time)"#
        )
    );
    assert_eq!(
        e(&["--ros-args", "-p", "plan_on_map:='true'"]),
        r#"--ros-args -p plan_on_map:='true': parameter plan_on_map: expected a bool (true or false), got the string "true""#
    );
    assert_eq!(
        e(&["--ros-args", "-p", "connectivity:=6"]),
        "--ros-args -p connectivity:=6: parameter connectivity: expected the integer 4 or 8, got the integer 6"
    );
    assert_eq!(
        e(&["--ros-args", "-p", "effort:=slow"]),
        r#"--ros-args -p effort:=slow: parameter effort: expected fast, normal or thorough, got the string "slow""#
    );
    assert!(e(&["--ros-args", "-p", "planner:=nonesuch"]).starts_with(
        r#"--ros-args -p planner:=nonesuch: parameter planner: expected one of: paper, "#
    ));
    assert_eq!(
        e(&["--ros-args", "-p", "max_cells:=0"]),
        "--ros-args -p max_cells:=0: parameter max_cells: expected an integer of at least 1, got the integer 0"
    );
    assert_eq!(
        e(&["--ros-args", "-p", "max_cells:=1e6"]),
        "--ros-args -p max_cells:=1e6: parameter max_cells: expected an integer of at least 1, got the double 1000000"
    );
    assert_eq!(
        e(&["--ros-args", "-p", "occupied_thresh:=1.5"]),
        "--ros-args -p occupied_thresh:=1.5: parameter occupied_thresh: expected a double from 0 to 1, got the double 1.5"
    );
    assert_eq!(
        e(&["--ros-args", "-p", "map_topic:="]),
        "--ros-args -p map_topic:=: parameter map_topic: expected a topic name, got no value"
    );
    assert_eq!(
        e(&["--ros-args", "-p", "waypoints:=[all]"]),
        "--ros-args -p waypoints:=[all]: parameter waypoints: expected all or turns, got an array of 1 values"
    );
}

/// What launch_ros writes for `Node(parameters=[{...}])`: PyYAML's `yaml.dump` of
/// `{'/**': {'ros__parameters': params}}` (or the node's full name) in block style.
const LAUNCH_ROS: &str = "/**:\n  ros__parameters:\n    plan_on_map: true\n    tool_size: 0.3\n    planner: paper\n    connectivity: 4\n";

#[test]
fn a_params_file_in_launch_ros_layout_sets_the_parameters() {
    let f = TempFile::new("launch", LAUNCH_ROS);
    let s = settings(&["--ros-args", "--params-file", f.arg()], "/r1/cover").unwrap();
    assert!(s.plan_on_map);
    assert_eq!(s.plan.tool_size_m, Some(0.3));
    assert_eq!(s.plan.planner, "paper");
    assert_eq!(s.plan.connectivity, Connectivity::Four);
    let (_, ros) = split(&["--ros-args", "--params-file", f.arg()]).unwrap();
    let p = &ros.parameters("/boustro_coverage").unwrap()[0];
    assert_eq!(
        p.origin.to_string(),
        format!("params file {} (/**)", f.arg())
    );
}

#[test]
fn params_file_sections_are_chosen_by_the_node_name() {
    let text = "\
boustro_coverage:
  ros__parameters:
    tool_size: 0.3
/r1/boustro_coverage:
  ros__parameters:
    tool_size: 0.4
r2:
  boustro_coverage:
    ros__parameters:
      tool_size: 0.5
/**/other_node:
  ros__parameters:
    some_parameter_of_another_node: 1
/*/boustro_coverage:
  ros__parameters:
    effort: fast
";
    let f = TempFile::new("sections", text);
    let s = settings(
        &["--ros-args", "--params-file", f.arg()],
        "/boustro_coverage",
    )
    .unwrap();
    assert_eq!(
        (s.plan.tool_size_m, s.plan.effort),
        (Some(0.3), Effort::Normal)
    );
    let s = settings(
        &["--ros-args", "--params-file", f.arg()],
        "/r1/boustro_coverage",
    )
    .unwrap();
    assert_eq!(
        (s.plan.tool_size_m, s.plan.effort),
        (Some(0.4), Effort::Fast)
    );
    let s = settings(
        &["--ros-args", "--params-file", f.arg()],
        "/r2/boustro_coverage",
    )
    .unwrap();
    assert_eq!(
        (s.plan.tool_size_m, s.plan.effort),
        (Some(0.5), Effort::Fast)
    );
    let sections = params_file_sections(text, &f.path).unwrap();
    let nodes: Vec<&str> = sections.iter().map(|s| s.node.as_str()).collect();
    assert_eq!(
        nodes,
        [
            "/boustro_coverage",
            "/r1/boustro_coverage",
            "/r2/boustro_coverage",
            "/**/other_node",
            "/*/boustro_coverage"
        ]
    );
    // a file for other nodes only: nothing applies, and it is named for a warning
    let (_, ros) = split(&["--ros-args", "--params-file", f.arg()]).unwrap();
    assert!(ros.files_without_section("/boustro_coverage").is_empty());
    assert_eq!(ros.files_without_section("/a/b/c"), vec![f.path.clone()]);
    assert_eq!(ros.parameters("/a/b/c").unwrap(), []);
}

#[test]
fn a_later_parameter_wins() {
    let f = TempFile::new("order", LAUNCH_ROS);
    let s = settings(
        &[
            "--ros-args",
            "-p",
            "tool_size:=0.5",
            "--params-file",
            f.arg(),
        ],
        "/boustro_coverage",
    )
    .unwrap();
    assert_eq!(s.plan.tool_size_m, Some(0.3));
    let s = settings(
        &[
            "--ros-args",
            "--params-file",
            f.arg(),
            "-p",
            "tool_size:=0.5",
        ],
        "/boustro_coverage",
    )
    .unwrap();
    assert_eq!(s.plan.tool_size_m, Some(0.5));
}

#[test]
fn bad_params_files_are_one_line_errors_naming_the_file() {
    let expect = "(expected the ROS 2 layout `NODE: {ros__parameters: {NAME: VALUE}}`, NODE the node's full name or a wildcard such as /**)";
    let e = |name: &str, text: &str| {
        let f = TempFile::new(name, text);
        let e = settings(
            &["--ros-args", "--params-file", f.arg()],
            "/boustro_coverage",
        )
        .unwrap_err()
        .to_string();
        assert_eq!(e.lines().count(), 1, "{e}");
        (e, f.arg().to_string())
    };
    let (m, p) = e("empty", "");
    assert_eq!(m, format!("params file {p}: the file is empty {expect}"));
    let (m, p) = e("list", "- tool_size: 0.3\n");
    assert_eq!(
        m,
        format!(
            "params file {p}: the top level is an array of 1 values instead of a mapping of node names {expect}"
        )
    );
    let (m, p) = e("flat", "tool_size: 0.3\n");
    assert_eq!(
        m,
        format!(
            "params file {p}: tool_size is the double 0.3 where a node name's mapping with ros__parameters belongs {expect}"
        )
    );
    let (m, p) = e("no-ros-parameters", "boustro_coverage:\n  tool_size: 0.3\n");
    assert_eq!(
        m,
        format!(
            "params file {p}: boustro_coverage/tool_size is the double 0.3 where a node name's mapping with ros__parameters belongs {expect}"
        )
    );
    let (m, p) = e("top", "ros__parameters:\n  tool_size: 0.3\n");
    assert_eq!(
        m,
        format!("params file {p}: ros__parameters at the top level, outside a node name {expect}")
    );
    let (m, p) = e("scalar", "/**:\n  ros__parameters: 3\n");
    assert_eq!(
        m,
        format!(
            "params file {p}: /**: ros__parameters is the integer 3 instead of a mapping of parameter names {expect}"
        )
    );
    let (m, p) = e("syntax", "/**:\n  ros__parameters:\n    tool_size: [0.3\n");
    assert!(
        m.starts_with(&format!("params file {p}:"))
            && m.contains(": not YAML: ")
            && m.ends_with(expect),
        "{m}"
    );
    let (m, p) = e("type", "/**:\n  ros__parameters:\n    tool_size: abc\n");
    assert_eq!(
        m,
        format!(
            r#"params file {p} (/**): parameter tool_size: expected a double, metres (0: one map cell), got the string "abc""#
        )
    );
    // a nested parameter name is not one of the node's
    let (m, p) = e(
        "nested",
        "/**:\n  ros__parameters:\n    tool:\n      size: 0.3\n",
    );
    assert!(
        m.starts_with(&format!(
            r#"params file {p} (/**): unknown parameter "tool.size" (expected one of: tool_size, "#
        )),
        "{m}"
    );
    // a file that is not there
    let missing = std::env::temp_dir().join("boustro-ros-no-such-params.yaml");
    let m = settings(
        &["--ros-args", "--params-file", missing.to_str().unwrap()],
        "/boustro_coverage",
    )
    .unwrap_err()
    .to_string();
    assert!(
        m.starts_with(&format!(
            "params file {}: cannot read it (",
            missing.display()
        )) && m.ends_with("(expected a readable ROS 2 params YAML file)"),
        "{m}"
    );
}

#[test]
fn names_resolve_in_the_namespace_and_remap() {
    let (_, ros) = split(&[
        "--ros-args",
        "-r",
        "map:=/robot/map",
        "-r",
        "/map:=/second",
        "-r",
        "other_node:coverage_path:=x",
        "-r",
        "plan:=~/plan",
    ])
    .unwrap();
    let r = |name: &str, ns: &str| ros.resolve("map_topic", name, ns, "cover").unwrap();
    // in the root namespace `map` and `/map` are the same name: the first rule applies
    assert_eq!(
        r("/map", "/"),
        Resolved {
            name: "/robot/map".into(),
            rule: Some(0)
        }
    );
    // in /r1 the rule `map` is /r1/map: the absolute /map is the second rule's
    assert_eq!(
        r("/map", "/r1"),
        Resolved {
            name: "/second".into(),
            rule: Some(1)
        }
    );
    assert_eq!(r("map", "/r1").name, "/robot/map");
    assert_eq!(
        r("/r1/other", "/r1"),
        Resolved {
            name: "/r1/other".into(),
            rule: None
        }
    );
    // a rule for another node does not apply; ~ is the node's own name
    assert_eq!(r("coverage_path", "/").name, "/coverage_path");
    assert_eq!(r("plan", "/r1").name, "/r1/cover/plan");
    assert_eq!(r("~/kinds", "/r1").name, "/r1/cover/kinds");
    for (name, why) in [
        ("", "an empty token"),
        ("/a//b", "an empty token"),
        ("/a/", "an empty token"),
        ("/a b", r#"token "a b""#),
        ("/1a", r#"token "1a""#),
        ("/a__b", r#"token "a__b""#),
        ("~x", "~ must be followed by /"),
    ] {
        let e = ros
            .resolve("map_topic", name, "/", "cover")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(&format!(
                "map_topic {name:?} is not a valid ROS name ({why}"
            )),
            "{e}"
        );
    }
}

#[test]
fn node_names_match_as_rclcpp_matches_them() {
    for (p, n, m) in [
        ("/**", "/a", true),
        ("/**", "/a/b/c", true),
        ("/**/c", "/a/b/c", true),
        ("/**/c", "/c", true),
        ("/*/c", "/c", false),
        ("/*/c", "/b/c", true),
        ("/*", "/c", true),
        ("/*", "/b/c", false),
        ("c", "/c", true),
        ("/a/c", "/a/c", true),
        ("/a/c", "/a/d", false),
        ("/a/**", "/a/c", true),
        ("/a/**", "/b/c", false),
    ] {
        assert_eq!(node_matches(p, n), m, "{p} ~ {n}");
    }
}

#[test]
fn node_names_and_namespaces_are_checked() {
    assert!(check_node_name("/", "boustro_coverage").is_ok());
    assert!(check_node_name("/r1/left", "cover_2").is_ok());
    for (ns, n, e) in [
        (
            "/",
            "9bad",
            r#"node name "9bad" is not a valid ROS name (token "9bad""#,
        ),
        (
            "/",
            "a/b",
            r#"node name "a/b" is not a valid ROS name (more than one token"#,
        ),
        (
            "/",
            "",
            r#"node name "" is not a valid ROS name (an empty token"#,
        ),
        (
            "r1",
            "n",
            r#"namespace "r1" is not a valid ROS name (not absolute"#,
        ),
        (
            "/r1/",
            "n",
            r#"namespace "/r1/" is not a valid ROS name (an empty token"#,
        ),
        (
            "/r-1",
            "n",
            r#"namespace "/r-1" is not a valid ROS name (token "r-1""#,
        ),
    ] {
        let m = check_node_name(ns, n).unwrap_err().to_string();
        assert!(m.starts_with(e), "{m}");
    }
}

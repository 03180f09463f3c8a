//! ROS 2 command-line arguments as `ros2 run` and launch_ros pass them, and the node's
//! settings they set: after `--ros-args` (up to a `--`), `-p` / `--param NAME:=VALUE`,
//! `--params-file FILE` (the ROS 2 layout `NODE: {ros__parameters: {NAME: VALUE}}`, with
//! the `/**` and `*` wildcards), `-r` / `--remap` `__node:=NAME`, `__ns:=/NS` and
//! `FROM:=TO` for the node's topic and service names. Parameters are read once, at
//! start (there are no parameter services: `ros2 param` does not see the node).
//!
//! ```
//! use boustro_ros::params::{split_args, Settings};
//! let argv = ["node", "--plan-on-map", "--ros-args", "-p", "tool_size:=0.3", "-r", "map:=/robot/map"];
//! let (own, ros) = split_args(argv.iter().map(|s| s.to_string())).unwrap();
//! assert_eq!(own, ["node", "--plan-on-map"]);
//! let mut settings = Settings::default();
//! for p in ros.parameters("/boustro_coverage").unwrap() {
//!     settings.apply(&p).unwrap();
//! }
//! assert_eq!(settings.plan.tool_size_m, Some(0.3));
//! let map = ros.resolve("map_topic", &settings.map_topic, "/", "boustro_coverage").unwrap();
//! assert_eq!(map.name, "/robot/map");
//! ```

use crate::plan::PlanDefaults;
use boustro::Connectivity;
use boustro::output::WaypointMode;
use boustro::robot::UnknownCells;
use serde::de::{Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;
use std::path::{Path, PathBuf};

/// `--map-topic`'s default.
pub const DEFAULT_MAP_TOPIC: &str = "/map";
/// `--path-topic`'s default.
pub const DEFAULT_PATH_TOPIC: &str = "/coverage_path";
/// `--service`'s default.
pub const DEFAULT_SERVICE: &str = "/compute_coverage_path";
/// `--initialpose-topic`'s default.
pub const DEFAULT_INITIALPOSE_TOPIC: &str = "/initialpose";
/// `--occupied-thresh`'s default (map_server's).
pub const DEFAULT_OCCUPIED_THRESH: f64 = 0.65;
/// `--free-thresh`'s default (map_server's).
pub const DEFAULT_FREE_THRESH: f64 = 0.25;
/// `--node-name`'s default.
pub const DEFAULT_NODE_NAME: &str = "boustro_coverage";

/// The node's parameters: each name (the command-line option with underscores) and the
/// value it takes.
pub const PARAMETERS: &[(&str, &str)] = &[
    ("tool_size", "a double, metres (0: one map cell)"),
    ("inflate", "a double, metres (0: none)"),
    ("planner", "a planner's name"),
    ("effort", "fast, normal or thorough"),
    ("max_seconds", "a double, seconds, at least 0"),
    ("connectivity", "the integer 4 or 8"),
    ("waypoints", "all or turns"),
    ("unknown", "obstacle or free"),
    ("occupied_thresh", "a double from 0 to 1"),
    ("free_thresh", "a double from 0 to 1"),
    ("max_cells", "an integer of at least 1"),
    ("plan_on_map", "a bool (true or false)"),
    ("map_topic", "a topic name"),
    ("path_topic", "a topic name"),
    ("service", "a service name"),
    ("initialpose_topic", "a topic name"),
    (
        "use_sim_time",
        "a bool (accepted and ignored: the node stamps with the system clock)",
    ),
];

/// Why the ROS arguments, a params file or a parameter cannot be used. Each displays as
/// one line naming the argument, file or parameter and what was expected.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ParamError {
    /// A ROS argument without its value (`-p` at the end).
    #[error("--ros-args {flag} needs a value (expected {expected})")]
    MissingValue {
        /// The argument.
        flag: String,
        /// What should follow it.
        expected: &'static str,
    },
    /// A ROS argument the node does not know.
    #[error(
        "--ros-args: unknown ROS argument {0:?} (expected -p/--param NAME:=VALUE, --params-file FILE, -r/--remap FROM:=TO, or -- to end the ROS arguments)"
    )]
    UnknownArgument(String),
    /// A `-p` or `-r` rule that cannot be read.
    #[error("--ros-args {flag} {rule}: {message}")]
    Rule {
        /// `-p` or `-r`.
        flag: String,
        /// The rule as given.
        rule: String,
        /// What is wrong, and what was expected.
        message: String,
    },
    /// A params file that cannot be read.
    #[error(
        "params file {path}: cannot read it ({error}) (expected a readable ROS 2 params YAML file)"
    )]
    Read {
        /// The file.
        path: String,
        /// The error (in the message, so not a `source`).
        error: std::io::Error,
    },
    /// A params file that is not YAML of the ROS 2 layout.
    #[error(
        "params file {path}{at}: {message} (expected the ROS 2 layout `NODE: {{ros__parameters: {{NAME: VALUE}}}}`, NODE the node's full name or a wildcard such as /**)"
    )]
    Layout {
        /// The file.
        path: String,
        /// `:LINE:COLUMN` when known, else empty.
        at: String,
        /// What is wrong.
        message: String,
    },
    /// A parameter the node does not have.
    #[error("{origin}: unknown parameter {name:?} (expected one of: {known})")]
    UnknownParameter {
        /// Where it was given.
        origin: String,
        /// Its name.
        name: String,
        /// The node's parameters.
        known: String,
    },
    /// A parameter of the wrong type or out of range.
    #[error("{origin}: parameter {name}: expected {expected}, got {got}")]
    Value {
        /// Where it was given.
        origin: String,
        /// Its name.
        name: String,
        /// What it takes.
        expected: String,
        /// What it got.
        got: String,
    },
    /// A node, namespace, topic or service name that is not a ROS name.
    #[error("{what} {name:?} is not a valid ROS name ({message})")]
    Name {
        /// Which name.
        what: String,
        /// The name.
        name: String,
        /// Why.
        message: String,
    },
}

/// A parameter value as ROS 2 types it: the YAML scalar's type (`0.3` a double, `3` an
/// integer, `true` a bool, `best` or `"0.3"` a string).
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// `true` / `false` (YAML 1.1 spellings such as `yes` too, as rcl's libyaml reads).
    Bool(bool),
    /// An integer.
    Integer(i64),
    /// A floating-point number.
    Double(f64),
    /// A string.
    String(String),
    /// An array (no parameter of the node takes one).
    Array(Vec<ParamValue>),
    /// No value (`name:` with nothing after it).
    Null,
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            ParamValue::Bool(b) => write!(f, "the bool {b}"),
            ParamValue::Integer(i) => write!(f, "the integer {i}"),
            ParamValue::Double(d) => write!(f, "the double {d}"),
            ParamValue::String(s) => write!(f, "the string {s:?}"),
            ParamValue::Array(a) => write!(f, "an array of {} values", a.len()),
            ParamValue::Null => write!(f, "no value"),
        }
    }
}

/// Where a parameter was given, for messages: `--ros-args -p NAME:=VALUE` or
/// `params file FILE (NODE)`.
#[derive(Clone, Debug, PartialEq)]
pub enum Origin {
    /// A `-p` / `--param` rule, as given.
    Rule(String),
    /// A section of a params file.
    File {
        /// The file.
        path: String,
        /// The section's node name (`/**`, `/boustro_coverage`, ...).
        node: String,
    },
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Origin::Rule(r) => write!(f, "--ros-args -p {r}"),
            Origin::File { path, node } => write!(f, "params file {path} ({node})"),
        }
    }
}

/// A parameter given to the node.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Its name (nested parameter names joined by `.`).
    pub name: String,
    /// Its value.
    pub value: ParamValue,
    /// Where it was given.
    pub origin: Origin,
}

/// Where parameters come from, in the order given on the command line.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamSource {
    /// `-p NAME:=VALUE`.
    Rule(Param),
    /// `--params-file FILE`.
    File(PathBuf),
}

/// A `-r FROM:=TO` rule for a topic or service name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Remap {
    /// `NODE:` before `FROM`: the rule applies only to the node of that name.
    pub node: Option<String>,
    /// The name it replaces.
    pub from: String,
    /// The name it gives.
    pub to: String,
}

/// The ROS arguments of a command line.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RosArgs {
    /// `-r __node:=NAME` (or `__name`): the node's name.
    pub node_name: Option<String>,
    /// `-r __ns:=/NS`: the node's namespace.
    pub namespace: Option<String>,
    /// The topic and service remaps, in order (the first that matches a name applies).
    pub remaps: Vec<Remap>,
    /// The `-p` rules and params files, in order (a later value wins).
    pub sources: Vec<ParamSource>,
    /// Logging arguments that are accepted and have no effect (the node logs to stderr).
    pub ignored: Vec<String>,
}

/// A name of the node after resolution and remapping.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Resolved {
    /// The full name (`/map`, `/robot1/coverage_path`).
    pub name: String,
    /// The index in [`RosArgs::remaps`] of the rule that gave it, if one did.
    pub rule: Option<usize>,
}

/// Split a command line (the program's name first) into the node's own arguments (the
/// program's name, then everything outside `--ros-args ... --`) and the ROS arguments.
/// `--ros-args` may appear more than once; a `--` ends the ROS arguments it follows.
pub fn split_args<I: IntoIterator<Item = String>>(
    args: I,
) -> Result<(Vec<String>, RosArgs), ParamError> {
    let mut own = Vec::new();
    let mut ros = RosArgs::default();
    let mut in_ros = false;
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        if !in_ros {
            if a == "--ros-args" {
                in_ros = true;
            } else {
                own.push(a);
            }
            continue;
        }
        let mut value = |flag: &str, expected: &'static str| {
            it.next().ok_or_else(|| ParamError::MissingValue {
                flag: flag.to_string(),
                expected,
            })
        };
        match a.as_str() {
            "--ros-args" => {}
            "--" => in_ros = false,
            "-p" | "--param" => {
                let rule = value(&a, "NAME:=VALUE, for example tool_size:=0.3")?;
                ros.sources.push(ParamSource::Rule(param_rule(&a, &rule)?));
            }
            "--params-file" => {
                let file = value(&a, "a ROS 2 params YAML file")?;
                ros.sources.push(ParamSource::File(PathBuf::from(file)));
            }
            "-r" | "--remap" => {
                let rule = value(&a, "FROM:=TO, for example map:=/robot1/map")?;
                remap_rule(&a, &rule, &mut ros)?;
            }
            "--log-level" | "--log-config-file" | "--log-file-name" => {
                let v = value(&a, "a value")?;
                ros.ignored.push(format!("{a} {v}"));
            }
            "--enable-rosout-logs"
            | "--disable-rosout-logs"
            | "--enable-stdout-logs"
            | "--disable-stdout-logs"
            | "--enable-external-lib-logs"
            | "--disable-external-lib-logs" => ros.ignored.push(a),
            _ => return Err(ParamError::UnknownArgument(a)),
        }
    }
    Ok((own, ros))
}

/// `NAME:=VALUE`, the value typed as YAML (as rcl types it).
fn param_rule(flag: &str, rule: &str) -> Result<Param, ParamError> {
    let bad = |message: String| ParamError::Rule {
        flag: flag.to_string(),
        rule: rule.to_string(),
        message,
    };
    let (name, text) = rule
        .split_once(":=")
        .ok_or_else(|| bad("expected NAME:=VALUE, for example tool_size:=0.3".to_string()))?;
    if name.is_empty() {
        return Err(bad(
            "no parameter name before := (expected NAME:=VALUE)".to_string()
        ));
    }
    let value = yaml_value(text).map_err(|e| bad(format!("the value is not YAML ({e})")))?;
    Ok(Param {
        name: name.to_string(),
        value,
        origin: Origin::Rule(rule.to_string()),
    })
}

/// `-r [NODE:]FROM:=TO`, `__node:=NAME`, `__name:=NAME`, `__ns:=NS`.
fn remap_rule(flag: &str, rule: &str, ros: &mut RosArgs) -> Result<(), ParamError> {
    let bad = |message: &str| ParamError::Rule {
        flag: flag.to_string(),
        rule: rule.to_string(),
        message: message.to_string(),
    };
    let (from, to) = rule
        .split_once(":=")
        .ok_or_else(|| bad("expected FROM:=TO, for example map:=/robot1/map"))?;
    let (node, from) = match from.split_once(':') {
        Some((n, f)) => (Some(n.to_string()), f),
        None => (None, from),
    };
    if from.is_empty() || to.is_empty() {
        return Err(bad("an empty name (expected FROM:=TO, both names)"));
    }
    match from {
        "__node" | "__name" => ros.node_name = Some(to.to_string()),
        "__ns" => {
            ros.namespace = Some(if to.starts_with('/') {
                to.to_string()
            } else {
                format!("/{to}")
            })
        }
        f if f.starts_with("__") => {
            return Err(bad(
                "unknown special name (expected __node, __name or __ns, or a topic or service name)",
            ));
        }
        _ => ros.remaps.push(Remap {
            node,
            from: from.to_string(),
            to: to.to_string(),
        }),
    }
    Ok(())
}

impl RosArgs {
    /// The parameters that apply to the node of full name `fqn` (`/ns/name`), in the
    /// order given (a later value of the same name wins): each `-p` rule, and the
    /// sections of each params file whose node name matches `fqn`. Reads the files.
    pub fn parameters(&self, fqn: &str) -> Result<Vec<Param>, ParamError> {
        let mut out = Vec::new();
        for s in &self.sources {
            match s {
                ParamSource::Rule(p) => out.push(p.clone()),
                ParamSource::File(path) => {
                    let shown = path.display().to_string();
                    let text = std::fs::read_to_string(path).map_err(|error| ParamError::Read {
                        path: shown.clone(),
                        error,
                    })?;
                    for section in params_file_sections(&text, path)? {
                        if node_matches(&section.node, fqn) {
                            out.extend(section.params.into_iter().map(|(name, value)| Param {
                                name,
                                value,
                                origin: Origin::File {
                                    path: shown.clone(),
                                    node: section.node.clone(),
                                },
                            }));
                        }
                    }
                }
            }
        }
        Ok(out)
    }

    /// The params files given whose sections name no node `fqn` matches (their
    /// parameters are for other nodes; worth a warning).
    pub fn files_without_section(&self, fqn: &str) -> Vec<PathBuf> {
        self.sources
            .iter()
            .filter_map(|s| match s {
                ParamSource::File(p) => Some(p),
                ParamSource::Rule(_) => None,
            })
            .filter(|p| {
                std::fs::read_to_string(p)
                    .ok()
                    .and_then(|t| params_file_sections(&t, p).ok())
                    .is_some_and(|ss| !ss.iter().any(|s| node_matches(&s.node, fqn)))
            })
            .cloned()
            .collect()
    }

    /// The name `name` (the value of parameter `what`) of the node `node` in namespace
    /// `namespace`, resolved (relative names are in the namespace, `~` is the node's own
    /// name) and remapped by the first `-r` rule whose resolved FROM is that name.
    pub fn resolve(
        &self,
        what: &str,
        name: &str,
        namespace: &str,
        node: &str,
    ) -> Result<Resolved, ParamError> {
        let full = resolve_name(what, name, namespace, node)?;
        for (i, r) in self.remaps.iter().enumerate() {
            if r.node.as_deref().is_some_and(|n| n != node) {
                continue;
            }
            let from = resolve_name("-r FROM", &r.from, namespace, node)?;
            if from == full {
                return Ok(Resolved {
                    name: resolve_name("-r TO", &r.to, namespace, node)?,
                    rule: Some(i),
                });
            }
        }
        Ok(Resolved {
            name: full,
            rule: None,
        })
    }
}

/// A topic or service name in full: `/x` as it is, `~/x` under the node's full name, and
/// a relative `x` in `namespace`. Each token is letters, digits and `_`, not starting with
/// a digit, without `__`.
pub fn resolve_name(
    what: &str,
    name: &str,
    namespace: &str,
    node: &str,
) -> Result<String, ParamError> {
    let bad = |message: &str| ParamError::Name {
        what: what.to_string(),
        name: name.to_string(),
        message: message.to_string(),
    };
    let ns = namespace.trim_end_matches('/');
    let full = if name.starts_with('/') {
        name.to_string()
    } else if name == "~" {
        format!("{ns}/{node}")
    } else if let Some(rest) = name.strip_prefix("~/") {
        format!("{ns}/{node}/{rest}")
    } else if name.starts_with('~') {
        return Err(bad("~ must be followed by / (expected ~/NAME)"));
    } else {
        format!("{ns}/{name}")
    };
    let tokens: Vec<&str> = full[1..].split('/').collect();
    if full.len() < 2 || tokens.iter().any(|t| t.is_empty()) {
        return Err(bad(
            "an empty token (expected /a/b: no // and no / at the end)",
        ));
    }
    for t in tokens {
        let ok = t.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && !t.starts_with(|c: char| c.is_ascii_digit())
            && !t.contains("__");
        if !ok {
            return Err(bad(&format!(
                "token {t:?} (expected letters, digits and _, not starting with a digit, no __)"
            )));
        }
    }
    Ok(full)
}

/// Check a node's name and namespace: the name one token (letters, digits and `_`, not
/// starting with a digit, no `__`), the namespace `/` or an absolute name of such tokens.
pub fn check_node_name(namespace: &str, name: &str) -> Result<(), ParamError> {
    if namespace != "/" {
        if !namespace.starts_with('/') {
            return Err(ParamError::Name {
                what: "namespace".to_string(),
                name: namespace.to_string(),
                message: "not absolute (expected / or /NS, for example /robot1)".to_string(),
            });
        }
        resolve_name("namespace", namespace, "/", "")?;
    }
    if name.contains('/') || name.starts_with('~') {
        return Err(ParamError::Name {
            what: "node name".to_string(),
            name: name.to_string(),
            message: "more than one token (expected a name without /: the namespace is set apart)"
                .to_string(),
        });
    }
    resolve_name("node name", &format!("/{name}"), "/", "").map_err(|e| match e {
        ParamError::Name { what, message, .. } => ParamError::Name {
            what,
            name: name.to_string(),
            message,
        },
        e => e,
    })?;
    Ok(())
}

/// Whether a params file's node name (`/**`, `/*/name`, `/ns/name`, `name`) matches the
/// node's full name `fqn`, as rclcpp matches them: a missing leading `/` is added, `*`
/// is one token and `**` any number of tokens (none too).
///
/// ```
/// use boustro_ros::params::node_matches;
/// assert!(node_matches("/**", "/r1/boustro_coverage"));
/// assert!(node_matches("boustro_coverage", "/boustro_coverage"));
/// assert!(node_matches("/*/boustro_coverage", "/r1/boustro_coverage"));
/// assert!(!node_matches("/boustro_coverage", "/r1/boustro_coverage"));
/// ```
pub fn node_matches(pattern: &str, fqn: &str) -> bool {
    fn m(p: &[&str], n: &[&str]) -> bool {
        match p.split_first() {
            None => n.is_empty(),
            Some((&"**", rest)) => (0..=n.len()).any(|k| m(rest, &n[k..])),
            Some((&"*", rest)) => !n.is_empty() && m(rest, &n[1..]),
            Some((t, rest)) => n.first() == Some(t) && m(rest, &n[1..]),
        }
    }
    let split = |s: &str| -> Vec<String> {
        s.split('/')
            .filter(|t| !t.is_empty())
            .map(str::to_string)
            .collect()
    };
    let (p, n) = (split(pattern), split(fqn));
    let p: Vec<&str> = p.iter().map(String::as_str).collect();
    let n: Vec<&str> = n.iter().map(String::as_str).collect();
    m(&p, &n)
}

/// One node's section of a params file.
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    /// The node name it is for, its keys joined by `/` (`/**`, `/ns/name`).
    pub node: String,
    /// Its parameters in file order (nested names joined by `.`).
    pub params: Vec<(String, ParamValue)>,
}

/// The sections of a ROS 2 params file: a mapping from node names (nested mappings of
/// namespaces allowed) to `ros__parameters` mappings. `path` names the file in errors.
///
/// ```
/// use boustro_ros::params::{params_file_sections, ParamValue};
/// let text = "/**:\n  ros__parameters:\n    tool_size: 0.3\n    plan_on_map: true\n";
/// let s = params_file_sections(text, "p.yaml".as_ref()).unwrap();
/// assert_eq!(s[0].node, "/**");
/// assert_eq!(s[0].params[0], ("tool_size".to_string(), ParamValue::Double(0.3)));
/// ```
pub fn params_file_sections(text: &str, path: &Path) -> Result<Vec<Section>, ParamError> {
    let shown = path.display().to_string();
    let layout = |message: String| ParamError::Layout {
        path: shown.clone(),
        at: String::new(),
        message,
    };
    let tree: Yaml = serde_saphyr::from_str(text).map_err(|e| {
        let at = e
            .location()
            .filter(|l| l.line() > 0)
            .map(|l| format!(":{}:{}", l.line(), l.column()))
            .unwrap_or_default();
        let message = e.without_snippet().to_string();
        let mut message = message
            .lines()
            .next()
            .unwrap_or("invalid YAML")
            .trim()
            .to_string();
        if let Some(i) = message.find(" at line ") {
            message.truncate(i);
        }
        ParamError::Layout {
            path: shown.clone(),
            at,
            message: format!("not YAML: {message}"),
        }
    })?;
    let Yaml::Map(top) = tree else {
        return Err(layout(if tree == Yaml::Null {
            "the file is empty".to_string()
        } else {
            format!(
                "the top level is {} instead of a mapping of node names",
                tree.describe()
            )
        }));
    };
    let mut out = Vec::new();
    walk(&top, "", &mut out).map_err(layout)?;
    if out.is_empty() {
        return Err(layout("no ros__parameters".to_string()));
    }
    Ok(out)
}

fn walk(map: &[(String, Yaml)], prefix: &str, out: &mut Vec<Section>) -> Result<(), String> {
    for (key, value) in map {
        if key == "ros__parameters" {
            if prefix.is_empty() {
                return Err("ros__parameters at the top level, outside a node name".to_string());
            }
            let Yaml::Map(params) = value else {
                return Err(format!(
                    "{prefix}: ros__parameters is {} instead of a mapping of parameter names",
                    value.describe()
                ));
            };
            let mut flat = Vec::new();
            flatten(params, "", &mut flat);
            out.push(Section {
                node: if prefix.starts_with('/') {
                    prefix.to_string()
                } else {
                    format!("/{prefix}")
                },
                params: flat,
            });
            continue;
        }
        let node = if prefix.is_empty() {
            key.clone()
        } else {
            format!(
                "{}/{}",
                prefix.trim_end_matches('/'),
                key.trim_start_matches('/')
            )
        };
        match value {
            Yaml::Map(inner) => walk(inner, &node, out)?,
            v => {
                return Err(format!(
                    "{node} is {} where a node name's mapping with ros__parameters belongs",
                    v.describe()
                ));
            }
        }
    }
    Ok(())
}

fn flatten(map: &[(String, Yaml)], prefix: &str, out: &mut Vec<(String, ParamValue)>) {
    for (key, value) in map {
        let name = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match value {
            Yaml::Map(inner) => flatten(inner, &name, out),
            v => out.push((name, v.to_param())),
        }
    }
}

/// A YAML scalar as a parameter value (`-p NAME:=VALUE`'s VALUE).
fn yaml_value(text: &str) -> Result<ParamValue, String> {
    let tree: Yaml = serde_saphyr::from_str(text).map_err(|e| {
        e.without_snippet()
            .to_string()
            .lines()
            .next()
            .unwrap_or("invalid YAML")
            .to_string()
    })?;
    match tree {
        Yaml::Map(_) => Err("a mapping (expected a single value)".to_string()),
        t => Ok(t.to_param()),
    }
}

/// A YAML document as a tree (mapping keys as text).
#[derive(Clone, Debug, PartialEq)]
enum Yaml {
    Null,
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
    Seq(Vec<Yaml>),
    Map(Vec<(String, Yaml)>),
}

impl Yaml {
    fn describe(&self) -> String {
        match self {
            Yaml::Map(_) => "a mapping".to_string(),
            v => v.to_param().to_string(),
        }
    }

    fn to_param(&self) -> ParamValue {
        match self {
            Yaml::Null => ParamValue::Null,
            Yaml::Bool(b) => ParamValue::Bool(*b),
            Yaml::Int(i) => ParamValue::Integer(*i),
            Yaml::Float(f) => ParamValue::Double(*f),
            Yaml::Str(s) => ParamValue::String(s.clone()),
            Yaml::Seq(v) => ParamValue::Array(v.iter().map(Yaml::to_param).collect()),
            Yaml::Map(m) => ParamValue::Array(m.iter().map(|(_, v)| v.to_param()).collect()),
        }
    }

    fn key(self) -> String {
        match self {
            Yaml::Str(s) => s,
            Yaml::Int(i) => i.to_string(),
            Yaml::Float(f) => f.to_string(),
            Yaml::Bool(b) => b.to_string(),
            Yaml::Null => "~".to_string(),
            v => v.describe(),
        }
    }
}

impl<'de> Deserialize<'de> for Yaml {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Yaml;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a YAML value")
            }
            fn visit_unit<E>(self) -> Result<Yaml, E> {
                Ok(Yaml::Null)
            }
            fn visit_none<E>(self) -> Result<Yaml, E> {
                Ok(Yaml::Null)
            }
            fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Yaml, D::Error> {
                Yaml::deserialize(d)
            }
            fn visit_bool<E>(self, v: bool) -> Result<Yaml, E> {
                Ok(Yaml::Bool(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Yaml, E> {
                Ok(Yaml::Int(v))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Yaml, E> {
                i64::try_from(v).map(Yaml::Int).map_err(|_| {
                    E::custom(format!(
                        "the integer {v} is too large for a ROS parameter (64-bit signed)"
                    ))
                })
            }
            fn visit_f64<E>(self, v: f64) -> Result<Yaml, E> {
                Ok(Yaml::Float(v))
            }
            fn visit_str<E>(self, v: &str) -> Result<Yaml, E> {
                Ok(Yaml::Str(v.to_string()))
            }
            fn visit_string<E>(self, v: String) -> Result<Yaml, E> {
                Ok(Yaml::Str(v))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Yaml, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element()? {
                    v.push(x);
                }
                Ok(Yaml::Seq(v))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Yaml, A::Error> {
                let mut v = Vec::new();
                while let Some((k, x)) = map.next_entry::<Yaml, Yaml>()? {
                    v.push((k.key(), x));
                }
                Ok(Yaml::Map(v))
            }
        }
        d.deserialize_any(V)
    }
}

/// The node's settings: its command-line options, then its ROS parameters over them.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// `tool_size`, `inflate`, `planner`, `effort`, `connectivity`, `waypoints`: what a
    /// request leaves empty; `max_seconds`.
    pub plan: PlanDefaults,
    /// `unknown`.
    pub unknown: UnknownCells,
    /// `occupied_thresh`.
    pub occupied_thresh: f64,
    /// `free_thresh`.
    pub free_thresh: f64,
    /// `max_cells`.
    pub max_cells: u64,
    /// `plan_on_map`.
    pub plan_on_map: bool,
    /// `map_topic`.
    pub map_topic: String,
    /// `path_topic`.
    pub path_topic: String,
    /// `service`.
    pub service: String,
    /// `initialpose_topic`.
    pub initialpose_topic: String,
}

impl Default for Settings {
    /// The defaults of the command-line options.
    fn default() -> Self {
        Settings {
            plan: PlanDefaults::default(),
            unknown: UnknownCells::Obstacle,
            occupied_thresh: DEFAULT_OCCUPIED_THRESH,
            free_thresh: DEFAULT_FREE_THRESH,
            max_cells: boustro::Grid::DEFAULT_CELL_LIMIT,
            plan_on_map: false,
            map_topic: DEFAULT_MAP_TOPIC.to_string(),
            path_topic: DEFAULT_PATH_TOPIC.to_string(),
            service: DEFAULT_SERVICE.to_string(),
            initialpose_topic: DEFAULT_INITIALPOSE_TOPIC.to_string(),
        }
    }
}

impl Settings {
    /// Set parameter `p`: its name must be one of [`PARAMETERS`] and its value of that
    /// parameter's type and range (an integer is taken for a double).
    pub fn apply(&mut self, p: &Param) -> Result<(), ParamError> {
        let Some((_, expected)) = PARAMETERS.iter().find(|(n, _)| *n == p.name) else {
            let known: Vec<&str> = PARAMETERS.iter().map(|(n, _)| *n).collect();
            return Err(ParamError::UnknownParameter {
                origin: p.origin.to_string(),
                name: p.name.clone(),
                known: known.join(", "),
            });
        };
        let wrong = |expected: String| ParamError::Value {
            origin: p.origin.to_string(),
            name: p.name.clone(),
            expected,
            got: p.value.to_string(),
        };
        let double = || match p.value {
            ParamValue::Double(d) if d.is_finite() => Ok(d),
            ParamValue::Integer(i) => Ok(i as f64),
            _ => Err(wrong(expected.to_string())),
        };
        let string = || match &p.value {
            ParamValue::String(s) if !s.is_empty() => Ok(s.clone()),
            _ => Err(wrong(expected.to_string())),
        };
        let boolean = || match p.value {
            ParamValue::Bool(b) => Ok(b),
            _ => Err(wrong(expected.to_string())),
        };
        match p.name.as_str() {
            "tool_size" => self.plan.tool_size_m = Some(double()?).filter(|&v| v != 0.0),
            "inflate" => self.plan.inflate_m = Some(double()?).filter(|&v| v != 0.0),
            "planner" => {
                let s = string()?;
                if boustro::planner(&s).is_none() {
                    let known: Vec<_> = boustro::planners().iter().map(|p| p.name()).collect();
                    return Err(wrong(format!("one of: {}", known.join(", "))));
                }
                self.plan.planner = s;
            }
            "effort" => {
                self.plan.effort = string()?
                    .parse()
                    .map_err(|_: String| wrong(expected.to_string()))?
            }
            "max_seconds" => {
                let v = double()?;
                if v < 0.0 {
                    return Err(wrong(expected.to_string()));
                }
                self.plan.max_seconds = Some(v);
            }
            "connectivity" => {
                self.plan.connectivity = match &p.value {
                    ParamValue::Integer(8) => Connectivity::Eight,
                    ParamValue::Integer(4) => Connectivity::Four,
                    ParamValue::String(s) if s == "8" => Connectivity::Eight,
                    ParamValue::String(s) if s == "4" => Connectivity::Four,
                    _ => return Err(wrong(expected.to_string())),
                }
            }
            "waypoints" => {
                self.plan.waypoints = match string()?.as_str() {
                    "all" => WaypointMode::All,
                    "turns" => WaypointMode::Turns,
                    _ => return Err(wrong(expected.to_string())),
                }
            }
            "unknown" => {
                self.unknown = match string()?.as_str() {
                    "obstacle" => UnknownCells::Obstacle,
                    "free" => UnknownCells::Free,
                    _ => return Err(wrong(expected.to_string())),
                }
            }
            "occupied_thresh" | "free_thresh" => {
                let v = double()?;
                if !(0.0..=1.0).contains(&v) {
                    return Err(wrong(expected.to_string()));
                }
                if p.name == "occupied_thresh" {
                    self.occupied_thresh = v;
                } else {
                    self.free_thresh = v;
                }
            }
            "max_cells" => {
                self.max_cells = match p.value {
                    ParamValue::Integer(i) if i >= 1 => i as u64,
                    _ => return Err(wrong(expected.to_string())),
                }
            }
            "plan_on_map" => self.plan_on_map = boolean()?,
            "map_topic" => self.map_topic = string()?,
            "path_topic" => self.path_topic = string()?,
            "service" => self.service = string()?,
            "initialpose_topic" => self.initialpose_topic = string()?,
            "use_sim_time" => {
                boolean()?;
            }
            _ => {}
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;

//! `boustro-ros-node`: a ROS 2 node (ros2-client on RustDDS, no ROS installation) that
//! plans coverage paths on the map of a `nav_msgs/OccupancyGrid` topic. See docs/ros2.md.

use anyhow::{Result, anyhow};
use boustro::output::WaypointMode;
use boustro::robot::{LoadedMap, UnknownCells};
use boustro::{Connectivity, Effort};
use boustro_ros::fresh::Since;
use boustro_ros::map::{Thresholds, loaded_map};
use boustro_ros::msg::{
    ComputeCoveragePathRequest, ComputeCoveragePathResponse, CycloneFramed, MultiArrayDimension,
    MultiArrayLayout, OccupancyGrid, Path, PoseWithCovarianceStamped, UInt8MultiArray,
};
use boustro_ros::params::{self, RosArgs, Settings, split_args};
use boustro_ros::plan::{Defaults, PlanDefaults, StartPose, respond};
use clap::parser::ValueSource;
use clap::{ArgMatches, CommandFactory, FromArgMatches, Parser, ValueEnum};
use ros2_client::qos::{Durability, History};
use ros2_client::{
    Context, ContextOptions, MessageTypeName, Name, NodeName, NodeOptions, QosProfile,
};
use rustdds::{QosPolicies, TopicKind};
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Conn {
    /// Diagonals without corner cutting.
    #[value(name = "8")]
    Eight,
    /// Four neighbours.
    #[value(name = "4")]
    Four,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum WaypointsArg {
    /// Every cell of the walk.
    All,
    /// The start, the end and the cells where the heading changes.
    Turns,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum UnknownArg {
    /// Unknown cells are blocked.
    Obstacle,
    /// Unknown cells are free.
    Free,
}

/// A ROS 2 coverage path planner node: subscribes to a nav_msgs/OccupancyGrid, serves
/// boustro_msgs/srv/ComputeCoveragePath and publishes the path latched.
#[derive(Parser, Debug)]
#[command(
    name = "boustro-ros-node",
    version,
    after_help = "ROS 2 arguments (as `ros2 run` and launch_ros pass them), after --ros-args and up to a `--`:
  -p, --param NAME:=VALUE    a parameter: the options above with underscores (tool_size, planner,
                             connectivity, map_topic, ...; see docs/ros2.md); read at start only
  --params-file FILE         a ROS 2 params YAML file (NODE: {ros__parameters: {...}}, NODE the
                             node's full name or a wildcard such as /**)
  -r, --remap __node:=NAME   the node's name (as --node-name); __ns:=/NS its namespace
  -r, --remap FROM:=TO       a topic or service name (map, coverage_path, initialpose, ...)
Parameters given after --ros-args override the options above; among them a later one wins."
)]
struct Args {
    /// The map topic (transient local, reliable, as Nav2's map_server publishes it).
    #[arg(long, default_value = params::DEFAULT_MAP_TOPIC)]
    map_topic: String,
    /// The path topic (nav_msgs/Path, latched); the kinds of its poses go to
    /// PATH_TOPIC/kinds (std_msgs/UInt8MultiArray: 0 cover, 1 transit).
    #[arg(long, default_value = params::DEFAULT_PATH_TOPIC)]
    path_topic: String,
    /// The service name.
    #[arg(long, default_value = params::DEFAULT_SERVICE)]
    service: String,
    /// The initial pose topic (geometry_msgs/PoseWithCovarianceStamped, as RViz's "2D Pose
    /// Estimate" publishes it): the latest pose, in the map frame, is the start of requests
    /// without use_start and of --plan-on-map plans.
    #[arg(long, default_value = params::DEFAULT_INITIALPOSE_TOPIC)]
    initialpose_topic: String,
    /// Also plan (default start and options) as soon as a map arrives, and publish it.
    #[arg(long)]
    plan_on_map: bool,
    /// The tool's width, metres (requests may give their own).
    #[arg(long, value_name = "METERS")]
    tool_size: Option<f64>,
    /// Clearance kept from obstacles, metres.
    #[arg(long, value_name = "METERS")]
    inflate: Option<f64>,
    /// The planner (requests may give their own).
    #[arg(long, default_value = boustro::DEFAULT_PLANNER)]
    planner: String,
    /// fast, normal or thorough (requests may give their own).
    #[arg(long, default_value = "normal", value_parser = parse_effort)]
    effort: Effort,
    /// A time limit on the search of each request, seconds (`best`; default: none). Opt-in:
    /// a search cut short depends on the machine's speed; the reply's message says when.
    #[arg(long, value_name = "S", value_parser = parse_seconds)]
    max_seconds: Option<f64>,
    /// Neighbourhood.
    #[arg(long, value_enum, default_value = "8")]
    connectivity: Conn,
    /// Which cells become poses (requests may give their own).
    #[arg(long, value_enum, default_value = "all")]
    waypoints: WaypointsArg,
    /// What unknown cells (-1, or between the thresholds) become.
    #[arg(long, value_enum, default_value = "obstacle")]
    unknown: UnknownArg,
    /// Occupancy (0-1) above which a cell is occupied.
    #[arg(long, default_value_t = params::DEFAULT_OCCUPIED_THRESH)]
    occupied_thresh: f64,
    /// Occupancy (0-1) below which a cell is free.
    #[arg(long, default_value_t = params::DEFAULT_FREE_THRESH)]
    free_thresh: f64,
    /// Largest map accepted, in cells.
    #[arg(long, default_value_t = boustro::Grid::DEFAULT_CELL_LIMIT)]
    max_cells: u64,
    /// The node's name (--ros-args -r __node:=NAME overrides it).
    #[arg(long, default_value = params::DEFAULT_NODE_NAME)]
    node_name: String,
    /// The node's namespace (--ros-args -r __ns:=/NS overrides it).
    #[arg(long, default_value = "/")]
    namespace: String,
    /// The DDS domain (ROS_DOMAIN_ID); default: $ROS_DOMAIN_ID, else 0.
    #[arg(long, env = "ROS_DOMAIN_ID", default_value_t = 0, value_parser = clap::value_parser!(u16).range(0..=232))]
    domain_id: u16,
}

fn parse_effort(text: &str) -> Result<Effort, String> {
    text.parse()
}

fn parse_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(s) if s.is_finite() && s >= 0.0 => Ok(s),
        _ => Err(format!(
            "expected a number of seconds of at least 0 (for example 2.5), found {text:?}"
        )),
    }
}

impl Args {
    /// The settings the options give, before any ROS parameter.
    fn settings(&self) -> Settings {
        Settings {
            plan: PlanDefaults {
                tool_size_m: self.tool_size,
                inflate_m: self.inflate,
                planner: self.planner.clone(),
                effort: self.effort,
                connectivity: match self.connectivity {
                    Conn::Eight => Connectivity::Eight,
                    Conn::Four => Connectivity::Four,
                },
                waypoints: match self.waypoints {
                    WaypointsArg::All => WaypointMode::All,
                    WaypointsArg::Turns => WaypointMode::Turns,
                },
                max_seconds: self.max_seconds,
            },
            unknown: match self.unknown {
                UnknownArg::Obstacle => UnknownCells::Obstacle,
                UnknownArg::Free => UnknownCells::Free,
            },
            occupied_thresh: self.occupied_thresh,
            free_thresh: self.free_thresh,
            max_cells: self.max_cells,
            plan_on_map: self.plan_on_map,
            map_topic: self.map_topic.clone(),
            path_topic: self.path_topic.clone(),
            service: self.service.clone(),
            initialpose_topic: self.initialpose_topic.clone(),
        }
    }
}

/// What the node runs with: the options, the ROS parameters over them, and its names
/// resolved and remapped.
#[derive(Debug)]
struct Config {
    settings: Settings,
    node: NodeName,
    domain_id: u16,
    map_topic: String,
    path_topic: String,
    kinds_topic: String,
    service: String,
    initialpose_topic: String,
}

fn main() -> ExitCode {
    // lossy: a non-UTF-8 argument becomes an error message of clap's or ours, not a panic
    let argv: Vec<String> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let (own, ros) = match split_args(argv) {
        Ok(x) => x,
        Err(e) => return fail(&e.to_string()),
    };
    let matches = match Args::command().try_get_matches_from(&own) {
        Ok(m) => m,
        Err(e) if !e.use_stderr() => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let text = e.to_string();
            let line = text
                .lines()
                .find(|l| l.starts_with("error:"))
                .unwrap_or("error: bad arguments");
            return fail(line.trim_start_matches("error: "));
        }
    };
    let args = match Args::from_arg_matches(&matches) {
        Ok(a) => a,
        Err(e) => return fail(e.to_string().lines().next().unwrap_or("bad arguments")),
    };
    let config = match configure(&args, &matches, &ros) {
        Ok(c) => c,
        Err(e) => return fail(&chain(&e)),
    };
    match run(config) {
        Ok(never) => match never {},
        Err(e) => fail(&chain(&e)),
    }
}

fn fail(message: &str) -> ExitCode {
    eprintln!(
        "boustro-ros-node: {}",
        message.trim_start_matches("error: ")
    );
    ExitCode::from(2)
}

fn chain(e: &anyhow::Error) -> String {
    let msg: Vec<String> = e.chain().map(|c| c.to_string()).collect();
    msg.join(": ")
}

/// The options, then the ROS parameters over them (a note when one overrides an option
/// given), checked; the node's name and its topic and service names resolved and
/// remapped. Everything is checked here, before DDS starts.
fn configure(args: &Args, matches: &ArgMatches, ros: &RosArgs) -> Result<Config> {
    let mut settings = args.settings();
    let base = ros
        .node_name
        .clone()
        .unwrap_or_else(|| args.node_name.clone());
    let ns = ros
        .namespace
        .clone()
        .unwrap_or_else(|| args.namespace.clone());
    params::check_node_name(&ns, &base)?;
    let node = NodeName::new(&ns, &base)
        .map_err(|e| anyhow!("node name {base:?} in namespace {ns:?}: {e}"))?;
    let fqn = node.fully_qualified_name();
    let options: Vec<String> = Args::command()
        .get_arguments()
        .map(|a| a.get_id().to_string())
        .collect();
    // notes and warnings only once everything is good, so that an error is the only line
    let mut noted: Vec<String> = Vec::new();
    let mut notes = Vec::new();
    for p in ros.parameters(&fqn)? {
        settings.apply(&p)?;
        if options.contains(&p.name)
            && matches.value_source(&p.name) == Some(ValueSource::CommandLine)
            && !noted.contains(&p.name)
        {
            notes.push(format!(
                "boustro-ros-node: note: parameter {} ({}) overrides --{}",
                p.name,
                p.origin,
                p.name.replace('_', "-")
            ));
            noted.push(p.name.clone());
        }
    }
    for f in ros.files_without_section(&fqn) {
        notes.push(format!(
            "boustro-ros-node: warning: params file {}: no section for node {fqn} (its parameters are for other nodes)",
            f.display()
        ));
    }
    for a in &ros.ignored {
        notes.push(format!(
            "boustro-ros-node: note: --ros-args {a} has no effect (the node logs to stderr)"
        ));
    }
    if boustro::planner(&settings.plan.planner).is_none() {
        let known: Vec<_> = boustro::planners().iter().map(|p| p.name()).collect();
        anyhow::bail!(
            "unknown planner {:?} (expected one of: {})",
            settings.plan.planner,
            known.join(", ")
        );
    }
    let (free, occupied) = (settings.free_thresh, settings.occupied_thresh);
    if !(0.0 <= free && free <= occupied && occupied <= 1.0) {
        anyhow::bail!(
            "free_thresh {free} and occupied_thresh {occupied} (--free-thresh, --occupied-thresh or their parameters; expected 0 <= free <= occupied <= 1)"
        );
    }
    let (ns, base) = (node.namespace().to_string(), node.base_name().to_string());
    let mut used = Vec::new();
    let mut resolve = |what: &str, name: &str| -> Result<String> {
        let r = ros.resolve(what, name, &ns, &base)?;
        used.extend(r.rule);
        Ok(r.name)
    };
    let map_topic = resolve("map_topic", &settings.map_topic)?;
    let path_topic = resolve("path_topic", &settings.path_topic)?;
    let service = resolve("service", &settings.service)?;
    let initialpose_topic = resolve("initialpose_topic", &settings.initialpose_topic)?;
    for (i, r) in ros.remaps.iter().enumerate() {
        if !used.contains(&i) && r.node.as_deref().is_none_or(|n| n == base) {
            notes.push(format!(
                "boustro-ros-node: warning: -r {}:={} names none of the node's topics and services ({map_topic}, {path_topic}, {service}, {initialpose_topic})",
                r.from, r.to
            ));
        }
    }
    for n in notes {
        eprintln!("{n}");
    }
    Ok(Config {
        settings,
        kinds_topic: format!("{path_topic}/kinds"),
        node,
        domain_id: args.domain_id,
        map_topic,
        path_topic,
        service,
        initialpose_topic,
    })
}

/// A full ROS name `/a/b` as ros2-client's namespace and base name.
fn name(full: &str) -> Result<Name> {
    let full = full.trim_end_matches('/');
    let (ns, base) = match full.rsplit_once('/') {
        Some(("", b)) => ("/", b),
        Some((ns, b)) => (ns, b),
        None => ("/", full),
    };
    Name::new(ns, base).map_err(|e| anyhow!("{full:?} is not a ROS name ({e:?})"))
}

/// The longest a request's path waits for its reply to be acknowledged before it is
/// published latched anyway (a client that went away, a slow link).
const LATCH_WAIT: Duration = Duration::from_secs(5);

fn run(cfg: Config) -> Result<std::convert::Infallible> {
    // requests and initial poses written before this instant are not acted on (see
    // boustro_ros::fresh): taken before DDS starts, so that nothing it delivers is older
    let since = Since::now();
    let s = &cfg.settings;
    let th = Thresholds {
        occupied: s.occupied_thresh,
        free: s.free_thresh,
        unknown: s.unknown,
    };
    let mut defaults = Defaults {
        plan: s.plan.clone(),
        frame_id: "map".to_string(),
        map_topic: cfg.map_topic.clone(),
        start: None,
    };
    let (map_name, path_name, service_name, pose_name, kinds_name) = (
        name(&cfg.map_topic)?,
        name(&cfg.path_topic)?,
        name(&cfg.service)?,
        name(&cfg.initialpose_topic)?,
        name(&cfg.kinds_topic)?,
    );

    let context = Context::with_options(ContextOptions::new().domain_id(cfg.domain_id))
        .map_err(|e| anyhow!("cannot start DDS on domain {} ({e:?})", cfg.domain_id))?;
    let mut node = context
        .new_node(cfg.node.clone(), NodeOptions::new().enable_rosout(false))
        .map_err(|e| anyhow!("cannot create the node ({e:?})"))?;
    let spinner = node
        .spinner()
        .map_err(|e| anyhow!("cannot start the node's spinner ({e:?})"))?;
    std::thread::spawn(move || smol::block_on(spinner.spin()));

    // map_server's QoS: reliable, transient local, keep last 1
    let latched = QosProfile::publisher_default()
        .reliability_reliable(ros2_client::qos::WhenFull::DEFAULT)
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: 1 });
    // rmw's services QoS: reliable, volatile, keep last 10
    let service_qos = QosProfile::publisher_default()
        .reliability_reliable(ros2_client::qos::WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 });
    let dds = |what: &str, e: &dyn std::fmt::Debug| anyhow!("cannot create {what} ({e:?})");

    let map_topic = node
        .create_topic(
            &map_name,
            MessageTypeName::new("nav_msgs", "OccupancyGrid"),
            &latched,
        )
        .map_err(|e| dds("the map topic", &e))?;
    let map_sub = node
        .create_subscription::<OccupancyGrid>(&map_topic, Some(latched.clone()))
        .map_err(|e| dds("the map subscription", &e))?;
    // RViz's "2D Pose Estimate" tool (rviz_default_plugins' InitialPoseTool) publishes
    // with rclcpp::QoS(5): reliable, volatile, keep last 5; only the latest pose counts here
    let pose_qos = QosProfile::publisher_default()
        .reliability_reliable(ros2_client::qos::WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 1 });
    let pose_topic = node
        .create_topic(
            &pose_name,
            MessageTypeName::new("geometry_msgs", "PoseWithCovarianceStamped"),
            &pose_qos,
        )
        .map_err(|e| dds("the initial pose topic", &e))?;
    let pose_sub = node
        .create_subscription::<PoseWithCovarianceStamped>(&pose_topic, Some(pose_qos.clone()))
        .map_err(|e| dds("the initial pose subscription", &e))?;
    let path_topic = node
        .create_topic(
            &path_name,
            MessageTypeName::new("nav_msgs", "Path"),
            &latched,
        )
        .map_err(|e| dds("the path topic", &e))?;
    let path_pub = node
        .create_publisher::<Path>(&path_topic, Some(latched.clone()))
        .map_err(|e| dds("the path publisher", &e))?;
    let kinds_topic = node
        .create_topic(
            &kinds_name,
            MessageTypeName::new("std_msgs", "UInt8MultiArray"),
            &latched,
        )
        .map_err(|e| dds("the kinds topic", &e))?;
    let kinds_pub = node
        .create_publisher::<UInt8MultiArray>(&kinds_topic, Some(latched.clone()))
        .map_err(|e| dds("the kinds publisher", &e))?;
    // the service as rmw_cyclonedds maps it: a request topic rq/NAMERequest and a reply
    // topic rr/NAMEReply, each sample framed by a header. ros2-client's own server
    // (0.11 and 0.12) always adds a related-sample-identity inline QoS to replies, which
    // Cyclone DDS rejects as malformed ("plist quickscan: parameter length 6144 out of
    // bounds"), so the two topics are made on RustDDS directly, without inline QoS.
    let dp = context.domain_participant();
    let svc_qos: QosPolicies = (&service_qos).into();
    let service_dds = format!("{}", service_name)
        .trim_end_matches('/')
        .to_string();
    let req_topic = dp
        .create_topic(
            format!("rq{service_dds}Request"),
            "boustro_msgs::srv::dds_::ComputeCoveragePath_Request_".to_string(),
            &svc_qos,
            TopicKind::NoKey,
        )
        .map_err(|e| dds("the request topic", &e))?;
    let resp_topic = dp
        .create_topic(
            format!("rr{service_dds}Reply"),
            "boustro_msgs::srv::dds_::ComputeCoveragePath_Response_".to_string(),
            &svc_qos,
            TopicKind::NoKey,
        )
        .map_err(|e| dds("the reply topic", &e))?;
    let mut req_reader = dp
        .create_subscriber(&svc_qos)
        .and_then(|s| {
            s.create_datareader_no_key_cdr::<CycloneFramed<ComputeCoveragePathRequest>>(
                &req_topic, None,
            )
        })
        .map_err(|e| dds("the request reader", &e))?;
    let resp_writer = dp
        .create_publisher(&svc_qos)
        .and_then(|p| {
            p.create_datawriter_no_key_cdr::<CycloneFramed<ComputeCoveragePathResponse>>(
                &resp_topic,
                None,
            )
        })
        .map_err(|e| dds("the reply writer", &e))?;
    eprintln!(
        "boustro-ros-node: node {}: map {}, service {}, path {} (+ /kinds), initial pose {}{}",
        cfg.node.fully_qualified_name(),
        cfg.map_topic,
        cfg.service,
        cfg.path_topic,
        cfg.initialpose_topic,
        if s.plan_on_map {
            ", planning on every map"
        } else {
            ""
        }
    );

    let publish = |path: Path, kinds: Vec<u8>| {
        let kinds = UInt8MultiArray {
            layout: MultiArrayLayout {
                dim: vec![MultiArrayDimension {
                    label: "poses".to_string(),
                    size: kinds.len() as u32,
                    stride: kinds.len() as u32,
                }],
                data_offset: 0,
            },
            data: kinds,
        };
        if let Err(e) = kinds_pub.publish(kinds) {
            eprintln!("boustro-ros-node: cannot publish the kinds ({e:?})");
        }
        if let Err(e) = path_pub.publish(path) {
            eprintln!("boustro-ros-node: cannot publish the path ({e:?})");
        }
    };
    let log = |what: &str, resp: &ComputeCoveragePathResponse| {
        if resp.success {
            eprintln!(
                "boustro-ros-node: {what}: {} poses, {:.3} m, planned in {:.1} ms",
                resp.path.poses.len(),
                resp.length,
                resp.planning_time * 1e3
            );
        } else {
            eprintln!("boustro-ros-node: {what}: error: {}", resp.message);
        }
    };

    let mut map: Option<LoadedMap> = None;
    // a request's path, published latched once its reply has been acknowledged (or after
    // LATCH_WAIT): a large reply and the same path latched sent at once over loopback
    // lose most of their datagrams to the peer's receive buffer and take many times
    // longer (docs/ros2.md, "Large paths")
    let mut pending: Option<(Path, Vec<u8>, Instant)> = None;
    let mut served: u64 = 0;
    loop {
        let mut busy = false;
        let mut latest: Option<OccupancyGrid> = None;
        loop {
            match map_sub.take() {
                Ok(Some((m, _))) => latest = Some(m),
                Ok(None) => break,
                Err(e) => {
                    eprintln!("boustro-ros-node: a map that cannot be read ({e:?})");
                    break;
                }
            }
        }
        let mut pose: Option<PoseWithCovarianceStamped> = None;
        loop {
            match pose_sub.take() {
                Ok(Some((p, info))) => {
                    let age = since.check(info.source_timestamp().map(|t| t.to_nanos()));
                    match age.refusal(&format!("an {} sample", cfg.initialpose_topic)) {
                        None => pose = Some(p),
                        Some(why) => {
                            busy = true;
                            eprintln!("boustro-ros-node: {why}")
                        }
                    }
                }
                Ok(None) => break,
                Err(e) => {
                    eprintln!("boustro-ros-node: an initial pose that cannot be read ({e:?})");
                    break;
                }
            }
        }
        if let Some(p) = pose {
            busy = true;
            let s = StartPose {
                x: p.pose.pose.position.x,
                y: p.pose.pose.position.y,
                frame_id: p.header.frame_id.clone(),
                topic: cfg.initialpose_topic.clone(),
            };
            if s.in_frame(&defaults.frame_id) {
                eprintln!(
                    "boustro-ros-node: {}: start {},{} for requests without use_start",
                    s.topic, s.x, s.y
                );
            } else {
                eprintln!(
                    "boustro-ros-node: {}: a pose in frame {:?}, not the map's {:?}: requests without use_start get an error until a pose in the map frame arrives",
                    s.topic, s.frame_id, defaults.frame_id
                );
            }
            defaults.start = Some(s);
        }
        if let Some(m) = latest {
            busy = true;
            let t0 = Instant::now();
            match loaded_map(&m, &th, s.max_cells) {
                Ok(lm) => {
                    if !m.header.frame_id.is_empty() {
                        defaults.frame_id = m.header.frame_id.clone();
                    }
                    eprintln!(
                        "boustro-ros-node: map {} x {} at {} m (read in {:.1} ms)",
                        m.info.width,
                        m.info.height,
                        m.info.resolution,
                        t0.elapsed().as_secs_f64() * 1e3
                    );
                    map = Some(lm);
                    if s.plan_on_map {
                        let resp = respond(
                            map.as_ref(),
                            &ComputeCoveragePathRequest::default(),
                            &defaults,
                        );
                        log("plan on map", &resp);
                        if resp.success {
                            // the latest plan wins over a request's path not yet published
                            pending = None;
                            publish(resp.path, resp.kinds);
                        }
                    }
                }
                Err(e) => eprintln!(
                    "boustro-ros-node: {}: {e} (keeping the previous map)",
                    cfg.map_topic
                ),
            }
        }
        loop {
            match req_reader.take_next_sample() {
                Ok(Some(sample)) => {
                    busy = true;
                    let info = sample.sample_info();
                    let source = info
                        .source_timestamp()
                        .and_then(|t| ros2_client::ROSTime::try_from(t).ok())
                        .map(|t| t.to_nanos());
                    let (writer, seq) =
                        (info.writer_guid(), info.sample_identity().sequence_number);
                    let framed = sample.into_value();
                    if let Some(why) = since.check(source).refusal("a request") {
                        eprintln!(
                            "boustro-ros-node: {why} (writer {writer:?}, sequence number {seq:?})"
                        );
                        let reply = CycloneFramed {
                            header: framed.header,
                            body: ComputeCoveragePathResponse {
                                success: false,
                                message: why,
                                ..ComputeCoveragePathResponse::default()
                            },
                        };
                        if let Err(e) = resp_writer.write(reply, None) {
                            eprintln!("boustro-ros-node: cannot send the response ({e:?})");
                        }
                        continue;
                    }
                    served += 1;
                    let resp = respond(map.as_ref(), &framed.body, &defaults);
                    log(&format!("request {served}"), &resp);
                    if resp.success {
                        pending = Some((resp.path.clone(), resp.kinds.clone(), Instant::now()));
                    }
                    let reply = CycloneFramed {
                        header: framed.header,
                        body: resp,
                    };
                    if let Err(e) = resp_writer.write(reply, None) {
                        eprintln!("boustro-ros-node: cannot send the response ({e:?})");
                    }
                }
                Ok(None) => break,
                Err(e) => {
                    eprintln!("boustro-ros-node: a request that cannot be read ({e:?})");
                    break;
                }
            }
        }
        if let Some((_, _, written)) = &pending {
            // true also when no client's reply reader is matched
            let acked = resp_writer
                .wait_for_acknowledgments(Duration::ZERO)
                .unwrap_or(true);
            if (acked || written.elapsed() >= LATCH_WAIT)
                && let Some((path, kinds, _)) = pending.take()
            {
                busy = true;
                publish(path, kinds);
            }
        }
        if !busy {
            std::thread::sleep(Duration::from_millis(5));
        }
    }
}

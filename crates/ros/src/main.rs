//! `boustro-ros-node`: a ROS 2 node (ros2-client on RustDDS, no ROS installation) that
//! plans coverage paths on the map of a `nav_msgs/OccupancyGrid` topic. See docs/ros2.md.

use anyhow::{Result, anyhow};
use boustro::output::WaypointMode;
use boustro::robot::{LoadedMap, UnknownCells};
use boustro::{Connectivity, Effort};
use boustro_ros::map::{Thresholds, loaded_map};
use boustro_ros::msg::{
    ComputeCoveragePathRequest, ComputeCoveragePathResponse, CycloneFramed, MultiArrayDimension,
    MultiArrayLayout, OccupancyGrid, Path, PoseWithCovarianceStamped, UInt8MultiArray,
};
use boustro_ros::plan::{Defaults, StartPose, respond};
use clap::{Parser, ValueEnum};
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
#[command(name = "boustro-ros-node", version)]
struct Args {
    /// The map topic (transient local, reliable, as Nav2's map_server publishes it).
    #[arg(long, default_value = "/map")]
    map_topic: String,
    /// The path topic (nav_msgs/Path, latched); the kinds of its poses go to
    /// PATH_TOPIC/kinds (std_msgs/UInt8MultiArray: 0 cover, 1 transit).
    #[arg(long, default_value = "/coverage_path")]
    path_topic: String,
    /// The service name.
    #[arg(long, default_value = "/compute_coverage_path")]
    service: String,
    /// The initial pose topic (geometry_msgs/PoseWithCovarianceStamped, as RViz's "2D Pose
    /// Estimate" publishes it): the latest pose, in the map frame, is the start of requests
    /// without use_start and of --plan-on-map plans.
    #[arg(long, default_value = "/initialpose")]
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
    #[arg(long, default_value_t = 0.65)]
    occupied_thresh: f64,
    /// Occupancy (0-1) below which a cell is free.
    #[arg(long, default_value_t = 0.25)]
    free_thresh: f64,
    /// Largest map accepted, in cells.
    #[arg(long, default_value_t = boustro::Grid::DEFAULT_CELL_LIMIT)]
    max_cells: u64,
    /// The node's name.
    #[arg(long, default_value = "boustro_coverage")]
    node_name: String,
    /// The node's namespace.
    #[arg(long, default_value = "/")]
    namespace: String,
    /// The DDS domain (ROS_DOMAIN_ID); default: $ROS_DOMAIN_ID, else 0.
    #[arg(long, env = "ROS_DOMAIN_ID", default_value_t = 0, value_parser = clap::value_parser!(u16).range(0..=232))]
    domain_id: u16,
}

fn parse_effort(text: &str) -> Result<Effort, String> {
    text.parse()
}

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(a) => a,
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
            eprintln!("boustro-ros-node: {}", line.trim_start_matches("error: "));
            return ExitCode::from(2);
        }
    };
    match run(args) {
        Ok(never) => match never {},
        Err(e) => {
            let msg: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            eprintln!("boustro-ros-node: {}", msg.join(": "));
            ExitCode::from(2)
        }
    }
}

/// A ROS name `/a/b` as ros2-client's namespace and base name.
fn name(full: &str) -> Result<Name> {
    let full = full.trim_end_matches('/');
    let (ns, base) = match full.rsplit_once('/') {
        Some(("", b)) => ("/", b),
        Some((ns, b)) => (ns, b),
        None => ("/", full),
    };
    Name::new(ns, base).map_err(|e| anyhow!("{full:?} is not a ROS name ({e:?})"))
}

fn run(args: Args) -> Result<std::convert::Infallible> {
    if boustro::planner(&args.planner).is_none() {
        let known: Vec<_> = boustro::planners().iter().map(|p| p.name()).collect();
        anyhow::bail!(
            "unknown planner {:?} (expected one of: {})",
            args.planner,
            known.join(", ")
        );
    }
    let th = Thresholds {
        occupied: args.occupied_thresh,
        free: args.free_thresh,
        unknown: match args.unknown {
            UnknownArg::Obstacle => UnknownCells::Obstacle,
            UnknownArg::Free => UnknownCells::Free,
        },
    };
    if !(0.0 <= th.free && th.free <= th.occupied && th.occupied <= 1.0) {
        anyhow::bail!(
            "--free-thresh {} and --occupied-thresh {} (expected 0 <= free <= occupied <= 1)",
            th.free,
            th.occupied
        );
    }
    let mut defaults = Defaults {
        tool_size_m: args.tool_size,
        inflate_m: args.inflate,
        planner: args.planner.clone(),
        effort: args.effort,
        connectivity: match args.connectivity {
            Conn::Eight => Connectivity::Eight,
            Conn::Four => Connectivity::Four,
        },
        waypoints: match args.waypoints {
            WaypointsArg::All => WaypointMode::All,
            WaypointsArg::Turns => WaypointMode::Turns,
        },
        frame_id: "map".to_string(),
        map_topic: args.map_topic.clone(),
        start: None,
    };
    let (map_name, path_name, service_name, pose_name) = (
        name(&args.map_topic)?,
        name(&args.path_topic)?,
        name(&args.service)?,
        name(&args.initialpose_topic)?,
    );
    let kinds_name = name(&format!("{}/kinds", args.path_topic.trim_end_matches('/')))?;

    let context = Context::with_options(ContextOptions::new().domain_id(args.domain_id))
        .map_err(|e| anyhow!("cannot start DDS on domain {} ({e:?})", args.domain_id))?;
    let node_name = NodeName::new(&args.namespace, &args.node_name)
        .map_err(|e| anyhow!("--node-name / --namespace: {e:?}"))?;
    let mut node = context
        .new_node(node_name, NodeOptions::new().enable_rosout(false))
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
        "boustro-ros-node: map {}, service {}, path {} (+ /kinds), initial pose {}{}",
        args.map_topic,
        args.service,
        args.path_topic,
        args.initialpose_topic,
        if args.plan_on_map {
            ", planning on every map"
        } else {
            ""
        }
    );

    let publish = |resp: &ComputeCoveragePathResponse| {
        let kinds = UInt8MultiArray {
            layout: MultiArrayLayout {
                dim: vec![MultiArrayDimension {
                    label: "poses".to_string(),
                    size: resp.kinds.len() as u32,
                    stride: resp.kinds.len() as u32,
                }],
                data_offset: 0,
            },
            data: resp.kinds.clone(),
        };
        if let Err(e) = kinds_pub.publish(kinds) {
            eprintln!("boustro-ros-node: cannot publish the kinds ({e:?})");
        }
        if let Err(e) = path_pub.publish(resp.path.clone()) {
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
                Ok(Some((p, _))) => pose = Some(p),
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
                topic: args.initialpose_topic.clone(),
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
            match loaded_map(&m, &th, args.max_cells) {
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
                    if args.plan_on_map {
                        let resp = respond(
                            map.as_ref(),
                            &ComputeCoveragePathRequest::default(),
                            &defaults,
                        );
                        log("plan on map", &resp);
                        if resp.success {
                            publish(&resp);
                        }
                    }
                }
                Err(e) => eprintln!(
                    "boustro-ros-node: {}: {e} (keeping the previous map)",
                    args.map_topic
                ),
            }
        }
        loop {
            match req_reader.take_next_sample() {
                Ok(Some(sample)) => {
                    busy = true;
                    served += 1;
                    let framed = sample.into_value();
                    let resp = respond(map.as_ref(), &framed.body, &defaults);
                    log(&format!("request {served}"), &resp);
                    if resp.success {
                        publish(&resp);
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
        if !busy {
            std::thread::sleep(Duration::from_millis(5));
        }
    }
}

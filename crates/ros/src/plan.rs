//! A `ComputeCoveragePath` request planned on the latest map, by the library calls
//! `boustro plan` makes: zones onto the planned grid, the start and end cells by
//! `boustro_io`'s pose rule, `boustro::plan_with_zones`, and the waypoints of
//! `--ros-path` / `--csv` (`boustro::output::plan_waypoints`).

use crate::map::{MapError, Reduction, prepared};
use crate::msg::{
    ComputeCoveragePathRequest, ComputeCoveragePathResponse, Header, KIND_COVER, KIND_TRANSIT,
    Path, Point, Point32, Polygon, Pose, PoseStamped, Quaternion, Time,
};
use boustro::output::{Waypoint, WaypointKind, WaypointMode, plan_waypoints};
use boustro::robot::zones::{ZoneKind, zone_from_geojson};
use boustro::robot::{LoadedMap, PoseError, Prepared};
use boustro::{Cell, Connectivity, Effort, PlanOptions, Zones};
use std::fmt::Write as _;
use std::time::Instant;

/// What a request plans with where it leaves a field empty: the node's options (or its
/// ROS parameters), shared by [`Defaults`] and [`crate::params::Settings`].
#[derive(Clone, Debug, PartialEq)]
pub struct PlanDefaults {
    /// `--tool-size` / `tool_size`, metres; `None`: one map cell.
    pub tool_size_m: Option<f64>,
    /// `--inflate` / `inflate`, metres; `None`: none.
    pub inflate_m: Option<f64>,
    /// `--planner` / `planner`.
    pub planner: String,
    /// `--effort` / `effort`.
    pub effort: Effort,
    /// `--connectivity` / `connectivity`.
    pub connectivity: Connectivity,
    /// `--waypoints` / `waypoints`.
    pub waypoints: WaypointMode,
    /// `--max-seconds` / `max_seconds`: the time limit on `best`'s search of each
    /// request (`None`: none).
    pub max_seconds: Option<f64>,
}

impl Default for PlanDefaults {
    /// The defaults of the command-line options.
    fn default() -> Self {
        PlanDefaults {
            tool_size_m: None,
            inflate_m: None,
            planner: boustro::DEFAULT_PLANNER.to_string(),
            effort: Effort::Normal,
            connectivity: Connectivity::Eight,
            waypoints: WaypointMode::All,
            max_seconds: None,
        }
    }
}

/// The node's defaults, for the fields a request leaves empty (its command-line options).
#[derive(Clone, Debug, PartialEq)]
pub struct Defaults {
    /// The planning options.
    pub plan: PlanDefaults,
    /// The frame of the paths (`map`).
    pub frame_id: String,
    /// The map topic, naming the map in errors.
    pub map_topic: String,
    /// The start of requests without `use_start`: the latest `/initialpose` (`None`: the
    /// default start, the largest free area's first cell).
    pub start: Option<StartPose>,
}

/// A start taken from a pose message (the latest `/initialpose`), for requests that do not
/// give their own.
#[derive(Clone, Debug, PartialEq)]
pub struct StartPose {
    /// x in the map frame, metres.
    pub x: f64,
    /// y in the map frame, metres.
    pub y: f64,
    /// The frame the message named (`header.frame_id`); empty: the map frame.
    pub frame_id: String,
    /// The topic it came from, naming it in errors.
    pub topic: String,
}

impl StartPose {
    /// Whether the pose is in the map frame `map_frame`: its frame is empty, or the same
    /// name (a leading `/`, as in ROS 1 names, is ignored). There is no TF here, so a pose
    /// in another frame cannot be transformed.
    pub fn in_frame(&self, map_frame: &str) -> bool {
        let f = self.frame_id.trim_start_matches('/');
        f.is_empty() || f == map_frame.trim_start_matches('/')
    }
}

impl Default for Defaults {
    fn default() -> Self {
        Defaults {
            plan: PlanDefaults::default(),
            frame_id: "map".to_string(),
            map_topic: "/map".to_string(),
            start: None,
        }
    }
}

/// Why a request has no plan. Each displays as one line, in the words of `boustro plan`
/// where it has the same error.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RequestError {
    /// No map has arrived yet.
    #[error("no map yet on {0} (expected a nav_msgs/OccupancyGrid published there first)")]
    NoMap(String),
    /// The map cannot be planned on with these options.
    #[error("{place}: {source}")]
    Map {
        /// The map topic.
        place: String,
        /// What is wrong.
        source: MapError,
    },
    /// Any other bad field, with its message.
    #[error("{0}")]
    Bad(String),
}

/// A plan for a request: the path, the kind of each pose and the walk's length.
#[derive(Clone, Debug, PartialEq)]
pub struct Planned {
    /// The walk in the map frame.
    pub path: Path,
    /// One a pose: [`KIND_COVER`] or [`KIND_TRANSIT`].
    pub kinds: Vec<u8>,
    /// The walk's length, metres.
    pub length: f64,
    /// The time limit cut the search short.
    pub time_limit_reached: bool,
}

/// Answer `req` on `map` (`None`: no map yet): a successful response with the path, or
/// one with `success: false` and the error's message. Never panics on any request.
pub fn respond(
    map: Option<&LoadedMap>,
    req: &ComputeCoveragePathRequest,
    d: &Defaults,
) -> ComputeCoveragePathResponse {
    let t0 = Instant::now();
    let result = match map {
        Some(m) => plan_request(m, req, d),
        None => Err(RequestError::NoMap(d.map_topic.clone())),
    };
    let planning_time = t0.elapsed().as_secs_f64();
    match result {
        Ok(p) => ComputeCoveragePathResponse {
            success: true,
            message: match d.plan.max_seconds {
                Some(s) if p.time_limit_reached => {
                    format!("time limit {s} s reached: the search was cut short")
                }
                _ => String::new(),
            },
            path: p.path,
            kinds: p.kinds,
            length: p.length,
            planning_time,
        },
        Err(e) => ComputeCoveragePathResponse {
            success: false,
            message: e.to_string(),
            path: Path {
                header: header(&d.frame_id),
                poses: Vec::new(),
            },
            kinds: Vec::new(),
            length: 0.0,
            planning_time,
        },
    }
}

/// Plan `req` on `map`, as `boustro plan MAP --tool-size .. --start-pose .. --end-pose ..
/// --region .. --keepout .. --planner .. --effort .. --waypoints ..` plans on the map file
/// the OccupancyGrid was published from.
pub fn plan_request(
    map: &LoadedMap,
    req: &ComputeCoveragePathRequest,
    d: &Defaults,
) -> Result<Planned, RequestError> {
    let place = d.map_topic.clone();
    let planner = if req.planner.is_empty() {
        d.plan.planner.clone()
    } else {
        req.planner.clone()
    };
    if boustro::planner(&planner).is_none() {
        let known: Vec<_> = boustro::planners().iter().map(|p| p.name()).collect();
        return Err(RequestError::Bad(format!(
            "unknown planner {planner:?} (expected one of: {})",
            known.join(", ")
        )));
    }
    let effort = if req.effort.is_empty() {
        d.plan.effort
    } else {
        req.effort
            .parse()
            .map_err(|e: String| RequestError::Bad(format!("effort: {e}")))?
    };
    let waypoints = match req.waypoints.as_str() {
        "" => d.plan.waypoints,
        "all" => WaypointMode::All,
        "turns" => WaypointMode::Turns,
        w => {
            return Err(RequestError::Bad(format!(
                "waypoints {w:?} (expected all or turns)"
            )));
        }
    };
    let tool_size_m = if req.tool_size == 0.0 {
        d.plan.tool_size_m
    } else {
        Some(req.tool_size)
    };
    let reduction = Reduction {
        tool_size_m,
        inflate_m: d.plan.inflate_m,
        partial_cells: None,
    };
    let p = prepared(map.clone(), &reduction).map_err(|source| RequestError::Map {
        place: place.clone(),
        source,
    })?;
    let zones = zones(&p, req, &place)?;
    let grid = p.grid();
    let allowed = if zones.is_empty() {
        grid.clone()
    } else {
        zones.passable(grid)
    };
    let start = if req.use_start {
        pose_cell(&p, &zones, req.start, "start", &place)?
    } else if let Some(s) = &d.start {
        if !s.in_frame(&d.frame_id) {
            return Err(RequestError::Bad(format!(
                "{}: the latest pose is in frame {:?}, not the map's frame {:?} (expected a pose in the map frame or with an empty frame_id: the node has no TF; or give the request's own start with use_start)",
                s.topic, s.frame_id, d.frame_id
            )));
        }
        let at = Point {
            x: s.x,
            y: s.y,
            z: 0.0,
        };
        pose_cell(
            &p,
            &zones,
            at,
            &format!("start (the latest {})", s.topic),
            &place,
        )?
    } else {
        boustro::robot::start_in_largest_area(&allowed).ok_or_else(|| {
            RequestError::Bad(format!(
                "{place}: the planned grid has no free cell (expected at least one free cell to cover)"
            ))
        })?
    };
    let end = if req.use_end {
        Some(pose_cell(&p, &zones, req.end, "end", &place)?)
    } else {
        None
    };
    let opts = PlanOptions {
        connectivity: d.plan.connectivity,
        effort,
        end,
        max_seconds: d.plan.max_seconds,
        ..PlanOptions::default()
    };
    let plan = boustro::plan_with_zones(grid, start, &planner, &opts, &zones)
        .map_err(|e| RequestError::Bad(format!("{place}: {e}")))?;
    let meta = p.meta().ok_or_else(|| {
        RequestError::Bad(format!(
            "{place}: the planned grid has no map frame (expected an OccupancyGrid with a resolution)"
        ))
    })?;
    let wps = plan_waypoints(grid, &plan, &meta, waypoints);
    let length = plan.length() * meta.resolution_m;
    let (path, kinds) = to_path(&wps, &d.frame_id);
    Ok(Planned {
        path,
        kinds,
        length,
        time_limit_reached: plan.timings.time_limit_reached,
    })
}

/// The waypoints as a `nav_msgs/Path` stamped now in `frame_id`, and their kinds.
pub fn to_path(wps: &[Waypoint], frame_id: &str) -> (Path, Vec<u8>) {
    let header = header(frame_id);
    let poses = wps
        .iter()
        .map(|w| {
            let [x, y, z, qw] = w.quaternion();
            PoseStamped {
                header: header.clone(),
                pose: Pose {
                    position: Point {
                        x: w.x,
                        y: w.y,
                        z: 0.0,
                    },
                    orientation: Quaternion { x, y, z, w: qw },
                },
            }
        })
        .collect();
    let kinds = wps
        .iter()
        .map(|w| match w.kind {
            WaypointKind::Cover => KIND_COVER,
            WaypointKind::Transit => KIND_TRANSIT,
        })
        .collect();
    (Path { header, poses }, kinds)
}

fn header(frame_id: &str) -> Header {
    Header {
        stamp: Time::now(),
        frame_id: frame_id.to_string(),
    }
}

/// The planned cell for a request's position, by the library's pose rule, outside the
/// keep-out; errors as `boustro plan`'s for `--start-pose` / `--end-pose`.
fn pose_cell(
    p: &Prepared,
    zones: &Zones,
    at: Point,
    field: &str,
    place: &str,
) -> Result<Cell, RequestError> {
    let rules = zones.rules(None);
    p.pose_cell(|i| rules.allows(i), at.x, at.y)
        .map_err(|e| match e {
            PoseError::NoFrame => RequestError::Bad(format!(
                "{place}: {field} needs map coordinates, but the map has no resolution"
            )),
            e => RequestError::Bad(format!("{place}: {field} {e}")),
        })
}

/// The request's polygons as a GeoJSON Polygon in map-frame metres (each ring closed),
/// the form `--region` and `--keepout` read.
pub fn polygon_geojson(polygons: &[&Polygon]) -> String {
    let mut s = String::from(r#"{"type": "MultiPolygon", "coordinates": ["#);
    for (k, poly) in polygons.iter().enumerate() {
        if k > 0 {
            s.push_str(", ");
        }
        s.push_str("[[");
        let mut pts: Vec<Point32> = poly.points.clone();
        if let (Some(first), Some(last)) = (pts.first().copied(), pts.last().copied())
            && (first.x, first.y) != (last.x, last.y)
        {
            pts.push(first);
        }
        for (i, q) in pts.iter().enumerate() {
            if i > 0 {
                s.push_str(", ");
            }
            // the float32 as the shortest decimal of the same float64
            let _ = write!(s, "[{}, {}]", f64::from(q.x), f64::from(q.y));
        }
        s.push_str("]]");
    }
    s.push_str("]}");
    s
}

/// The request's region and keep-out polygons on the planned grid of `p`, as
/// `boustro plan --region R.geojson --keepout K.geojson` reads them.
fn zones(
    p: &Prepared,
    req: &ComputeCoveragePathRequest,
    place: &str,
) -> Result<Zones, RequestError> {
    let Some(meta) = p.fine.meta else {
        return Ok(Zones::default());
    };
    let (rows, cols) = (p.fine.grid.rows(), p.fine.grid.cols());
    let read =
        |polys: &[&Polygon], kind: ZoneKind, what: &str| -> Result<Vec<bool>, RequestError> {
            let text = polygon_geojson(polys);
            let fine =
                zone_from_geojson(&text, std::path::Path::new(what), kind, rows, cols, &meta)
                    .map_err(|e| RequestError::Bad(format!("{place}: {e}")))?;
            let planned = match &p.reduced {
                Some(r) => fine.on_planned(kind, r),
                None => fine,
            };
            Ok(planned.as_slice().to_vec())
        };
    let region = if req.region.points.is_empty() {
        None
    } else {
        let r = read(&[&req.region], ZoneKind::Region, "region")?;
        let grid = p.grid();
        if !(0..grid.len()).any(|i| r.get(i) == Some(&true) && grid.is_free_index(i)) {
            return Err(RequestError::Bad(format!(
                "{place}: the region holds no free planned cell (expected a region over free space, at least one tool footprint wide)"
            )));
        }
        Some(r)
    };
    let keepout = if req.keepout.is_empty() {
        None
    } else {
        let polys: Vec<&Polygon> = req.keepout.iter().collect();
        Some(read(&polys, ZoneKind::Keepout, "keepout")?)
    };
    Ok(Zones {
        region,
        keepout,
        stay_inside: req.stay_inside && !req.region.points.is_empty(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{Thresholds, loaded_map};
    use crate::msg::OccupancyGrid;

    /// A 6 x 4 free map at 1 m a cell, its origin at (0, 0).
    fn free_map() -> LoadedMap {
        let mut m = OccupancyGrid::default();
        (m.info.width, m.info.height, m.info.resolution) = (6, 4, 1.0);
        m.data = vec![0; 24];
        loaded_map(&m, &Thresholds::default(), 1000).unwrap()
    }

    fn first_xy(r: &ComputeCoveragePathResponse) -> (f64, f64) {
        let p = r.path.poses[0].pose.position;
        (p.x, p.y)
    }

    fn at(x: f64, y: f64, frame: &str) -> Option<StartPose> {
        Some(StartPose {
            x,
            y,
            frame_id: frame.to_string(),
            topic: "/initialpose".to_string(),
        })
    }

    #[test]
    fn the_latest_initial_pose_starts_requests_without_a_start() {
        let map = free_map();
        let req = ComputeCoveragePathRequest::default();
        let plain = respond(Some(&map), &req, &Defaults::default());
        assert!(plain.success, "{}", plain.message);
        assert_ne!(
            first_xy(&plain),
            (4.5, 1.5),
            "the default start is elsewhere"
        );
        for frame in ["map", "", "/map"] {
            let d = Defaults {
                start: at(4.2, 1.7, frame),
                ..Defaults::default()
            };
            let r = respond(Some(&map), &req, &d);
            assert!(r.success, "{frame:?}: {}", r.message);
            assert_eq!(
                first_xy(&r),
                (4.5, 1.5),
                "{frame:?}: the cell holding the pose"
            );
            // the same start as a request field
            let own = ComputeCoveragePathRequest {
                use_start: true,
                start: Point {
                    x: 4.2,
                    y: 1.7,
                    z: 0.0,
                },
                ..Default::default()
            };
            let poses = |r: &ComputeCoveragePathResponse| -> Vec<Pose> {
                r.path.poses.iter().map(|p| p.pose).collect()
            };
            let mine = respond(Some(&map), &own, &Defaults::default());
            assert_eq!(poses(&mine), poses(&r));
            assert_eq!(mine.kinds, r.kinds);
        }
    }

    /// `max_seconds`: a limit reached at once still plans every cell and says so in the
    /// reply's message; without one the message is empty.
    #[test]
    fn a_time_limit_reached_is_said_in_the_message() {
        // 24 x 24 at 1 m, pillars every 3 cells: a map the search improves on
        let mut m = OccupancyGrid::default();
        (m.info.width, m.info.height, m.info.resolution) = (24, 24, 1.0);
        m.data = (0..24 * 24)
            .map(|i| {
                if (i / 24) % 3 == 1 && (i % 24) % 3 == 1 {
                    100
                } else {
                    0
                }
            })
            .collect();
        let map = loaded_map(&m, &Thresholds::default(), 10_000).unwrap();
        let req = ComputeCoveragePathRequest::default();
        let plain = respond(Some(&map), &req, &Defaults::default());
        assert!(
            plain.success && plain.message.is_empty(),
            "{}",
            plain.message
        );
        let mut d = Defaults::default();
        d.plan.max_seconds = Some(1e-9);
        let cut = respond(Some(&map), &req, &d);
        assert!(cut.success, "{}", cut.message);
        assert_eq!(
            cut.message,
            "time limit 0.000000001 s reached: the search was cut short"
        );
        // every cell covered as in the plan without a limit
        let covers =
            |r: &ComputeCoveragePathResponse| r.kinds.iter().filter(|&&k| k == KIND_COVER).count();
        assert_eq!(covers(&cut), covers(&plain));
    }

    #[test]
    fn a_request_start_wins_over_the_initial_pose() {
        let map = free_map();
        let d = Defaults {
            start: at(4.2, 1.7, "map"),
            ..Defaults::default()
        };
        let req = ComputeCoveragePathRequest {
            use_start: true,
            start: Point {
                x: 1.1,
                y: 2.9,
                z: 0.0,
            },
            ..Default::default()
        };
        let r = respond(Some(&map), &req, &d);
        assert!(r.success, "{}", r.message);
        assert_eq!(first_xy(&r), (1.5, 2.5));
    }

    #[test]
    fn an_initial_pose_in_another_frame_or_off_the_map_is_an_error_result() {
        let map = free_map();
        let req = ComputeCoveragePathRequest::default();
        let d = Defaults {
            start: at(4.2, 1.7, "odom"),
            ..Defaults::default()
        };
        let r = respond(Some(&map), &req, &d);
        assert!(!r.success);
        assert!(r.path.poses.is_empty());
        assert!(
            r.message.starts_with(
                r#"/initialpose: the latest pose is in frame "odom", not the map's frame "map" (expected a pose in the map frame"#
            ),
            "{}",
            r.message
        );
        let d = Defaults {
            start: at(-60.0, 1.0, "map"),
            ..Defaults::default()
        };
        let r = respond(Some(&map), &req, &d);
        assert!(!r.success);
        assert!(
            r.message
                .starts_with("/map: start (the latest /initialpose) -60,1 is off the map"),
            "{}",
            r.message
        );
    }
}

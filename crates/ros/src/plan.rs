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

/// The node's defaults, for the fields a request leaves empty (its command-line options).
#[derive(Clone, Debug, PartialEq)]
pub struct Defaults {
    /// `--tool-size`, metres; `None`: one map cell.
    pub tool_size_m: Option<f64>,
    /// `--inflate`, metres.
    pub inflate_m: Option<f64>,
    /// `--planner`.
    pub planner: String,
    /// `--effort`.
    pub effort: Effort,
    /// `--connectivity`.
    pub connectivity: Connectivity,
    /// `--waypoints`.
    pub waypoints: WaypointMode,
    /// The frame of the paths (`map`).
    pub frame_id: String,
    /// The map topic, naming the map in errors.
    pub map_topic: String,
}

impl Default for Defaults {
    fn default() -> Self {
        Defaults {
            tool_size_m: None,
            inflate_m: None,
            planner: boustro::DEFAULT_PLANNER.to_string(),
            effort: Effort::Normal,
            connectivity: Connectivity::Eight,
            waypoints: WaypointMode::All,
            frame_id: "map".to_string(),
            map_topic: "/map".to_string(),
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
            message: String::new(),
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
        d.planner.clone()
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
        d.effort
    } else {
        req.effort
            .parse()
            .map_err(|e: String| RequestError::Bad(format!("effort: {e}")))?
    };
    let waypoints = match req.waypoints.as_str() {
        "" => d.waypoints,
        "all" => WaypointMode::All,
        "turns" => WaypointMode::Turns,
        w => {
            return Err(RequestError::Bad(format!(
                "waypoints {w:?} (expected all or turns)"
            )));
        }
    };
    let tool_size_m = if req.tool_size == 0.0 {
        d.tool_size_m
    } else {
        Some(req.tool_size)
    };
    let reduction = Reduction {
        tool_size_m,
        inflate_m: d.inflate_m,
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
        connectivity: d.connectivity,
        effort,
        end,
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

//! The ROS 2 messages the node speaks, as serde structs whose field order is the order of
//! the `.msg` definitions (the CDR encoding is the fields in order, so the order is the
//! wire format): `builtin_interfaces/Time`, `std_msgs/Header`, `geometry_msgs/Point`,
//! `Point32`, `Quaternion`, `Pose`, `PoseStamped`, `Polygon`, `nav_msgs/MapMetaData`,
//! `OccupancyGrid`, `Path`, `std_msgs/UInt8MultiArray`, and the node's own service
//! `boustro_msgs/srv/ComputeCoveragePath` (`srv/ComputeCoveragePath.srv`).

use ros2_client::Message;
use serde::{Deserialize, Serialize};

/// `builtin_interfaces/Time`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Time {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds within the second.
    pub nanosec: u32,
}

impl Time {
    /// The time now (system clock); zero if the clock is before 1970.
    pub fn now() -> Time {
        let d = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap_or_default();
        Time {
            sec: i32::try_from(d.as_secs()).unwrap_or(i32::MAX),
            nanosec: d.subsec_nanos(),
        }
    }
}

/// `std_msgs/Header`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// When the data was taken.
    pub stamp: Time,
    /// The coordinate frame (`map`).
    pub frame_id: String,
}

/// `geometry_msgs/Point`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
    /// z, metres.
    pub z: f64,
}

/// `geometry_msgs/Point32` (single precision, as in `geometry_msgs/Polygon`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point32 {
    /// x, metres.
    pub x: f32,
    /// y, metres.
    pub y: f32,
    /// z, metres.
    pub z: f32,
}

/// `geometry_msgs/Quaternion`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

impl Quaternion {
    /// The rotation about z of this quaternion (its yaw), radians.
    pub fn yaw(&self) -> f64 {
        let siny = 2.0 * (self.w * self.z + self.x * self.y);
        let cosy = 1.0 - 2.0 * (self.y * self.y + self.z * self.z);
        siny.atan2(cosy)
    }
}

/// `geometry_msgs/Pose`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position, metres.
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}

/// `geometry_msgs/PoseStamped`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Frame and time.
    pub header: Header,
    /// The pose.
    pub pose: Pose,
}

/// `geometry_msgs/Polygon`: a closed ring given by its corners (the last corner joins the
/// first; a ring given closed is accepted too).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Polygon {
    /// The corners, map frame, metres (z ignored).
    pub points: Vec<Point32>,
}

/// `nav_msgs/MapMetaData`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MapMetaData {
    /// When the map was loaded.
    pub map_load_time: Time,
    /// Metres per cell.
    pub resolution: f32,
    /// Cells per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// The pose of cell (0, 0)'s lower-left corner in the map frame.
    pub origin: Pose,
}

/// `nav_msgs/OccupancyGrid`: row-major from the origin (the first row is the bottom row,
/// at the origin's y), occupancy 0-100 or -1 for unknown.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct OccupancyGrid {
    /// Frame and time.
    pub header: Header,
    /// Size, resolution and origin.
    pub info: MapMetaData,
    /// Occupancy per cell.
    pub data: Vec<i8>,
}

impl Message for OccupancyGrid {}

/// `nav_msgs/Path`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Path {
    /// Frame and time.
    pub header: Header,
    /// The poses in order.
    pub poses: Vec<PoseStamped>,
}

impl Message for Path {}

/// `std_msgs/MultiArrayDimension`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MultiArrayDimension {
    /// The dimension's name.
    pub label: String,
    /// Its size.
    pub size: u32,
    /// Its stride.
    pub stride: u32,
}

/// `std_msgs/MultiArrayLayout`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MultiArrayLayout {
    /// The dimensions.
    pub dim: Vec<MultiArrayDimension>,
    /// Padding elements at the front of `data`.
    pub data_offset: u32,
}

/// `std_msgs/UInt8MultiArray`: here the kinds of the poses of `/coverage_path`, one a
/// pose ([`KIND_COVER`], [`KIND_TRANSIT`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct UInt8MultiArray {
    /// One dimension, `poses`.
    pub layout: MultiArrayLayout,
    /// The values.
    pub data: Vec<u8>,
}

impl Message for UInt8MultiArray {}

/// A pose whose way there covers (cleans, mows) a cell for the first time.
pub const KIND_COVER: u8 = 0;
/// A pose reached by travel only (over covered cells, or outside the region).
pub const KIND_TRANSIT: u8 = 1;

/// The request of `boustro_msgs/srv/ComputeCoveragePath` (see
/// `srv/ComputeCoveragePath.srv`). Empty or zero fields take the node's defaults.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ComputeCoveragePathRequest {
    /// Start at `start` (else the default start: the largest free area's first cell).
    pub use_start: bool,
    /// The start position, map frame, metres (z ignored).
    pub start: Point,
    /// End at `end` (a dock).
    pub use_end: bool,
    /// The end position, map frame, metres (z ignored).
    pub end: Point,
    /// Cover only inside this polygon; no points: every reachable free cell.
    pub region: Polygon,
    /// Never enter these polygons, not even in transit.
    pub keepout: Vec<Polygon>,
    /// With a region: transit stays inside it too.
    pub stay_inside: bool,
    /// The tool's width in metres; 0: the node's `--tool-size`.
    pub tool_size: f64,
    /// The planner (`best`, `paper`, ...); empty: the node's `--planner`.
    pub planner: String,
    /// `fast`, `normal` or `thorough`; empty: the node's `--effort`.
    pub effort: String,
    /// `all` or `turns`; empty: the node's `--waypoints`.
    pub waypoints: String,
}

impl Message for ComputeCoveragePathRequest {}

/// The response of `boustro_msgs/srv/ComputeCoveragePath`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ComputeCoveragePathResponse {
    /// True when `path` holds a plan.
    pub success: bool,
    /// Empty on success, else the error, in the words of `boustro plan`.
    pub message: String,
    /// The walk in the map frame.
    pub path: Path,
    /// One a pose of `path`: [`KIND_COVER`] or [`KIND_TRANSIT`].
    pub kinds: Vec<u8>,
    /// The walk's length, metres.
    pub length: f64,
    /// Time spent planning (the map's preparation, zones and the planner), seconds.
    pub planning_time: f64,
}

impl Message for ComputeCoveragePathResponse {}

/// The header rmw_cyclonedds puts before a service request's fields, and echoes before
/// the response's: the client's (half) GUID and the request's sequence number.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct CycloneHeader {
    /// Identifies the client (rmw_cyclonedds: the low half of its writer's GUID).
    pub client_guid: u64,
    /// The client's number of the request.
    pub sequence_number: i64,
}

/// A request or response as rmw_cyclonedds frames it on its `rq/` and `rr/` topics: the
/// header, then the message's own fields (the header is 16 bytes, so the fields keep
/// their CDR alignment).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CycloneFramed<T> {
    /// The header.
    pub header: CycloneHeader,
    /// The request or response.
    pub body: T,
}

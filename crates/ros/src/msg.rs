//! The ROS 2 messages the node speaks, as serde structs whose field order is the order of
//! the `.msg` definitions (the CDR encoding is the fields in order, so the order is the
//! wire format): `builtin_interfaces/Time`, `std_msgs/Header`, `geometry_msgs/Point`,
//! `Point32`, `Quaternion`, `Pose`, `PoseStamped`, `PoseWithCovariance`,
//! `PoseWithCovarianceStamped` (`/initialpose`), `Polygon`, `nav_msgs/MapMetaData`,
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

/// The row-major 6 x 6 covariance of `geometry_msgs/PoseWithCovariance` (x, y, z, and
/// the rotations about x, y and z): a fixed-size array, so on the wire its 36 float64
/// values without a length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Covariance(pub [f64; 36]);

impl Default for Covariance {
    fn default() -> Self {
        Covariance([0.0; 36])
    }
}

impl Serialize for Covariance {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        let mut t = s.serialize_tuple(36)?;
        for v in &self.0 {
            t.serialize_element(v)?;
        }
        t.end()
    }
}

impl<'de> Deserialize<'de> for Covariance {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Values;
        impl<'de> serde::de::Visitor<'de> for Values {
            type Value = Covariance;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("36 float64 values")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Covariance, A::Error> {
                let mut c = [0.0; 36];
                for (i, v) in c.iter_mut().enumerate() {
                    *v = seq
                        .next_element()?
                        .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                Ok(Covariance(c))
            }
        }
        d.deserialize_tuple(36, Values)
    }
}

/// `geometry_msgs/PoseWithCovariance`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// The pose.
    pub pose: Pose,
    /// Its uncertainty (ignored by the node).
    pub covariance: Covariance,
}

/// `geometry_msgs/PoseWithCovarianceStamped`: what RViz's *2D Pose Estimate* tool
/// publishes on `/initialpose`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseWithCovarianceStamped {
    /// Frame and time.
    pub header: Header,
    /// The pose and its covariance.
    pub pose: PoseWithCovariance,
}

impl Message for PoseWithCovarianceStamped {}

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

#[cfg(test)]
mod tests {
    use super::*;
    use byteorder::LittleEndian;
    use rustdds::cdr_encoding::{from_bytes, to_vec};

    fn read<T: for<'de> Deserialize<'de>>(b: &[u8]) -> Result<T, rustdds::cdr_encoding::Error> {
        let (v, used) = from_bytes::<T, LittleEndian>(b)?;
        assert_eq!(used, b.len(), "every byte read");
        Ok(v)
    }

    /// The little-endian CDR of a `PoseWithCovarianceStamped`, laid out by hand from the
    /// `.msg` definitions: Header (int32, uint32, string with its length and NUL), Pose
    /// (7 float64, 8-aligned), then the 36 float64 of the covariance without a length.
    #[test]
    fn pose_with_covariance_stamped_reads_the_ros_layout() {
        let mut b = Vec::new();
        b.extend(7i32.to_le_bytes());
        b.extend(9u32.to_le_bytes());
        b.extend(4u32.to_le_bytes());
        b.extend(b"map\0");
        for v in [1.5f64, -2.25, 0.0, 0.0, 0.0, 0.5, 0.75] {
            b.extend(v.to_le_bytes());
        }
        for i in 0..36 {
            b.extend((i as f64 * 0.5).to_le_bytes());
        }
        assert_eq!(b.len(), 16 + 7 * 8 + 36 * 8);
        let m: PoseWithCovarianceStamped = read(&b).unwrap();
        assert_eq!(m.header.stamp, Time { sec: 7, nanosec: 9 });
        assert_eq!(m.header.frame_id, "map");
        assert_eq!(m.pose.pose.position.x, 1.5);
        assert_eq!(m.pose.pose.position.y, -2.25);
        assert_eq!(m.pose.pose.orientation.w, 0.75);
        assert_eq!(m.pose.covariance.0[0], 0.0);
        assert_eq!(m.pose.covariance.0[35], 17.5);
        assert_eq!(
            to_vec::<_, LittleEndian>(&m).unwrap(),
            b,
            "and back to the same bytes"
        );
        // too few covariance values: an error, not a panic
        assert!(from_bytes::<PoseWithCovarianceStamped, LittleEndian>(&b[..b.len() - 8]).is_err());
    }
}

"""The node against an independent DDS peer: Eclipse Cyclone DDS (Python binding), with
the ROS 2 message layouts checked against rosbags' Jazzy definitions and CDR.

What it does (run by crates/ros/ci.sh; `--soak N` and `--big` add the load checks):
1. Checks the CDR bytes of the peer's message types against rosbags' serializer
   (OccupancyGrid, Path, PoseWithCovarianceStamped, and the node's service types from
   srv/ComputeCoveragePath.srv).
2. Starts `boustro-ros-node --plan-on-map --tool-size 0.3`, publishes a shared ROS map as
   nav_msgs/OccupancyGrid on rt/map (transient local, reliable; converted from its PGM as
   Nav2's map_server does in trinary mode), and receives the latched Path on
   rt/coverage_path and its kinds: they must equal `boustro plan MAP --tool-size 0.3
   --csv` waypoint for waypoint.
3. Publishes an /initialpose (as RViz's "2D Pose Estimate" does): a request without a
   start, and the --plan-on-map plan of the map published again, equal `boustro plan
   --start-pose X,Y`.
4. Calls the service with a start, an end, a region and a keep-out polygon and another
   planner: the same comparison against the CLI with --start-pose, --end-pose,
   --region and --keepout GeoJSON files.
5. A bad request (start off the map), an /initialpose in another frame: success false
   and the CLI's message; a good request after them is still served.
6. (--soak N) N more requests in a row, good and bad mixed, the node's memory watched
   (--soak-pause S: S seconds between them).
7. A restart: a new node started while this client is alive must not act on the requests
   and /initialpose samples still in the client's writer histories (written before it
   started): they get errors, nothing from them is published.
8. A second node started as launch_ros starts one (`--ros-args -r __node:=...
   -r __ns:=/r1 --params-file FILE -r /map:=...`): its latched path equals the CLI's
   for the parameters of the file.
"""

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import array, float32, float64, int8, int32, int64, sequence, uint8, uint32, uint64
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic


# --- the ROS 2 messages, as rmw_cyclonedds names and lays them out -------------------
@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time = field(default_factory=Time)
    frame_id: str = ""


@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
class Point32(IdlStruct, typename="geometry_msgs::msg::dds_::Point32_"):
    x: float32 = 0.0
    y: float32 = 0.0
    z: float32 = 0.0


@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0
    w: float64 = 1.0


@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point = field(default_factory=Point)
    orientation: Quaternion = field(default_factory=Quaternion)


@dataclass
class PoseStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header = field(default_factory=Header)
    pose: Pose = field(default_factory=Pose)


@dataclass
class PoseWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovariance_"):
    pose: Pose = field(default_factory=Pose)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class PoseWithCovarianceStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovarianceStamped_"):
    header: Header = field(default_factory=Header)
    pose: PoseWithCovariance = field(default_factory=PoseWithCovariance)


@dataclass
class Polygon(IdlStruct, typename="geometry_msgs::msg::dds_::Polygon_"):
    points: sequence[Point32] = field(default_factory=list)


@dataclass
class MapMetaData(IdlStruct, typename="nav_msgs::msg::dds_::MapMetaData_"):
    map_load_time: Time = field(default_factory=Time)
    resolution: float32 = 0.0
    width: uint32 = 0
    height: uint32 = 0
    origin: Pose = field(default_factory=Pose)


@dataclass
class OccupancyGrid(IdlStruct, typename="nav_msgs::msg::dds_::OccupancyGrid_"):
    header: Header = field(default_factory=Header)
    info: MapMetaData = field(default_factory=MapMetaData)
    data: sequence[int8] = field(default_factory=list)


@dataclass
class Path(IdlStruct, typename="nav_msgs::msg::dds_::Path_"):
    header: Header = field(default_factory=Header)
    poses: sequence[PoseStamped] = field(default_factory=list)


@dataclass
class MultiArrayDimension(IdlStruct, typename="std_msgs::msg::dds_::MultiArrayDimension_"):
    label: str = ""
    size: uint32 = 0
    stride: uint32 = 0


@dataclass
class MultiArrayLayout(IdlStruct, typename="std_msgs::msg::dds_::MultiArrayLayout_"):
    dim: sequence[MultiArrayDimension] = field(default_factory=list)
    data_offset: uint32 = 0


@dataclass
class UInt8MultiArray(IdlStruct, typename="std_msgs::msg::dds_::UInt8MultiArray_"):
    layout: MultiArrayLayout = field(default_factory=MultiArrayLayout)
    data: sequence[uint8] = field(default_factory=list)


# the service as rmw_cyclonedds frames it: a request header (client guid half, sequence
# number) before the request's fields, echoed before the response's
@dataclass
class Request(IdlStruct, typename="boustro_msgs::srv::dds_::ComputeCoveragePath_Request_"):
    guid: uint64 = 0
    seq: int64 = 0
    use_start: bool = False
    start: Point = field(default_factory=Point)
    use_end: bool = False
    end: Point = field(default_factory=Point)
    region: Polygon = field(default_factory=Polygon)
    keepout: sequence[Polygon] = field(default_factory=list)
    stay_inside: bool = False
    tool_size: float64 = 0.0
    planner: str = ""
    effort: str = ""
    waypoints: str = ""


@dataclass
class Response(IdlStruct, typename="boustro_msgs::srv::dds_::ComputeCoveragePath_Response_"):
    guid: uint64 = 0
    seq: int64 = 0
    success: bool = False
    message: str = ""
    path: Path = field(default_factory=Path)
    kinds: sequence[uint8] = field(default_factory=list)
    length: float64 = 0.0
    planning_time: float64 = 0.0


HERE = os.path.dirname(os.path.abspath(__file__))
SRV = os.path.join(HERE, "..", "srv", "ComputeCoveragePath.srv")
FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        FAILURES.append(what)


# --- 1. the layouts against rosbags' ROS 2 definitions -------------------------------
def typestore():
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    ts = get_typestore(Stores.ROS2_JAZZY)
    text = open(SRV).read()
    req, resp = text.split("\n---\n")
    strip = lambda t: "\n".join(l.split("#")[0].rstrip() for l in t.splitlines() if l.split("#")[0].strip())
    types = {}
    types.update(get_types_from_msg(strip(req), "boustro_msgs/msg/ComputeCoveragePathRequest"))
    types.update(get_types_from_msg(strip(resp), "boustro_msgs/msg/ComputeCoveragePathResponse"))
    ts.register(types)
    return ts


def check_layouts(ts):
    import numpy as np

    T = ts.types
    t = T["builtin_interfaces/msg/Time"](sec=7, nanosec=9)
    h = T["std_msgs/msg/Header"](stamp=t, frame_id="map")
    pose = T["geometry_msgs/msg/Pose"](
        position=T["geometry_msgs/msg/Point"](x=1.5, y=-2.25, z=0.0),
        orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.5, w=0.75),
    )
    info = T["nav_msgs/msg/MapMetaData"](map_load_time=t, resolution=0.05, width=3, height=2, origin=pose)
    data = [0, 100, -1, 0, 0, 37]
    grid = T["nav_msgs/msg/OccupancyGrid"](header=h, info=info, data=np.array(data, dtype=np.int8))
    ours = OccupancyGrid(
        header=Header(stamp=Time(7, 9), frame_id="map"),
        info=MapMetaData(Time(7, 9), 0.05, 3, 2, Pose(Point(1.5, -2.25, 0.0), Quaternion(0.0, 0.0, 0.5, 0.75))),
        data=data,
    )
    ref = bytes(ts.serialize_cdr(grid, "nav_msgs/msg/OccupancyGrid"))
    check(ours.serialize() == ref, f"nav_msgs/OccupancyGrid CDR equals rosbags' ({len(ref)} bytes)")
    ps = T["geometry_msgs/msg/PoseStamped"](header=h, pose=pose)
    path = T["nav_msgs/msg/Path"](header=h, poses=[ps, ps])
    ours_ps = PoseStamped(Header(Time(7, 9), "map"), Pose(Point(1.5, -2.25, 0.0), Quaternion(0.0, 0.0, 0.5, 0.75)))
    ref = bytes(ts.serialize_cdr(path, "nav_msgs/msg/Path"))
    check(Path(Header(Time(7, 9), "map"), [ours_ps, ours_ps]).serialize() == ref, f"nav_msgs/Path CDR equals rosbags' ({len(ref)} bytes)")
    # /initialpose as RViz's "2D Pose Estimate" fills it (its covariance diagonal)
    cov = [0.0] * 36
    cov[0], cov[7], cov[35] = 0.25, 0.25, (math.pi / 12) ** 2
    pwc = T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.array(cov, dtype=np.float64))
    ref = bytes(ts.serialize_cdr(T["geometry_msgs/msg/PoseWithCovarianceStamped"](header=h, pose=pwc),
                                 "geometry_msgs/msg/PoseWithCovarianceStamped"))
    ours = PoseWithCovarianceStamped(Header(Time(7, 9), "map"),
                                     PoseWithCovariance(Pose(Point(1.5, -2.25, 0.0), Quaternion(0.0, 0.0, 0.5, 0.75)), cov))
    check(ours.serialize() == ref, f"geometry_msgs/PoseWithCovarianceStamped CDR equals rosbags' ({len(ref)} bytes)")
    # the service: our peer's types with the request header cut off, against the .srv
    p32 = T["geometry_msgs/msg/Point32"]
    poly = T["geometry_msgs/msg/Polygon"](points=[p32(x=0.5, y=1.0, z=0.0), p32(x=2.0, y=1.0, z=0.0), p32(x=2.0, y=3.0, z=0.0)])
    pt = T["geometry_msgs/msg/Point"](x=1.0, y=2.0, z=0.0)
    req = T["boustro_msgs/msg/ComputeCoveragePathRequest"](
        use_start=True, start=pt, use_end=False, end=pt, region=poly, keepout=[poly], stay_inside=True,
        tool_size=0.3, planner="best", effort="fast", waypoints="turns",
    )
    ref = bytes(ts.serialize_cdr(req, "boustro_msgs/msg/ComputeCoveragePathRequest"))
    ourpoly = Polygon([Point32(0.5, 1.0, 0.0), Point32(2.0, 1.0, 0.0), Point32(2.0, 3.0, 0.0)])
    ours = Request(0, 0, True, Point(1.0, 2.0, 0.0), False, Point(1.0, 2.0, 0.0), ourpoly, [ourpoly], True, 0.3, "best", "fast", "turns").serialize()
    # the 16-byte header is 8-aligned, so the fields after it keep their alignment
    check(ours[:4] + ours[20:] == ref, "ComputeCoveragePath request CDR (after the rmw_cyclonedds header) equals rosbags' for the .srv")
    resp = T["boustro_msgs/msg/ComputeCoveragePathResponse"](
        success=True, message="", path=path, kinds=np.array([0, 1], dtype=np.uint8), length=2.5, planning_time=0.125
    )
    ref = bytes(ts.serialize_cdr(resp, "boustro_msgs/msg/ComputeCoveragePathResponse"))
    ours = Response(0, 0, True, "", Path(Header(Time(7, 9), "map"), [ours_ps, ours_ps]), [0, 1], 2.5, 0.125).serialize()
    check(ours[:4] + ours[20:] == ref, "ComputeCoveragePath response CDR (after the header) equals rosbags' for the .srv")


# --- the map, as Nav2's map_server publishes it ---------------------------------------
def read_pgm(path):
    raw = open(path, "rb").read()
    tokens, pos = [], 0
    while len(tokens) < 4:
        m = re.compile(rb"\s*(#[^\n]*\n\s*)*(\S+)").match(raw, pos)
        tokens.append(m.group(2))
        pos = m.end()
    magic, w, h, maxv = tokens[0], int(tokens[1]), int(tokens[2]), int(tokens[3])
    if magic == b"P5":
        pix = raw[pos + 1 : pos + 1 + w * h]
    else:
        pix = bytes(int(v) for v in raw[pos:].split()[: w * h])
    assert maxv == 255, "only 8-bit PGM maps"
    return w, h, pix


def read_map_yaml(path):
    d = {}
    for line in open(path):
        line = line.split("#")[0].strip()
        if ":" in line:
            k, v = line.split(":", 1)
            d[k.strip()] = v.strip()
    origin = [float(v) for v in d["origin"].strip("[]").split(",")]
    return {
        "image": os.path.join(os.path.dirname(path), d["image"]),
        "resolution": float(d["resolution"]),
        "origin": origin,
        "negate": int(d.get("negate", "0")),
        "occupied_thresh": float(d["occupied_thresh"]),
        "free_thresh": float(d["free_thresh"]),
        "mode": d.get("mode", "trinary"),
    }


def occupancy_grid(yaml_path):
    """map_server's trinary conversion: p = (255 - v) / 255 (v / 255 when negated),
    100 if p > occupied_thresh, 0 if p < free_thresh, else -1; rows from the bottom."""
    m = read_map_yaml(yaml_path)
    assert m["mode"] == "trinary", "only trinary maps"
    w, h, pix = read_pgm(m["image"])
    lut = []
    for v in range(256):
        p = v / 255.0 if m["negate"] else (255 - v) / 255.0
        lut.append(100 if p > m["occupied_thresh"] else 0 if p < m["free_thresh"] else -1)
    data = []
    for row in range(h - 1, -1, -1):
        data.extend(lut[v] for v in pix[row * w : (row + 1) * w])
    ox, oy, yaw = m["origin"]
    q = Quaternion(0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
    return OccupancyGrid(
        header=Header(Time(0, 0), "map"),
        info=MapMetaData(Time(0, 0), m["resolution"], w, h, Pose(Point(ox, oy, 0.0), q)),
        data=data,
    )


# --- the CLI's plan -------------------------------------------------------------------
def cli_plan(cli, yaml_path, args, tmp):
    out = os.path.join(tmp, "cli.csv")
    if os.path.exists(out):
        os.remove(out)
    t0 = time.time()
    r = subprocess.run([cli, "plan", yaml_path, "--csv", out] + args, capture_output=True, text=True)
    dt = time.time() - t0
    if r.returncode != 0:
        return None, r.stderr.strip(), dt
    rows = [l.split(",") for l in open(out).read().splitlines()[1:]]
    return [(float(x), float(y), float(yaw), kind) for x, y, yaw, kind in rows], "", dt


def path_rows(path, kinds):
    rows = []
    for ps, k in zip(path.poses, kinds):
        q = ps.pose.orientation
        yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        rows.append((ps.pose.position.x, ps.pose.position.y, yaw, "cover" if k == 0 else "transit"))
    return rows


def same_walk(a, b):
    if a is None or b is None or len(a) != len(b):
        return False, f"{None if a is None else len(a)} vs {None if b is None else len(b)} waypoints"
    for i, (p, q) in enumerate(zip(a, b)):
        if ("%.6f" % p[0], "%.6f" % p[1], p[3]) != ("%.6f" % q[0], "%.6f" % q[1], q[3]):
            return False, f"waypoint {i}: {p} vs {q}"
        dyaw = abs((p[2] - q[2] + math.pi) % (2 * math.pi) - math.pi)
        if dyaw > 2e-9:
            return False, f"waypoint {i} yaw: {p[2]} vs {q[2]}"
    return True, f"{len(a)} waypoints"


class Peer:
    def __init__(self):
        self.dp = DomainParticipant(int(os.environ.get("ROS_DOMAIN_ID", "0")))
        latched = Qos(Policy.Reliability.Reliable(max_blocking_time=10**9), Policy.Durability.TransientLocal, Policy.History.KeepLast(1))
        svc = Qos(Policy.Reliability.Reliable(max_blocking_time=10**9), Policy.Durability.Volatile, Policy.History.KeepLast(10))
        # RViz's "2D Pose Estimate" (rviz_default_plugins' InitialPoseTool): rclcpp::QoS(5)
        rviz = Qos(Policy.Reliability.Reliable(max_blocking_time=10**9), Policy.Durability.Volatile, Policy.History.KeepLast(5))
        self.map_w = DataWriter(self.dp, Topic(self.dp, "rt/map", OccupancyGrid, qos=latched), qos=latched)
        self.pose_w = DataWriter(self.dp, Topic(self.dp, "rt/initialpose", PoseWithCovarianceStamped, qos=rviz), qos=rviz)
        self.path_r = DataReader(self.dp, Topic(self.dp, "rt/coverage_path", Path, qos=latched), qos=latched)
        self.kinds_r = DataReader(self.dp, Topic(self.dp, "rt/coverage_path/kinds", UInt8MultiArray, qos=latched), qos=latched)
        self.req_w = DataWriter(self.dp, Topic(self.dp, "rq/compute_coverage_pathRequest", Request, qos=svc), qos=svc)
        self.resp_r = DataReader(self.dp, Topic(self.dp, "rr/compute_coverage_pathReply", Response, qos=svc), qos=svc)
        self.seq = 0

    def wait_matched(self, timeout=20):
        t0 = time.time()
        while time.time() - t0 < timeout:
            if (self.req_w.get_matched_subscriptions() and self.resp_r.get_matched_publications()
                    and self.map_w.get_matched_subscriptions() and self.pose_w.get_matched_subscriptions()):
                return time.time() - t0
            time.sleep(0.05)
        return None

    def drain_paths(self):
        self.path_r.take(100)
        self.kinds_r.take(100)

    def latest_path(self, timeout):
        t0 = time.time()
        path = kinds = None
        while time.time() - t0 < timeout:
            for s in self.path_r.take(10):
                path = s
            for s in self.kinds_r.take(10):
                kinds = s
            if path is not None and kinds is not None and len(kinds.data) == len(path.poses):
                return path, list(kinds.data)
            time.sleep(0.02)
        return path, (list(kinds.data) if kinds else None)

    def call(self, req, timeout=120):
        self.seq += 1
        req.guid, req.seq = 0x1122334455667788, self.seq
        self.req_w.write(req)
        t0 = time.time()
        while time.time() - t0 < timeout:
            for r in self.resp_r.take(10):
                if r.seq == self.seq:
                    return r
            time.sleep(0.002)
        return None


def wait_log(log_path, text, count, timeout=20):
    """Wait until the node's log holds `text` at least `count` times."""
    t0 = time.time()
    while time.time() - t0 < timeout:
        if open(log_path).read().count(text) >= count:
            return True
        time.sleep(0.02)
    return False


def initial_pose(x, y, frame):
    cov = [0.0] * 36
    cov[0], cov[7], cov[35] = 0.25, 0.25, (math.pi / 12) ** 2
    # a yaw of 30 degrees, which the start ignores (as --start-pose X,Y has none)
    q = Quaternion(0.0, 0.0, math.sin(math.pi / 12), math.cos(math.pi / 12))
    return PoseWithCovarianceStamped(Header(Time(0, 0), frame), PoseWithCovariance(Pose(Point(x, y, 0.0), q), cov))


def rss_kib(pid):
    for line in open(f"/proc/{pid}/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    return 0


def geojson_file(tmp, name, polys):
    p = os.path.join(tmp, name)
    coords = [[[[pt.x, pt.y] for pt in poly.points + poly.points[:1]]] for poly in polys]
    # float32 values as the node reads them: the same float64
    json.dump({"type": "MultiPolygon", "coordinates": coords}, open(p, "w"))
    return p


def f32(v):
    import struct

    return struct.unpack("f", struct.pack("f", v))[0]


def restart(args, tmp, peer, want):
    """A node started while this client is alive: the peer's request writer (reliable,
    volatile, keep last 10) still holds the last requests, and its /initialpose writer
    (keep last 5, as RViz) the last poses. The new node must not act on any of them: the
    latched rt/coverage_path is its --plan-on-map plan from the default start (not an old
    request's plan, nor a plan from an old pose); old requests, if they reach it, get
    success false and are not published; a request written after it started is served."""
    peer.drain_paths()
    old = {}
    for r in peer.resp_r.take(100):
        old[r.seq] = r
    last_seq = peer.seq
    log_path = os.path.join(tmp, "node3.log")
    log = open(log_path, "w")
    node = subprocess.Popen([args.node, "--plan-on-map", "--tool-size", "0.3"], stderr=log, stdout=log)
    try:
        dt = peer.wait_matched()
        check(dt is not None, f"restart: a new node on the same names matched the live client ({dt and round(dt, 2)} s)")
        # the map arrives (transient local), the plan on it is published; give old samples
        # time to arrive: the node logs each one it refuses
        check(wait_log(log_path, "plan on map:", 1, 30), "restart: the new node planned on the latched map")
        time.sleep(3.0)
        paths, kinds = [], []
        for x in peer.path_r.take(100):
            paths.append(x)
        for x in peer.kinds_r.take(100):
            kinds.append(x)
        replies = list(peer.resp_r.take(100))
        text = open(log_path).read()
        stale_req = text.count("boustro-ros-node: a request written")
        check(len(paths) >= 1 and all(same_walk(path_rows(p, k.data), want)[0] for p, k in zip(paths, kinds)) and len(paths) == len(kinds),
              f"restart: every path the new node published ({len(paths)}) is its plan on the map from the default start, "
              f"not an old request's or an old /initialpose's (`boustro plan --tool-size 0.3`, {len(want)} waypoints)")
        check(all(not r.success and r.seq <= last_seq for r in replies),
              f"restart: the {len(replies)} replies to requests written before the node started are errors "
              f"({sorted(r.seq for r in replies)}; {stale_req} refused in the log)")
        check(stale_req >= 1 and "request 1:" not in text.split("boustro-ros-node: a request written")[0],
              f"restart: the node received the client's old requests and refused them ({stale_req}), planning none")
        check("/initialpose: start" not in text and "an /initialpose sample written" in text, "restart: the old /initialpose samples reached the node and were not taken as the start")
        r = peer.call(Request(tool_size=0.3))
        ok, why = same_walk(path_rows(r.path, r.kinds) if r is not None and r.success else None, want)
        check(ok, f"restart: a request written after the node started is served (from the default start: {why})")
        p, k = peer.latest_path(10)
        check(p is not None and len(p.poses) == len(want), "restart: and its path is published latched")
    finally:
        node.terminate()
        node.wait(10)
        log.close()
        print("node 3 log (first lines):")
        print("".join(l for l in open(log_path).readlines() if "a request written" not in l)[-3000:], end="")


def params_args(args, tmp, peer, grid, want, pose, want_pose):
    """`boustro-ros-node --tool-size 0.5 --ros-args -r __node:=coverage_b -r __ns:=/r1
    --params-file P -r /map:=/r1/robot_map -r /compute_coverage_path:=plan
    -r /initialpose:=initialpose --`, P as launch_ros writes a parameters dict (PyYAML's
    block style, keys sorted): tool_size 0.3 and plan_on_map from the file win over
    --tool-size 0.5, and the relative names are in the namespace /r1."""
    p = os.path.join(tmp, "launch_params_test")
    with open(p, "w") as f:
        f.write("/**:\n  ros__parameters:\n    path_topic: coverage_path\n    plan_on_map: true\n    tool_size: 0.3\n")
    log_path = os.path.join(tmp, "node2.log")
    with open(log_path, "w") as log:
        node = subprocess.Popen([args.node, "--tool-size", "0.5", "--ros-args", "-r", "__node:=coverage_b", "-r", "__ns:=/r1",
                                 "--params-file", p, "-r", "/map:=/r1/robot_map", "-r", "/compute_coverage_path:=plan",
                                 "-r", "/initialpose:=initialpose", "--"], stderr=log, stdout=log)
    try:
        latched = Qos(Policy.Reliability.Reliable(max_blocking_time=10**9), Policy.Durability.TransientLocal, Policy.History.KeepLast(1))
        svc = Qos(Policy.Reliability.Reliable(max_blocking_time=10**9), Policy.Durability.Volatile, Policy.History.KeepLast(10))
        rviz = Qos(Policy.Reliability.Reliable(max_blocking_time=10**9), Policy.Durability.Volatile, Policy.History.KeepLast(5))
        dp = peer.dp
        map_w = DataWriter(dp, Topic(dp, "rt/r1/robot_map", OccupancyGrid, qos=latched), qos=latched)
        path_r = DataReader(dp, Topic(dp, "rt/r1/coverage_path", Path, qos=latched), qos=latched)
        kinds_r = DataReader(dp, Topic(dp, "rt/r1/coverage_path/kinds", UInt8MultiArray, qos=latched), qos=latched)
        pose_w = DataWriter(dp, Topic(dp, "rt/r1/initialpose", PoseWithCovarianceStamped, qos=rviz), qos=rviz)
        req_w = DataWriter(dp, Topic(dp, "rq/r1/planRequest", Request, qos=svc), qos=svc)
        resp_r = DataReader(dp, Topic(dp, "rr/r1/planReply", Response, qos=svc), qos=svc)
        t0 = time.time()
        ends = [map_w.get_matched_subscriptions, path_r.get_matched_publications, pose_w.get_matched_subscriptions,
                req_w.get_matched_subscriptions, resp_r.get_matched_publications]
        while time.time() - t0 < 20 and not all(f() for f in ends):
            time.sleep(0.05)
        check(all(f() for f in ends), f"--ros-args: the node matched on the remapped rt/r1/robot_map, rt/r1/initialpose, rq/r1/planRequest and rr/r1/planReply ({time.time() - t0:.2f} s)")
        map_w.write(grid)
        path = kinds = None
        t0 = time.time()
        while time.time() - t0 < 60 and not (path is not None and kinds is not None and len(kinds.data) == len(path.poses)):
            for x in path_r.take(10):
                path = x
            for x in kinds_r.take(10):
                kinds = x
            time.sleep(0.02)
        got = path_rows(path, list(kinds.data)) if path is not None and kinds is not None else None
        ok, why = same_walk(got, want)
        check(ok, f"--ros-args --params-file (tool_size 0.3, plan_on_map, path_topic coverage_path under -r __ns:=/r1) and -r /map:=/r1/robot_map: the latched rt/r1/coverage_path equals `boustro plan --tool-size 0.3` ({why})")
        pose_w.write(initial_pose(pose[0], pose[1], "map"))
        check(wait_log(log_path, "/r1/initialpose: start", 1), "--ros-args: the node took the pose on the remapped rt/r1/initialpose")
        req_w.write(Request(guid=7, seq=1))
        r = None
        t0 = time.time()
        while r is None and time.time() - t0 < 60:
            for x in resp_r.take(10):
                if x.seq == 1:
                    r = x
            time.sleep(0.002)
        ok, why = same_walk(path_rows(r.path, r.kinds) if r is not None and r.success else None, want_pose)
        check(ok, f"--ros-args: an empty request on the remapped service /r1/plan (the file's tool_size, the pose's start) equals `boustro plan --tool-size 0.3 --start-pose={pose[0]},{pose[1]}` ({why})")
        text = open(log_path).read()
        check(f"note: parameter tool_size (params file {p} (/**)) overrides --tool-size" in text,
              "--ros-args: the params file's tool_size overrides --tool-size 0.5, and the node says so")
        check("node /r1/coverage_b: map /r1/robot_map, service /r1/plan, path /r1/coverage_path (+ /kinds), initial pose /r1/initialpose" in text,
              "--ros-args: -r __node and -r __ns name the node /r1/coverage_b, its names resolved and remapped")
    finally:
        node.terminate()
        node.wait(10)
        print("node 2 log (last lines):")
        print("".join(open(log_path).readlines()[-4:]), end="")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--node", required=True)
    ap.add_argument("--cli", required=True)
    ap.add_argument("--map", required=True, help="a ROS map YAML (trinary)")
    ap.add_argument("--soak", type=int, default=0, help="this many more requests, good and bad mixed, memory watched")
    ap.add_argument("--soak-pause", type=float, default=0.0, help="seconds between the soak's requests (default none)")
    args = ap.parse_args()
    ts = typestore()
    check_layouts(ts)

    tmp = tempfile.mkdtemp(prefix="boustro-ros-peer-")
    log_path = os.path.join(tmp, "node.log")
    log = open(log_path, "w")
    node = subprocess.Popen([args.node, "--plan-on-map", "--tool-size", "0.3"], stderr=log, stdout=log)
    try:
        peer = Peer()
        dt = peer.wait_matched()
        check(dt is not None, f"discovery: Cyclone DDS and the node matched on rt/map, rt/initialpose and the service topics ({dt and round(dt, 2)} s)")
        if dt is None:
            return
        grid = occupancy_grid(args.map)
        t0 = time.time()
        peer.map_w.write(grid)
        path, kinds = peer.latest_path(120)
        t_on_map = time.time() - t0
        want, err, t_cli = cli_plan(args.cli, args.map, ["--tool-size", "0.3"], tmp)
        got = path_rows(path, kinds) if path is not None and kinds is not None else None
        ok, why = same_walk(got, want)
        check(ok, f"--plan-on-map: the latched rt/coverage_path equals `boustro plan --tool-size 0.3` ({why}; map {grid.info.width} x {grid.info.height}; node {t_on_map:.2f} s from publish, CLI {t_cli:.2f} s)")
        check(path is not None and path.header.frame_id == "map", "the path is in frame map")

        # /initialpose: the start of requests without one, and of --plan-on-map plans after it
        # off a cell centre, and where the soak's 0.5 m tool fits too, in its largest free
        # area (the soak's requests without a start start there)
        half = len(cli_plan(args.cli, args.map, ["--tool-size", "0.5"], tmp)[0])
        for k in range(len(want) // 4, len(want), 3):
            ix, iy = round(want[k][0] + 0.021, 3), round(want[k][1] - 0.013, 3)
            at_half = cli_plan(args.cli, args.map, ["--tool-size", "0.5", f"--start-pose={ix},{iy}"], tmp)[0]
            if at_half and len(at_half) >= half:
                break
        peer.pose_w.write(initial_pose(ix, iy, "map"))
        got_pose = wait_log(log_path, "/initialpose: start", 1)
        check(got_pose, "/initialpose: the node took the pose Cyclone published (reliable, volatile, keep last 5, as RViz)")
        want_ip, err_ip, _ = cli_plan(args.cli, args.map, ["--tool-size", "0.3", f"--start-pose={ix},{iy}"], tmp)
        r = peer.call(Request(tool_size=0.3))
        ok, why = same_walk(path_rows(r.path, r.kinds) if r is not None and r.success else None, want_ip)
        check(ok, f"/initialpose: a request without a start equals `boustro plan --tool-size 0.3 --start-pose={ix},{iy}` ({why}) {err_ip}")
        check(want_ip is not None and want_ip[0][:2] != want[0][:2], "/initialpose: that start is not the default start")
        peer.drain_paths()
        peer.map_w.write(grid)
        path, kinds = peer.latest_path(60)
        ok, why = same_walk(path_rows(path, kinds) if path is not None and kinds is not None else None, want_ip)
        check(ok, f"/initialpose: --plan-on-map on a map published after the pose starts there too ({why})")

        # 3. a request with zones and poses (its own start wins over /initialpose)
        m = read_map_yaml(args.map)
        ox, oy = m["origin"][0], m["origin"][1]
        region = Polygon([Point32(f32(ox + 6.0), f32(oy + 6.0), 0.0), Point32(f32(ox + 14.0), f32(oy + 6.0), 0.0),
                          Point32(f32(ox + 14.0), f32(oy + 14.0), 0.0), Point32(f32(ox + 6.0), f32(oy + 14.0), 0.0)])
        keep = Polygon([Point32(f32(ox + 9.0), f32(oy + 9.0), 0.0), Point32(f32(ox + 11.0), f32(oy + 9.0), 0.0),
                        Point32(f32(ox + 10.0), f32(oy + 11.0), 0.0)])
        # a start and end inside the free space: the cell centres of the default plan
        sx, sy = want[len(want) // 3][0], want[len(want) // 3][1]
        ex, ey = want[len(want) // 2][0], want[len(want) // 2][1]
        req = Request(use_start=True, start=Point(sx, sy, 0.0), use_end=True, end=Point(ex, ey, 0.0),
                      region=region, keepout=[keep], tool_size=0.3, planner="paper", waypoints="turns")
        t0 = time.time()
        r = peer.call(req)
        t_call = time.time() - t0
        cli_args = ["--tool-size", "0.3", f"--start-pose={sx},{sy}", f"--end-pose={ex},{ey}",
                    "--region", geojson_file(tmp, "region.geojson", [region]),
                    "--keepout", geojson_file(tmp, "keepout.geojson", [keep]),
                    "--planner", "paper", "--waypoints", "turns"]
        want2, err2, t_cli2 = cli_plan(args.cli, args.map, cli_args, tmp)
        check(r is not None and r.success, f"service: a request with start, end, region, keep-out and planner paper succeeds ({r and r.message})")
        if r is not None and r.success:
            ok, why = same_walk(path_rows(r.path, r.kinds), want2)
            check(ok, f"service: the response equals `boustro plan {' '.join(a if not a.startswith('/') else os.path.basename(a) for a in cli_args)}` ({why}; call {t_call:.2f} s, CLI {t_cli2:.2f} s) {err2}")
            p2, k2 = peer.latest_path(10)
            check(p2 is not None and len(p2.poses) == len(r.path.poses), "service: the response is published latched on rt/coverage_path too")

        # 4. a bad request, then a good one
        bad = Request(use_start=True, start=Point(ox - 50.0, oy - 50.0, 0.0), tool_size=0.3)
        r = peer.call(bad)
        _, cli_err, _ = cli_plan(args.cli, args.map, ["--tool-size", "0.3", f"--start-pose={ox - 50.0},{oy - 50.0}"], tmp)
        tail = cli_err.split("--start-pose ", 1)[-1]
        check(r is not None and not r.success and r.message.endswith(tail),
              f"service: a start off the map gets an error, in the CLI's words: {r and r.message!r} (CLI: {cli_err!r})")
        # an /initialpose in another frame: an error result (no TF here); an empty frame is the map's
        peer.pose_w.write(initial_pose(ix, iy, "odom"))
        check(wait_log(log_path, '/initialpose: a pose in frame "odom"', 1), "/initialpose: the node took a pose in frame odom")
        r = peer.call(Request(tool_size=0.3))
        check(r is not None and not r.success and 'frame "odom", not the map\'s frame "map"' in r.message,
              f"/initialpose: a request without a start after a pose in frame odom gets an error: {r and r.message!r}")
        peer.pose_w.write(initial_pose(ix, iy, ""))
        check(wait_log(log_path, "/initialpose: start", 2), "/initialpose: the node took a pose with an empty frame_id")
        r = peer.call(Request(tool_size=0.3))
        ok, why = same_walk(path_rows(r.path, r.kinds) if r is not None and r.success else None, want_ip)
        check(ok, f"/initialpose: with an empty frame_id (the map frame) the plan starts there again ({why})")
        r = peer.call(Request(planner="nonesuch"))
        check(r is not None and not r.success and "unknown planner" in r.message, f"service: an unknown planner gets an error: {r and r.message!r}")
        r = peer.call(Request(tool_size=0.3, effort="fast"))
        check(r is not None and r.success and len(r.path.poses) > 0, "service: the node still serves after bad requests")
        check(node.poll() is None, "the node is still running")

        if args.soak:
            rss0 = rss_kib(node.pid)
            samples, t0, fails = [], time.time(), 0
            for i in range(args.soak):
                if i % 3 == 2:
                    q = Request(use_start=True, start=Point(ox - 50.0, oy - 50.0, 0.0))
                elif i % 3 == 1:
                    q = Request(tool_size=0.3, effort="fast", planner="boustrophedon" if i % 2 else "")
                else:
                    q = Request(tool_size=0.5, effort="fast", waypoints="turns")
                r = peer.call(q)
                if r is None or r.success != (i % 3 != 2):
                    fails += 1
                if i % max(1, args.soak // 20) == 0:
                    samples.append(rss_kib(node.pid))
                if args.soak_pause:
                    time.sleep(args.soak_pause)
            rss1 = rss_kib(node.pid)
            mid = samples[len(samples) // 2]
            check(fails == 0 and rss1 - mid < 16 * 1024,
                  f"soak: {args.soak} requests (a third bad) in {time.time() - t0:.1f} s, {fails} wrong; RSS {rss0} KiB before, {mid} KiB halfway, {rss1} KiB after (samples {samples})")

        # 7. ROS 2 arguments as launch_ros passes them: a params file (launch_ros writes a
        # Node's parameters dict to one, keyed /**), the node's name and namespace, a remap
        node.terminate()
        node.wait(10)
        # a pose and a request while no node runs: in the writers' histories (keep last 5
        # and 10) when the next node starts, as a crashed node's last ones would be
        peer.pose_w.write(initial_pose(ix, iy, "map"))
        peer.seq += 1
        peer.req_w.write(Request(guid=0x1122334455667788, seq=peer.seq, tool_size=0.5, waypoints="turns"))
        restart(args, tmp, peer, want)
        params_args(args, tmp, peer, grid, want, (ix, iy), want_ip)
    finally:
        if node.poll() is None:
            node.terminate()
            node.wait(10)
        log.close()
        print("node log (last lines):")
        with open(os.path.join(tmp, "node.log")) as f:
            print("".join(f.readlines()[-6:]), end="")
        # the scratch folder (logs, the CLI's CSVs, params files) goes with the run
        shutil.rmtree(tmp, ignore_errors=True)
    n = sum(1 for _ in FAILURES)
    print(f"peer: {n} failed" if n else "peer: all checks passed")


if __name__ == "__main__":
    main()
    sys.exit(1 if FAILURES else 0)

"""Timing of the node against the CLI on a large generated map (not run in CI):
a W x W ROS map of rooms (walls every 100 cells, doors, pillars) is written to a temporary
folder, published as nav_msgs/OccupancyGrid, and one service request is timed from send
to the Path received, against `boustro plan MAP ...` on the same map and options (wall
time, the binary's own reading and writing included). Both paths are compared too.

    python crates/ros/tests/bench.py --node target/release/boustro-ros-node \\
        --cli target/release/boustro --size 2000 --effort fast [--cyclone-rcvbuf 4MB]

It also times cyclonedds' Python deserialisation of the reply's bytes alone, so that the
transfer is the rest (tests/transfer.py times the same reply from Cyclone to Cyclone).
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer  # noqa: E402


def write_map(tmp, w):
    pix = bytearray([254]) * (w * w)
    for r in range(w):
        for c in range(w):
            wall = r in (0, w - 1) or c in (0, w - 1) or (r % 100 == 0 and (c % 100) not in range(40, 60)) \
                or (c % 100 == 0 and (r % 100) not in range(45, 55))
            pillar = (r % 50) in range(24, 27) and (c % 50) in range(24, 27)
            if wall or pillar:
                pix[r * w + c] = 0
    with open(os.path.join(tmp, "big.pgm"), "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (w, w) + bytes(pix))
    y = os.path.join(tmp, "big.yaml")
    with open(y, "w") as f:
        f.write("image: big.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n")
    return y


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--node", required=True)
    ap.add_argument("--cli", required=True)
    ap.add_argument("--size", type=int, default=2000)
    ap.add_argument("--effort", default="fast")
    ap.add_argument("--waypoints", default="turns")
    ap.add_argument("--tool-size", type=float, default=0.0, help="metres; 0: one map cell")
    ap.add_argument("--cyclone-rcvbuf", default="", help="Cyclone's SocketReceiveBufferSize min (e.g. 4MB; default: Cyclone's, the kernel's rmem_default)")
    args = ap.parse_args()
    if args.cyclone_rcvbuf:
        # read when the peer's DomainParticipant is made; the kernel caps it at net.core.rmem_max
        os.environ["CYCLONEDDS_URI"] = (
            f'<CycloneDDS><Domain><Internal><SocketReceiveBufferSize min="{args.cyclone_rcvbuf}"/></Internal></Domain></CycloneDDS>'
        )
    tmp = tempfile.mkdtemp(prefix="boustro-ros-bench-")
    yaml_path = write_map(tmp, args.size)
    log = open(os.path.join(tmp, "node.log"), "w")
    node = subprocess.Popen([args.node], stderr=log, stdout=log)
    try:
        p = peer.Peer()
        assert p.wait_matched() is not None, "no discovery"
        t0 = time.time()
        grid = peer.occupancy_grid(yaml_path)
        t1 = time.time()
        p.map_w.write(grid)
        t2 = time.time()
        print(f"map {args.size} x {args.size}: converted in Python {t1 - t0:.1f} s, written by Cyclone in {t2 - t1:.1f} s")
        # wait for the node to have it (a request before it would get "no map yet")
        while True:
            r = p.call(peer.Request(effort="fast", waypoints="turns", tool_size=1.0))
            if r is not None and r.success:
                break
            time.sleep(0.2)
        req = peer.Request(effort=args.effort, waypoints=args.waypoints, tool_size=args.tool_size)
        time.sleep(0.5)
        p.drain_paths()
        t0 = time.time()
        r = p.call(req, timeout=600)
        t_node = time.time() - t0
        # the same path latched on rt/coverage_path (sent once the reply is acknowledged)
        latched, _ = p.latest_path(600)
        t_latched = time.time() - t0
        print(f"latched rt/coverage_path received {t_latched:.3f} s after the request "
              f"({len(latched.poses) if latched else None} poses)")
        # the peer's own decoding: cyclonedds' Python deserialisation of the same bytes,
        # which take() did once inside t_node
        t0 = time.time()
        raw = r.serialize()
        t_ser = time.time() - t0
        t0 = time.time()
        peer.Response.deserialize(raw)
        t_de = time.time() - t0
        print(f"reply: {len(raw)} bytes of CDR; cyclonedds Python deserialize {t_de:.2f} s (serialize {t_ser:.2f} s)")
        cli_args = ["--effort", args.effort, "--waypoints", args.waypoints]
        if args.tool_size:
            cli_args += ["--tool-size", str(args.tool_size)]
        want, err, t_cli = peer.cli_plan(args.cli, yaml_path, cli_args, tmp)
        ok, why = peer.same_walk(peer.path_rows(r.path, r.kinds), want)
        print(f"node: request to Path received {t_node:.3f} s (planning_time {r.planning_time:.3f} s in the node), {len(r.path.poses)} poses")
        print(f"CLI:  boustro plan {' '.join(cli_args)}: {t_cli:.3f} s wall")
        print(f"node / CLI = {t_node / t_cli:.3f}; same walk: {ok} ({why})")
    finally:
        node.terminate()
        node.wait(10)
        log.close()
        with open(os.path.join(tmp, "node.log")) as f:
            print("".join(f.readlines()[-3:]), end="")
        # the scratch folder (the generated map, the logs, the CLI's CSV) goes with the run
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()

"""How long a large service reply takes from Cyclone DDS to Cyclone DDS (two processes on
loopback, no RustDDS), for comparison with bench.py's node-to-Cyclone time (not run in
CI): a Response with N poses, as the node's reply to a large plan, is written by a child
process and taken by this one; the time to write it, to receive it (take() includes
cyclonedds' Python deserialisation) and to deserialise the same bytes alone.

    python crates/ros/tests/transfer.py --poses 213722
"""

import argparse
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer  # noqa: E402
from peer import DataReader, DataWriter, DomainParticipant, Policy, Qos, Topic  # noqa: E402

TOPIC = "rr/boustro_transfer_testReply"


def qos():
    return Qos(Policy.Reliability.Reliable(max_blocking_time=10**10), Policy.Durability.Volatile, Policy.History.KeepLast(10))


def response(n):
    h = peer.Header(peer.Time(1, 2), "map")
    q = peer.Quaternion(0.0, 0.0, 0.70710678, 0.70710678)
    poses = [peer.PoseStamped(h, peer.Pose(peer.Point(i * 0.05, 1.0, 0.0), q)) for i in range(n)]
    return peer.Response(guid=1, seq=1, success=True, path=peer.Path(h, poses), kinds=[0] * n, length=1.0)


def child(n):
    dp = DomainParticipant(int(os.environ.get("ROS_DOMAIN_ID", "0")))
    w = DataWriter(dp, Topic(dp, TOPIC, peer.Response, qos=qos()), qos=qos())
    r = response(n)
    while not w.get_matched_subscriptions():
        time.sleep(0.01)
    time.sleep(0.5)
    t0 = time.time()
    w.write(r)
    print(f"{t0} {time.time() - t0}", flush=True)
    time.sleep(120)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--poses", type=int, default=213722)
    ap.add_argument("--child", action="store_true")
    args = ap.parse_args()
    if args.child:
        return child(args.poses)
    dp = DomainParticipant(int(os.environ.get("ROS_DOMAIN_ID", "0")))
    rd = DataReader(dp, Topic(dp, TOPIC, peer.Response, qos=qos()), qos=qos())
    c = subprocess.Popen([sys.executable, __file__, "--child", "--poses", str(args.poses)], stdout=subprocess.PIPE, text=True)
    try:
        got = None
        while got is None:
            for x in rd.take(1):
                got = x
            time.sleep(0.002)
        t_got = time.time()
        t_write, d_write = (float(v) for v in c.stdout.readline().split())
        raw = got.serialize()
        t0 = time.time()
        peer.Response.deserialize(raw)
        t_de = time.time() - t0
        print(f"{len(got.path.poses)} poses, {len(raw)} bytes of CDR: Cyclone -> Cyclone {t_got - t_write:.2f} s from write to "
              f"taken (write() returned after {d_write:.2f} s; deserialize alone {t_de:.2f} s)")
    finally:
        c.kill()
        c.wait()


if __name__ == "__main__":
    main()

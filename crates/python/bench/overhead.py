"""The overhead of the Python call over the Rust plan (issue #18's target: at most 5 %).

    python crates/python/bench/overhead.py [--size 1000] [--runs 5] [--effort fast normal]

Map: a seeded random grid with 20 % obstacles (numpy, seed 1), planned from the free cell
of its largest component nearest the lower-left corner, 8-connected, planner `best`.

Per run, from Python: **call** is the wall time of `p = boustro.plan(grid, start=start);
p.path` (checking the arguments, converting the numpy array to a grid, planning through
`plan_with_zones` as the CLI plans, making the Plan and the (N, 2) path array), and
**Rust** the time of the planning call inside it (`Plan._plan_seconds`, timed in Rust
around `plan_with_zones`). The **overhead** is (call - Rust) / Rust of the same run, so
the load of a shared machine cancels out; the table gives medians of `--runs` runs.
**plan alone** is `boustro::plan` (what docs/performance.md times) called directly from
the extension on the converted grid, between the runs, to show that `plan_with_zones`
without zones costs no more. `metrics` and `to_json()` are lazy, made after the call,
timed apart.
"""

import argparse
import os
import statistics
import time

import numpy as np

import boustro
from boustro import _boustro


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=1000)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--effort", nargs="+", default=["fast", "normal"])
    a = ap.parse_args()
    grid = np.random.default_rng(1).random((a.size, a.size)) >= 0.2
    start = boustro.start_in_largest_area(grid)
    print(f"map: random {a.size}x{a.size}, 20 % obstacles, {int(grid.sum())} free cells, start {start}; "
          f"{a.runs} runs; load average {os.getloadavg()[0]:.2f} at the start")
    print()
    print("| effort | call | Rust | overhead | call - Rust | plan alone | metrics | to_json |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for effort in a.effort:
        call, rust, over, alone = [], [], [], []
        for _ in range(a.runs):
            t = time.perf_counter()
            p = boustro.plan(grid, start=start, effort=effort)
            p.path
            c = time.perf_counter() - t
            call.append(c)
            rust.append(p._plan_seconds)
            over.append((c - p._plan_seconds) / p._plan_seconds)
            alone.append(_boustro._rust_plan_seconds(grid, start, "best", effort))
        t = time.perf_counter()
        p.metrics
        t_metrics = time.perf_counter() - t
        t = time.perf_counter()
        p.to_json()
        t_json = time.perf_counter() - t
        med = statistics.median
        diff = med([c - r for c, r in zip(call, rust)])
        print(f"| {effort} | {med(call):.3f} s | {med(rust):.3f} s | {100 * med(over):.2f} % | "
              f"{1000 * diff:.1f} ms | {med(alone):.3f} s | {t_metrics:.3f} s | {t_json:.3f} s |")


if __name__ == "__main__":
    main()

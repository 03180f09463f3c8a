"""Plan a folder of random maps in one process and on a Dask LocalCluster, and compare
(docs/scale-out.md's measured run).

    python crates/python/bench/scale_out.py [--maps 100] [--size 150] [--workers 2] [--dir DIR]

Writes --maps seeded random Moving AI maps (--size x --size, 20 % obstacles) into --dir
(default: a temporary folder), plans them all in this process, then with
`boustro.scale_out.plan_folder` on a LocalCluster of --workers worker processes (one thread
each), and prints both wall times, the CPU seconds of each, and whether every plan is the
same byte for byte (`to_json()`).
"""

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np

import boustro
from boustro.scale_out import plan_folder


def write_maps(folder: Path, n: int, size: int) -> None:
    for seed in range(n):
        free = np.random.default_rng(seed).random((size, size)) >= 0.2
        rows = ["".join("." if f else "@" for f in row) for row in free]
        (folder / f"random-{seed:04d}.map").write_text(
            f"type octile\nheight {size}\nwidth {size}\nmap\n" + "\n".join(rows) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", type=int, default=100)
    ap.add_argument("--size", type=int, default=150)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--dir", default=None)
    a = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(a.dir or tmp)
        folder.mkdir(parents=True, exist_ok=True)
        write_maps(folder, a.maps, a.size)
        paths = sorted(str(p) for p in folder.glob("*.map"))
        print(f"{len(paths)} random {a.size}x{a.size} maps, 20 % obstacles; {os.cpu_count()} CPUs, "
              f"load average {os.getloadavg()[0]:.2f}")
        t, c = time.perf_counter(), time.process_time()
        one = {p: boustro.plan(boustro.load_map(p)) for p in paths}
        wall1, cpu1 = time.perf_counter() - t, time.process_time() - c
        print(f"one process:        wall {wall1:6.2f} s, CPU {cpu1:6.2f} s")
        t = time.perf_counter()
        with LocalCluster(n_workers=a.workers, threads_per_worker=1, dashboard_address=None) as cl, \
                Client(cl) as client:
            up = time.perf_counter() - t
            before = client.run(time.process_time)
            t = time.perf_counter()
            plans = plan_folder(client, folder, "*.map")
            wall2 = time.perf_counter() - t
            after = client.run(time.process_time)
        cpu2 = [after[k] - before[k] for k in after]
        print(f"{a.workers} workers (Dask):  wall {wall2:6.2f} s, CPU {sum(cpu2):6.2f} s "
              f"({', '.join(f'{x:.2f}' for x in cpu2)} s a worker); cluster start {up:.2f} s")
        print(f"speed-up {wall1 / wall2:.2f}x; plans identical to one process's: "
              f"{all(plans[p].to_json() == one[p].to_json() for p in paths)}; "
              f"all valid: {all(p.valid for p in plans.values())}; "
              f"{sum(p.metrics['covered_cells'] for p in plans.values())} cells covered")


if __name__ == "__main__":
    main()

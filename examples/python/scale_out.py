"""Plan every map of a folder on a Dask cluster, one JSON plan per map (docs/scale-out.md).

    python examples/python/scale_out.py [FOLDER] [OUT] [PATTERN] [SCHEDULER]

FOLDER (default maps) holds the maps, PATTERN (default *.map) picks them, OUT (default
plans) receives FOLDER's maps as OUT/NAME.json, the command line's --json documents.
Without SCHEDULER (tcp://host:8786) it starts a cluster of two worker processes here.
"""

import sys
from pathlib import Path

from dask.distributed import Client, LocalCluster

from boustro.scale_out import plan_folder


def main(folder="maps", out="plans", pattern="*.map", scheduler=None):
    Path(out).mkdir(parents=True, exist_ok=True)
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None)
    with Client(scheduler or cluster) as client:
        # one task per map; a map that cannot be read or planned gives its error
        plans = plan_folder(client, folder, pattern, errors="return", planner="best")
    if cluster is not None:
        cluster.close()
    for path, plan in plans.items():
        if isinstance(plan, Exception):
            print(f"{path}: error: {plan}")
            continue
        (Path(out) / (Path(path).stem + ".json")).write_text(plan.to_json())
        print(f"{path}: length {plan.length:.3f}, {plan.validation}")
    return plans


if __name__ == "__main__":
    main(*sys.argv[1:])

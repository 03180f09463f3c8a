"""Plan a ROS map for a tool and draw the plan with matplotlib.

    python examples/python/plan_ros_map.py [MAP.yaml] [--tool-size 0.3] [--planner best] [-o plan.png]

MAP defaults to the shared TurtleBot3 map (../shared/maps/ros/turtlebot3/map.yaml beside
the repository, or $BOUSTRO_SHARED_MAPS/ros/turtlebot3/map.yaml). Drawing needs
matplotlib, an optional dependency (pip install 'boustro[plot]'): without it the script
plans, prints the summary, says so, and draws nothing.
"""

import argparse
import os
import sys
from pathlib import Path

import numpy as np

import boustro

REPO = Path(__file__).resolve().parents[2]


def default_map() -> Path:
    shared = Path(os.environ.get("BOUSTRO_SHARED_MAPS", REPO / "../shared/maps"))
    return shared / "ros/turtlebot3/map.yaml"


def draw(m: boustro.Map, plan: boustro.Plan, out: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows, cols = m.shape
    res = m.resolution
    ox, oy, _ = m.origin
    # the planned grid in the map frame: row 0 is the top (the largest y)
    extent = (ox, ox + cols * res, oy, oy + rows * res)
    fig, ax = plt.subplots(figsize=(8, 8))
    ax.imshow(np.where(m.grid, 1.0, 0.25), cmap="gray", vmin=0, vmax=1, extent=extent,
              interpolation="nearest")
    wp = plan.waypoints
    kinds = np.array(plan.waypoint_kinds)
    # each step coloured by what it is for: cover (teal) or transit (red)
    for k in range(1, len(wp)):
        colour = "#1b9e9e" if kinds[k] == "cover" else "#d62728"
        ax.plot(wp[k - 1:k + 1, 0], wp[k - 1:k + 1, 1], color=colour, lw=1.5)
    ax.plot(*wp[0, :2], "s", color="#2ca02c", ms=8, label="start")
    ax.plot(*wp[-1, :2], "s", color="#1f77b4", ms=8, label="end")
    # crop to the free area
    free = np.argwhere(m.grid)
    (r0, c0), (r1, c1) = free.min(axis=0), free.max(axis=0)
    ax.set_xlim(ox + (c0 - 1) * res, ox + (c1 + 2) * res)
    ax.set_ylim(oy + (rows - r1 - 2) * res, oy + (rows - r0 + 1) * res)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{plan.planner}: {plan.length * res:.1f} m, {plan.metrics['turns']} turns, "
                 f"{plan.metrics['coverage_pct']:.1f} % covered")
    ax.legend(loc="upper right")
    fig.savefig(out, dpi=100, bbox_inches="tight")
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="Plan a ROS map for a tool and draw it.")
    ap.add_argument("map", nargs="?", default=None, help="a ROS map_server YAML (default: the shared TurtleBot3 map)")
    ap.add_argument("--tool-size", type=float, default=0.3, help="tool width in metres (default 0.3)")
    ap.add_argument("--planner", default=boustro.DEFAULT_PLANNER)
    ap.add_argument("-o", "--out", default="plan.png", help="the picture to write (default plan.png)")
    a = ap.parse_args(argv)
    path = Path(a.map) if a.map else default_map()
    try:
        m = boustro.load_map(path, tool_size=a.tool_size)
        plan = boustro.plan(m, planner=a.planner)
    except (ValueError, OSError) as e:
        print(f"plan_ros_map: error: {e}", file=sys.stderr)
        return 2
    rows, cols = m.shape
    print(f"map       {path} ({rows} x {cols} planned cells of {m.resolution} m, {m.free_cells} free)")
    print(f"plan      {plan.planner}: length {plan.length:.3f} cells = {plan.length * m.resolution:.2f} m, "
          f"{len(plan.path)} cells, {plan.metrics['turns']} turns")
    print(f"validator {plan.validation}")
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("matplotlib is not installed, so no picture is drawn "
              "(pip install 'boustro[plot]' or pip install matplotlib)")
        return 0
    draw(m, plan, a.out)
    print(f"picture   {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Boustro: coverage path planning for mobile robots on 2-D occupancy grids.

numpy grids (or ROS map_server, PNG/PGM, Moving AI and ASCII maps) in, collision-free
coverage walks out, planned by the Rust crate ``boustro`` exactly as its command line
plans them::

    import numpy as np, boustro
    grid = np.ones((20, 30), dtype=bool)      # True = free
    grid[5:15, 10:12] = False
    plan = boustro.plan(grid)                 # the `best` planner
    plan.path, plan.length, plan.metrics["coverage_pct"], plan.valid

``boustro.load_map(path, tool_size=...)`` reads a robot's map with its frame, and a plan
on it has map-frame ``waypoints`` (x, y, yaw). ``Plan.to_json()`` is the command line's
``--json`` document byte for byte. Bad input raises ``ValueError`` / ``OSError`` with the
message the command line prints. The GIL is released while planning, so threads plan
maps in parallel; ``docs/scale-out.md`` plans a folder of maps on a Dask cluster.
"""

from ._boustro import (
    DEFAULT_MAX_CELLS,
    DEFAULT_PLANNER,
    Map,
    Plan,
    Route,
    Validation,
    __version__,
    default_start,
    load_map,
    plan,
    planners,
    route,
    start_in_largest_area,
    validate,
)

__all__ = [
    "DEFAULT_MAX_CELLS",
    "DEFAULT_PLANNER",
    "Map",
    "Plan",
    "Route",
    "Validation",
    "__version__",
    "default_start",
    "load_map",
    "plan",
    "planners",
    "route",
    "start_in_largest_area",
    "validate",
]

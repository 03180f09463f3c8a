"""Region and keep-out arrays: no keep-out cell in the path, no cover waypoint outside
the region."""

from __future__ import annotations

import numpy as np
import pytest

import boustro
from conftest import random_grid, shared_maps


@pytest.mark.parametrize("planner", ["best", "paper", "astar-assisted"])
@pytest.mark.parametrize("dtype", [bool, np.uint8])
def test_region_and_keepout_arrays(planner, dtype):
    g = random_grid(40, 50, 0.15, 3)
    region = np.zeros(g.shape, dtype=dtype)
    region[5:30, 5:35] = 1
    keepout = np.zeros(g.shape, dtype=dtype)
    keepout[:, 20] = 1          # a wall of keep-out through the region
    keepout[17, 20] = 0         # with one gap
    start = boustro.start_in_largest_area(g & (keepout == 0))
    p = boustro.plan(g, start=start, planner=planner, region=region, keepout=np.asfortranarray(keepout))
    assert p.valid, p.validation
    cells = [tuple(c) for c in p.path]
    assert not any(keepout[c] for c in cells), "a keep-out cell in the path"
    cover = p.cover
    assert not any(cover[k] and not region[c] for k, c in enumerate(cells)), "a cover cell outside the region"
    # every reachable region cell outside the keep-out is covered
    covered = {c for k, c in enumerate(cells) if cover[k]}
    reachable = p.metrics["reachable_cells"]
    assert len(covered) == reachable == p.metrics["covered_cells"]
    assert np.array_equal(p.region, region != 0) and np.array_equal(p.keepout, keepout != 0)
    # the validator agrees, and catches the same walk under a stricter keep-out
    assert boustro.validate(g, p.path, region=region, keepout=keepout).valid
    stricter = keepout.copy()
    stricter[cells[len(cells) // 2]] = 1
    assert boustro.validate(g, p.path, region=region, keepout=stricter).forbidden_entries >= 1


def test_stay_inside_keeps_transit_in_the_region():
    g = np.ones((10, 20), dtype=bool)
    region = np.zeros(g.shape, dtype=bool)
    region[:, :5] = True
    region[:, 15:] = True
    region[0, :] = True        # a corridor joining both halves along the top
    p = boustro.plan(g, start=(9, 0), region=region, stay_inside=True)
    assert p.valid
    assert all(region[tuple(c)] for c in p.path)
    q = boustro.plan(g, start=(9, 0), region=region)
    assert q.valid and q.length <= p.length


def test_keepout_list_is_the_union_and_waypoints_are_transit_outside_the_region():
    m = boustro.load_map(shared_maps() / "ros/turtlebot3/map.yaml", tool_size=0.2)
    rows, cols = m.shape
    a = np.zeros((rows, cols), dtype=bool)
    b = np.zeros((rows, cols), dtype=bool)
    a[:, cols // 2] = True
    b[rows // 2, :] = True
    p = boustro.plan(m, keepout=[a, b])
    assert np.array_equal(p.keepout, a | b)
    assert not any((a | b)[tuple(c)] for c in p.path)
    # the west half as the region, from a start in the east: the way there is transit
    region = np.zeros((rows, cols), dtype=bool)
    region[:, : cols // 2] = True
    east = [tuple(c) for c in np.argwhere(m.grid & ~region)]
    q = boustro.plan(m, region=region, start=east[len(east) // 2], planner="paper")
    assert q.valid
    kinds = q.waypoint_kinds
    assert kinds[0] == "transit" and "cover" in kinds
    for (x, y, _), kind in zip(q.waypoints, kinds):
        if kind == "cover":
            assert region[m.cell_at(x, y)]


def test_end_is_the_last_cell():
    g = np.ones((6, 6), dtype=bool)
    p = boustro.plan(g, start=(5, 0), end="0,5")
    assert p.end == (0, 5) and p.valid
    assert boustro.validate(g, p.path, end=(0, 5)).valid
    h = boustro.plan(g, start=(5, 0), return_home=True)
    assert h.end == (5, 0) and h.valid

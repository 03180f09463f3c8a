"""boustro.route (A*, as the CLI's route) and boustro.validate (the independent validator)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import boustro
from conftest import cli_json, run_cli


@pytest.mark.parametrize("args", [
    ("maps/h3.map", (49, 0), (0, 49), {}),
    ("maps/h2.map", (14, 0), (0, 14), {"heuristic": "octile"}),
    ("maps/h2.map", (14, 0), (0, 14), {"connectivity": 4}),
])
def test_route_equals_cli_route_json(tmp_path, args):
    path, a, b, kw = args
    out = tmp_path / "r.json"
    cli = ["route", path, "--from", f"{a[0]},{a[1]}", "--to", f"{b[0]},{b[1]}", "--json", str(out)]
    for k, v in kw.items():
        cli += [f"--{k}", str(v)]
    r = run_cli(*cli)
    assert r.returncode == 0, r.stderr
    route = boustro.route(boustro.load_map(path), a, b, **kw)
    assert route.to_json() == out.read_text()
    doc = json.loads(out.read_text())
    assert np.array_equal(route.path, np.array(doc["path"], dtype=np.int32))
    assert route.length == doc["length"]


def test_route_on_a_numpy_grid():
    g = np.ones((3, 5), dtype=bool)
    g[0:2, 2] = False
    r = boustro.route(g, (0, 0), (0, 4))
    assert tuple(r.path[0]) == (0, 0) and tuple(r.path[-1]) == (0, 4)
    assert r.length == pytest.approx(4 + 2 * math.sqrt(2) - 2 + 2)  # around the wall: 2 diagonals
    assert all(g[tuple(c)] for c in r.path)
    assert boustro.validate(g, r.path, length=r.length).jumps == 0
    with pytest.raises(ValueError, match="^no path from 0,0 to 2,4"):
        g2 = g.copy()
        g2[:, 2] = False
        boustro.route(g2, (0, 0), (2, 4))


def test_validate_accepts_a_plan_and_its_path():
    m = boustro.load_map("maps/h2.map")
    p = boustro.plan(m)
    v = boustro.validate(m, p)
    assert v.valid and bool(v) and v.summary == p.validation
    assert v.reachable == v.covered == m.free_cells
    w = boustro.validate(m.grid, p.path)
    assert w.valid and w.walked_length == pytest.approx(p.length)
    assert w.reported_length == w.walked_length
    # a list of lists is a path too
    assert boustro.validate(m, p.path.tolist()).valid


def test_validate_finds_each_fault():
    g = np.ones((3, 3), dtype=bool)
    g[1, 1] = False
    full = [[0, 0], [0, 1], [0, 2], [1, 2], [2, 2], [2, 1], [2, 0], [1, 0]]
    assert boustro.validate(g, full).valid
    # a missed cell
    v = boustro.validate(g, full[:-1])
    assert not v.valid and v.missed_count == 1 and v.missed.tolist() == [[1, 0]]
    assert v.summary.startswith("invalid: 1 reachable cells missed")
    # a jump
    v = boustro.validate(g, [[0, 0], [0, 2], [1, 2], [2, 2], [2, 1], [2, 0], [1, 0], [0, 1]])
    assert v.jumps >= 1 and not v
    # into the obstacle
    v = boustro.validate(g, full[:1] + [[1, 1]] + full[1:])
    assert v.obstacle_entries == 1
    # a corner cut: (0,1) -> (1,2) passes the blocked (1,1)
    v = boustro.validate(g, [[0, 0], [0, 1], [1, 2], [0, 2], [1, 2], [2, 2], [2, 1], [2, 0], [1, 0]])
    assert v.corner_cuts == 1
    # diagonal steps are jumps under 4-connectivity
    open_grid = np.ones((2, 2), dtype=bool)
    assert boustro.validate(open_grid, [[0, 0], [1, 1], [1, 0], [0, 1]], connectivity=8).valid
    assert boustro.validate(open_grid, [[0, 0], [1, 1], [1, 0], [0, 1]], connectivity=4).jumps >= 1
    # a wrong start, a wrong end, a wrong length
    assert boustro.validate(g, full, start=(2, 2)).wrong_start
    assert boustro.validate(g, full, end=(0, 0)).wrong_end
    assert not boustro.validate(g, full, length=1.0).valid
    assert boustro.validate(g, full, length=7.0).valid
    # a keep-out cell entered, and a region covered
    keep = np.zeros((3, 3), dtype=bool)
    keep[0, 2] = True
    v = boustro.validate(g, full, keepout=keep)
    assert v.forbidden_entries == 1
    region = np.zeros((3, 3), dtype=bool)
    region[0, :] = True
    assert boustro.validate(g, [[0, 0], [0, 1], [0, 2]], region=region).valid
    assert not boustro.validate(g, [[0, 0], [0, 1]], region=region).valid


def test_validate_agrees_with_the_cli_verdict(tmp_path):
    doc = json.loads(cli_json(tmp_path, "maps/h3.map", "--planner", "tsp"))
    m = boustro.load_map("maps/h3.map")
    v = boustro.validate(m, np.array(doc["path"]), start=tuple(doc["start"]), length=doc["length"])
    assert v.valid == doc["valid"] and v.summary == doc["validation"]

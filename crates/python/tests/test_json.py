"""Plan.to_json() is the command line's --json document, byte for byte."""

from __future__ import annotations

import json

import numpy as np
import pytest

import boustro
from conftest import REPO, cli_json, shared_maps

PAPER_MAPS = ["maps/h1.map", "maps/h2.map", "maps/h3.map"]

# (CLI options, the same as keyword arguments of boustro.plan)
OPTIONS = [
    ([], {}),
    (["--planner", "paper"], {"planner": "paper"}),
    (["--planner", "paper", "--connectivity", "4", "--return-home"],
     {"planner": "paper", "connectivity": 4, "return_home": True}),
    (["--turn-weight", "1", "--effort", "fast"], {"turn_weight": 1.0, "effort": "fast"}),
    (["--planner", "astar-assisted", "--heuristic", "octile", "--start", "0,0"],
     {"planner": "astar-assisted", "heuristic": "octile", "start": (0, 0)}),
    (["--planner", "tsp"], {"planner": "tsp"}),
    (["--max-seconds", "3600"], {"max_seconds": 3600.0}),
]


@pytest.mark.parametrize("path", PAPER_MAPS)
@pytest.mark.parametrize("cli_opts,kwargs", OPTIONS, ids=lambda o: " ".join(o) if isinstance(o, list) else None)
def test_paper_maps_equal_the_cli_json(tmp_path, path, cli_opts, kwargs):
    expected = cli_json(tmp_path, path, *cli_opts)
    got = boustro.plan(boustro.load_map(path), **kwargs).to_json()
    assert got == expected


@pytest.mark.parametrize("path", PAPER_MAPS)
def test_numpy_grid_json_is_the_cli_json_without_map_file(tmp_path, path):
    expected = json.loads(cli_json(tmp_path, path))
    m = boustro.load_map(path)
    text = boustro.plan(m.grid).to_json()
    doc = json.loads(text)
    # a bare grid has no file: the JSON has no map_file, as plans made by the library
    assert "map_file" not in doc
    assert expected.pop("map_file") == str((REPO / path).resolve())
    assert doc == expected
    # and the text is the CLI's with its map_file line taken out
    cli_text = cli_json(tmp_path, path)
    assert text == "".join(l for l in cli_text.splitlines(True) if not l.startswith('  "map_file"'))


def test_map_with_resolution_equals_cli(tmp_path):
    expected = cli_json(tmp_path, "maps/h2.map", "--resolution", "0.25", "--waypoints", "turns")
    m = boustro.load_map("maps/h2.map", resolution=0.25)
    assert boustro.plan(m, waypoints="turns").to_json() == expected
    # Map.from_array with the same frame: the same document without map_file
    a = boustro.Map.from_array(m.grid, resolution=0.25)
    doc = json.loads(boustro.plan(a, waypoints="turns").to_json())
    exp = json.loads(expected)
    exp.pop("map_file")
    assert doc == exp


def test_ros_map_with_tool_size_equals_cli(tmp_path):
    ros = shared_maps() / "ros/turtlebot3/map.yaml"
    for cli_opts, kwargs in [
        (["--tool-size", "0.3"], {"tool_size": 0.3}),
        (["--tool-size", "0.2", "--inflate", "0.05", "--waypoints", "turns", "--planner", "paper"],
         {"tool_size": 0.2, "inflate": 0.05}),
    ]:
        expected = cli_json(tmp_path, str(ros), *cli_opts)
        m = boustro.load_map(ros, **kwargs)
        plan_kw = {}
        if "--waypoints" in cli_opts:
            plan_kw = {"waypoints": "turns", "planner": "paper"}
        assert boustro.plan(m, **plan_kw).to_json() == expected


def test_zones_files_and_poses_equal_cli(tmp_path):
    ros = shared_maps() / "ros/turtlebot3/map.yaml"
    region = "docs/examples/turtlebot3-west.geojson"
    keepout = "docs/examples/turtlebot3-keepout.geojson"
    expected = cli_json(
        tmp_path, str(ros), "--tool-size", "0.2", "--region", region, "--keepout", keepout,
        "--start-pose", "1.5,1.5", "--end-pose", "1.5,-1.5", "--waypoints", "turns",
    )
    m = boustro.load_map(ros, tool_size=0.2)
    p = boustro.plan(m, region=region, keepout=[keepout], start_pose=(1.5, 1.5),
                     end_pose=(1.5, -1.5), waypoints="turns")
    assert p.to_json() == expected


def test_corpus_zone_map_equals_cli(tmp_path):
    args = ["tests/corpus/zone-map.yaml", "--region", "tests/corpus/zone-region.geojson",
            "--keepout", "tests/corpus/zone-keepout.geojson"]
    expected = cli_json(tmp_path, *args)
    p = boustro.plan(boustro.load_map(args[0]), region=args[2], keepout=args[4])
    assert p.to_json() == expected
    assert p.valid
    # the same zones as arrays give the same walk and zones
    m = boustro.load_map(args[0])
    q = boustro.plan(m, region=p.region, keepout=p.keepout)
    assert q.to_json() == expected


def test_round_trip_through_to_json():
    m = boustro.load_map("maps/h3.map", resolution=0.5)
    p = boustro.plan(m, planner="paper", waypoints="all")
    doc = json.loads(p.to_json())
    assert (doc["rows"], doc["cols"]) == p.shape
    assert tuple(doc["start"]) == p.start
    assert doc["planner"] == p.planner == "paper"
    assert doc["connectivity"] == p.connectivity == 8
    assert doc["options"] == p.options
    assert np.array_equal(np.array(doc["path"], dtype=np.int32), p.path)
    assert doc["length"] == p.length
    assert doc["metrics"] == p.metrics
    assert doc["valid"] is p.valid is True
    assert doc["validation"] == p.validation
    assert doc["resolution_m"] == p.resolution == 0.5
    assert tuple(doc["origin"]) == p.origin
    assert doc["map_file"] == p.map_file == str((REPO / "maps/h3.map").resolve())
    wps = np.array([[w["x"], w["y"], w["yaw"]] for w in doc["waypoints"]])
    assert np.array_equal(wps, p.waypoints)
    assert [w["kind"] for w in doc["waypoints"]] == p.waypoint_kinds
    cover = np.zeros(len(doc["path"]), dtype=bool)
    for a, b in doc["cover"]:
        cover[a:b + 1] = True
    assert np.array_equal(cover, p.cover)
    assert doc["unreachable"]["count"] == len(p.unreachable)
    assert doc["metrics"]["total_path"] == pytest.approx(p.cover_length + p.transit_length)


def test_to_json_is_deterministic_and_pickles():
    import pickle

    m = boustro.load_map("maps/h2.map")
    a, b = boustro.plan(m), boustro.plan(m)
    assert a.to_json() == b.to_json()
    p2 = pickle.loads(pickle.dumps(a))
    assert p2.to_json() == a.to_json()
    assert np.array_equal(p2.path, a.path)
    m2 = pickle.loads(pickle.dumps(m))
    assert np.array_equal(m2.grid, m.grid) and m2.path == m.path and m2.map_file == m.map_file
    assert boustro.plan(m2).to_json() == a.to_json()


def test_a_time_limit_reached_is_said_and_recorded():
    grid = boustro.load_map("maps/h3.map")
    full = boustro.plan(grid)
    cut = boustro.plan(grid, max_seconds=0)
    assert not full.time_limit_reached and "max_seconds" not in full.options
    assert cut.time_limit_reached and cut.options["max_seconds"] == 0
    assert cut.valid and boustro.validate(grid, cut).valid
    assert cut.length > full.length

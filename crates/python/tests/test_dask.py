"""docs/scale-out.md: planning a folder of maps on a Dask LocalCluster of two workers
gives every map the plan one process gives it."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import boustro
from boustro.scale_out import plan_file, plan_files
from conftest import REPO, random_grid, shared_maps


def need_dask():
    try:
        import dask.distributed  # noqa: F401
    except ImportError:
        if os.environ.get("CI"):
            pytest.fail("dask[distributed] is not installed (.ci/run installs it)")
        pytest.skip("SKIPPED: dask[distributed] is not installed (pip install 'boustro[dask]')")


def write_movingai(path, free):
    rows = ["".join("." if f else "@" for f in row) for row in free]
    path.write_text(f"type octile\nheight {free.shape[0]}\nwidth {free.shape[1]}\nmap\n" + "\n".join(rows) + "\n")


def test_the_doc_is_the_example():
    """docs/scale-out.md shows examples/python/scale_out.py as it is."""
    doc = (REPO / "docs/scale-out.md").read_text()
    example = (REPO / "examples/python/scale_out.py").read_text()
    assert f"```python\n{example}```" in doc


def test_folder_on_a_local_cluster_of_two_workers(tmp_path):
    need_dask()
    folder = tmp_path / "maps"
    folder.mkdir()
    for name in ("h1.map", "h2.map", "h3.map"):
        shutil.copy(REPO / "maps" / name, folder / name)
    for seed in range(6):
        write_movingai(folder / f"random-{seed}.map", random_grid(60 + 10 * seed, 80, 0.2, seed))
    shutil.copy(REPO / "tests/corpus/short-row.map", folder / "bad.map")
    out = tmp_path / "plans"
    r = subprocess.run(
        [sys.executable, str(REPO / "examples/python/scale_out.py"), str(folder), str(out)],
        capture_output=True, text=True, timeout=120, cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert len(lines) == 10
    # the bad map's error is the command line's, and the run went on
    bad = str(folder / "bad.map")
    assert f"{bad}: error: {bad}:6:3: row has 2 columns (expected 3 as the header declares)" in lines
    written = sorted(p.name for p in out.iterdir())
    assert written == sorted(f"{p.stem}.json" for p in folder.iterdir() if p.name != "bad.map")
    for p in folder.iterdir():
        if p.name == "bad.map":
            continue
        single = boustro.plan(boustro.load_map(str(p)), planner="best").to_json()
        assert (out / f"{p.stem}.json").read_text() == single, p.name


def test_plan_files_with_load_options_on_two_workers():
    need_dask()
    from dask.distributed import Client, LocalCluster

    maps = shared_maps()
    paths = [maps / "ros/turtlebot3/map.yaml", maps / "coverage/grid.yaml", maps / "ros/depot/depot.yaml"]
    load = {"tool_size": 0.3}
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        plans = plan_files(client, paths, load=load, planner="paper", waypoints="turns")
    for path, plan in zip(paths, plans):
        single = boustro.plan(boustro.load_map(path, **load), planner="paper", waypoints="turns")
        assert plan.to_json() == single.to_json(), path
        assert plan.valid and plan.waypoints.shape[1] == 3


def test_plan_file_errors():
    assert isinstance(plan_file("maps/h1.map"), boustro.Plan)
    e = plan_file("/nonexistent-boustro-dir/m.map", errors="return")
    assert isinstance(e, FileNotFoundError) and "cannot read the file" in str(e)
    with pytest.raises(ValueError, match="maps/h1.map: start 9,9 is outside"):
        plan_file("maps/h1.map", start=(9, 9))
    with pytest.raises(ValueError, match="expected 'raise' or 'return'"):
        plan_file("maps/h1.map", errors="ignore")
    assert np.array_equal(plan_file("maps/h2.map", load={"resolution": 0.5}).path,
                          boustro.plan(boustro.load_map("maps/h2.map")).path)

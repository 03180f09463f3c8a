"""Every kind of input: numpy arrays of each dtype and layout, a Map from each format."""

from __future__ import annotations

import struct
import zlib

import numpy as np
import pytest

import boustro
from conftest import REPO, run_cli, shared_maps

H2 = "maps/h2.map"


def ascii_grid(path) -> np.ndarray:
    """A Moving AI or ASCII file as a bool grid, read here independently of Boustro."""
    lines = (REPO / path).read_text().splitlines()
    if lines[0].startswith("type"):
        lines = lines[lines.index("map") + 1:]
    return np.array([[ch in ".GS" for ch in line.rstrip("\r")] for line in lines if line], dtype=bool)


def write_png(path, grey: np.ndarray) -> None:
    """A greyscale 8-bit PNG, written by hand (no imaging library needed)."""
    h, w = grey.shape
    raw = b"".join(b"\x00" + bytes(row) for row in grey.astype(np.uint8))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
    path.write_bytes(png)


def write_pgm(path, grey: np.ndarray) -> None:
    h, w = grey.shape
    path.write_bytes(b"P5\n# made by the tests\n%d %d\n255\n" % (w, h) + grey.astype(np.uint8).tobytes())


@pytest.fixture(scope="module")
def h2_free():
    return ascii_grid(H2)


@pytest.fixture(scope="module")
def h2_json():
    return boustro.plan(boustro.load_map(H2).grid).to_json()


def test_bool_and_uint8_in_c_and_fortran_order(h2_free, h2_json):
    grids = {
        "bool C": np.ascontiguousarray(h2_free),
        "bool F": np.asfortranarray(h2_free),
        "uint8 C (0/1)": np.ascontiguousarray(h2_free.astype(np.uint8)),
        "uint8 F (0/255)": np.asfortranarray(h2_free.astype(np.uint8) * 255),
        "bool strided view": np.repeat(np.repeat(h2_free, 2, axis=0), 3, axis=1)[::2, ::3],
        "bool transposed twice": np.asfortranarray(h2_free.T).T,
    }
    assert grids["bool F"].flags.f_contiguous and not grids["bool F"].flags.c_contiguous
    for name, g in grids.items():
        assert boustro.plan(g).to_json() == h2_json, name


def test_a_non_square_grid_keeps_rows_and_columns():
    g = np.zeros((3, 7), dtype=bool)
    g[0, :] = True
    g[:, 6] = True
    for arr in (g, np.asfortranarray(g)):
        p = boustro.plan(arr, start=(0, 0), planner="paper")
        assert p.shape == (3, 7)
        assert {tuple(c) for c in p.path} == {tuple(c) for c in np.argwhere(g)}
        assert p.valid


@pytest.mark.parametrize("path", ["maps/h1.map", "maps/h2.map", "maps/h3.map"])
def test_moving_ai_maps_read_as_written(path):
    m = boustro.load_map(path)
    assert m.format == "Moving AI"
    assert m.grid.dtype == np.bool_
    assert np.array_equal(m.grid, ascii_grid(path))
    assert m.resolution is None and m.origin is None and m.tool_cells is None
    assert m.path == path and m.map_file == str((REPO / path).resolve())
    assert m.free_cells == int(m.grid.sum()) == m.counts["free"]


def test_ascii_png_pgm_and_ros_yaml_give_the_same_grid(tmp_path, h2_free):
    (tmp_path / "h2.txt").write_text(
        "\n".join("".join("." if f else "#" for f in row) for row in h2_free) + "\n")
    grey = np.where(h2_free, 254, 0)
    write_png(tmp_path / "h2.png", grey)
    write_pgm(tmp_path / "h2.pgm", grey)
    (tmp_path / "h2.yaml").write_text(
        "image: h2.pgm\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    expected = {"h2.txt": "ASCII", "h2.png": "image", "h2.pgm": "image", "h2.yaml": "ROS map_server"}
    for name, fmt in expected.items():
        m = boustro.load_map(tmp_path / name)
        assert m.format == fmt, name
        assert np.array_equal(m.grid, h2_free), name
    ros = boustro.load_map(str(tmp_path / "h2.yaml"))
    assert ros.resolution == 0.05 and ros.origin == (-1.0, 2.0, 0.0)
    # the centre of the top-left cell: x = ox + 0.5 res, y = oy + (rows - 0.5) res
    assert ros.cell_centre((0, 0)) == pytest.approx((-0.975, 2.0 + 14.5 * 0.05))
    assert ros.cell_at(-0.975, 2.0 + 14.5 * 0.05) == (0, 0)
    assert ros.cell_at(100.0, 0.0) is None
    # format= overrides the extension
    (tmp_path / "h2.dat").write_text((tmp_path / "h2.txt").read_text())
    assert np.array_equal(boustro.load_map(tmp_path / "h2.dat", format="ascii").grid, h2_free)


def test_ros_map_with_tool_size_is_the_clis_planned_grid(tmp_path):
    ros = shared_maps() / "ros/turtlebot3/map.yaml"
    for cli_opts, kwargs in [
        (["--tool-size", "0.3"], {"tool_size": 0.3}),
        (["--tool-cells", "4", "--inflate", "0.1"], {"tool_cells": 4, "inflate": 0.1}),
        (["--tool-size", "0.3", "--partial-cells", "majority"], {"tool_size": 0.3, "partial_cells": "majority"}),
        (["--tool-size", "0.25", "--unknown", "free"], {"tool_size": 0.25, "unknown": "free"}),
    ]:
        out = tmp_path / "planned.map"
        r = run_cli("plan", str(ros), *cli_opts, "--export-grid", str(out))
        assert r.returncode == 0, r.stderr
        m = boustro.load_map(ros, **kwargs)
        assert np.array_equal(m.grid, boustro.load_map(out).grid), cli_opts
        assert m.format == "ROS map_server"
        assert m.fine_grid.shape == (384, 384)
    m = boustro.load_map(ros, tool_size=0.3)
    assert m.shape == (64, 64) and m.tool_cells == 6 and m.resolution == pytest.approx(0.3)
    assert m.origin == (-10.0, -10.0, 0.0)
    assert m.uncoverable == 1927  # docs/robot-maps.md
    assert m.counts == {"free": 7939, "occupied": 795, "unknown": 138722}
    p = boustro.plan(m)
    # ROS maps start in the largest free area, as the CLI does
    assert p.start == boustro.start_in_largest_area(m)
    assert p.waypoints.shape == (len(p.path), 3)
    x, y = m.cell_centre(p.start)
    assert tuple(p.waypoints[0, :2]) == pytest.approx((x, y))


def test_image_free_threshold_and_resolution(tmp_path):
    grey = np.array([[255, 240, 200], [255, 255, 0]], dtype=np.uint8)
    write_png(tmp_path / "g.png", grey)
    assert boustro.load_map(tmp_path / "g.png").grid.tolist() == [[True, False, False], [True, True, False]]
    m = boustro.load_map(tmp_path / "g.png", free_threshold=200, resolution=0.5)
    assert m.grid.tolist() == [[True, True, True], [True, True, False]]
    assert m.resolution == 0.5 and m.origin == (0.0, 0.0, 0.0)


def test_default_start_rules():
    g = np.zeros((5, 6), dtype=bool)
    g[4, 0] = True           # a one-cell speck in the corner
    g[0:3, 2:6] = True       # the largest area
    assert boustro.default_start(g) == (4, 0)
    assert boustro.start_in_largest_area(g) == (2, 2)
    assert boustro.default_start(np.zeros((2, 2), dtype=bool)) is None
    # a numpy grid (like a Moving AI map) starts at the corner rule
    assert boustro.plan(g).start == (4, 0)


def test_planners_and_constants():
    names = list(boustro.planners())
    assert "best" in names and "paper" in names
    assert boustro.DEFAULT_PLANNER == "best"
    assert boustro.DEFAULT_MAX_CELLS == 100_000_000
    r = run_cli("planners")
    assert [l.split()[0] for l in r.stdout.splitlines()] == names

"""Every kind of bad input raises, with the message the command line prints.

The cases are those of the bad-input corpus (tests/corpus/README.md) that apply to a
library call; the CLI is run on each and its one-line error (without `boustro: error: `)
must be the exception's text exactly. Cases whose CLI message comes from the argument
parser (clap) have no library twin: there the exception must hold the corpus text.
Corpus rows about output files (--json into a missing directory, an output over an
input), `view` and `resume` have no Python counterpart.
"""

from __future__ import annotations

import numpy as np
import pytest

import boustro
from conftest import REPO, cli_error

L, P, R = boustro.load_map, boustro.plan, boustro.route
BIG = 18446744073709551615
Z = "tests/corpus/zone-map.yaml"
KO = "tests/corpus/zone-keepout.geojson"
RG = "tests/corpus/zone-region.geojson"


def h1_frame():
    return L("maps/h1.map", resolution=0.1)


# (id, CLI arguments, the same call in Python, exception type)
SAME = [
    ("empty Moving AI file", "plan tests/corpus/empty.map", lambda: L("tests/corpus/empty.map"), ValueError),
    ("empty ASCII file", "plan tests/corpus/empty.txt", lambda: L("tests/corpus/empty.txt"), ValueError),
    ("wrong header word", "plan tests/corpus/wrong-header.map", lambda: L("tests/corpus/wrong-header.map"), ValueError),
    ("header cut short", "plan tests/corpus/partial-header.map", lambda: L("tests/corpus/partial-header.map"), ValueError),
    ("height not a number", "plan tests/corpus/bad-number.map", lambda: L("tests/corpus/bad-number.map"), ValueError),
    ("text after map", "plan tests/corpus/junk-after-map.map", lambda: L("tests/corpus/junk-after-map.map"), ValueError),
    ("height larger than the rows", "plan tests/corpus/too-few-rows.map", lambda: L("tests/corpus/too-few-rows.map"), ValueError),
    ("height smaller than the rows", "plan tests/corpus/too-many-rows.map", lambda: L("tests/corpus/too-many-rows.map"), ValueError),
    ("width larger than a row", "plan tests/corpus/short-row.map", lambda: L("tests/corpus/short-row.map"), ValueError),
    ("width smaller than a row", "plan tests/corpus/long-row.map", lambda: L("tests/corpus/long-row.map"), ValueError),
    ("ASCII rows of unequal length", "plan tests/corpus/ragged.txt", lambda: L("tests/corpus/ragged.txt"), ValueError),
    ("unknown character, Moving AI", "plan tests/corpus/unknown-char.map", lambda: L("tests/corpus/unknown-char.map"), ValueError),
    ("unknown character, ASCII", "plan tests/corpus/unknown-char.txt", lambda: L("tests/corpus/unknown-char.txt"), ValueError),
    ("header claims 10^9 x 10^9 cells", "plan tests/corpus/huge.map", lambda: L("tests/corpus/huge.map"), ValueError),
    ("Moving AI, no cell limit", f"plan tests/corpus/huge.map --max-cells {BIG}", lambda: L("tests/corpus/huge.map", max_cells=BIG), ValueError),
    ("PGM header claims 10^9 x 10^9 pixels", "plan tests/corpus/huge.pgm", lambda: L("tests/corpus/huge.pgm"), ValueError),
    ("PGM, no cell limit", f"plan tests/corpus/huge.pgm --max-cells {BIG}", lambda: L("tests/corpus/huge.pgm", max_cells=BIG), ValueError),
    ("PNG header claims 10^9 x 10^9 pixels", "plan tests/corpus/huge.png", lambda: L("tests/corpus/huge.png"), ValueError),
    ("PNG, no cell limit", f"plan tests/corpus/huge.png --max-cells {BIG}", lambda: L("tests/corpus/huge.png", max_cells=BIG), ValueError),
    ("a small map over a small limit", "plan maps/h1.map --max-cells 24", lambda: L("maps/h1.map", max_cells=24), ValueError),
    ("non-UTF-8 bytes, Moving AI", "plan tests/corpus/non-utf8.map", lambda: L("tests/corpus/non-utf8.map"), ValueError),
    ("non-UTF-8 bytes, ASCII", "plan tests/corpus/non-utf8.txt", lambda: L("tests/corpus/non-utf8.txt"), ValueError),
    ("non-UTF-8 bytes, YAML", "plan tests/corpus/non-utf8.yaml", lambda: L("tests/corpus/non-utf8.yaml"), ValueError),
    ("truncated PGM pixels", "plan tests/corpus/truncated.pgm", lambda: L("tests/corpus/truncated.pgm"), ValueError),
    ("truncated PGM header", "plan tests/corpus/truncated-header.pgm", lambda: L("tests/corpus/truncated-header.pgm"), ValueError),
    ("truncated PNG", "plan tests/corpus/truncated.png", lambda: L("tests/corpus/truncated.png"), ValueError),
    ("text named .png", "plan tests/corpus/not-an-image.png", lambda: L("tests/corpus/not-an-image.png"), ValueError),
    ("YAML without image", "plan tests/corpus/no-image-key.yaml", lambda: L("tests/corpus/no-image-key.yaml"), ValueError),
    ("YAML naming a missing image", "plan tests/corpus/missing-image.yaml", lambda: L("tests/corpus/missing-image.yaml"), FileNotFoundError),
    ("negative resolution", "plan tests/corpus/negative-resolution.yaml", lambda: L("tests/corpus/negative-resolution.yaml"), ValueError),
    ("origin with two values", "plan tests/corpus/short-origin.yaml", lambda: L("tests/corpus/short-origin.yaml"), ValueError),
    ("YAML garbage", "plan tests/corpus/garbage.yaml", lambda: L("tests/corpus/garbage.yaml"), ValueError),
    ("YAML that is not a mapping", "plan tests/corpus/scalar.yaml", lambda: L("tests/corpus/scalar.yaml"), ValueError),
    ("no free cell, Moving AI", "plan tests/corpus/no-free.map", lambda: P(L("tests/corpus/no-free.map")), ValueError),
    ("no free cell, ASCII, given start", "plan tests/corpus/no-free.txt --start 0,0", lambda: P(L("tests/corpus/no-free.txt"), start=(0, 0)), ValueError),
    ("start out of bounds", "plan maps/h1.map --start 9,9", lambda: P(L("maps/h1.map"), start=(9, 9)), ValueError),
    ("start on an obstacle", "plan maps/h1.map --start 1,1", lambda: P(L("maps/h1.map"), start="1,1"), ValueError),
    ("route to a cell outside the map", "route maps/h1.map --from 4,0 --to 7,7", lambda: R(L("maps/h1.map"), (4, 0), (7, 7)), ValueError),
    ("route from an obstacle", "route maps/h1.map --from 1,1 --to 4,0", lambda: R(L("maps/h1.map"), (1, 1), (4, 0)), ValueError),
    ("route to an unreachable cell", "route tests/corpus/split.map --from 0,0 --to 0,2", lambda: R(L("tests/corpus/split.map"), (0, 0), (0, 2)), ValueError),
    ("missing map file", "plan /nonexistent-boustro-dir/m.map", lambda: L("/nonexistent-boustro-dir/m.map"), FileNotFoundError),
    ("a directory as the map", "plan tests/corpus", lambda: L("tests/corpus"), IsADirectoryError),
    ("unknown planner", "plan maps/h1.map --planner nope", lambda: P(L("maps/h1.map"), planner="nope"), ValueError),
    ("zone: GeoJSON region wholly outside the map", "plan maps/h1.map --resolution 0.1 --region tests/corpus/zone-outside.geojson",
     lambda: P(h1_frame(), region="tests/corpus/zone-outside.geojson"), ValueError),
    ("zone: GeoJSON keep-out wholly outside the map", "plan maps/h1.map --resolution 0.1 --keepout tests/corpus/zone-outside.geojson",
     lambda: P(h1_frame(), keepout="tests/corpus/zone-outside.geojson"), ValueError),
    ("zone: self-intersecting polygon (bow tie)", "plan maps/h1.map --resolution 0.1 --region tests/corpus/zone-bowtie.geojson",
     lambda: P(h1_frame(), region="tests/corpus/zone-bowtie.geojson"), ValueError),
    ("zone: invalid GeoJSON syntax", "plan maps/h1.map --resolution 0.1 --region tests/corpus/zone-syntax.geojson",
     lambda: P(h1_frame(), region="tests/corpus/zone-syntax.geojson"), ValueError),
    ("zone: empty region, YAML mask", "plan maps/h1.map --resolution 0.1 --region tests/corpus/zone-empty.yaml",
     lambda: P(h1_frame(), region="tests/corpus/zone-empty.yaml"), ValueError),
    ("zone: empty region, image mask", "plan maps/h1.map --region tests/corpus/zone-blank.pgm",
     lambda: P(L("maps/h1.map"), region="tests/corpus/zone-blank.pgm"), ValueError),
    ("zone: image mask of another size", "plan maps/h1.map --region tests/corpus/zone-map.pgm",
     lambda: P(L("maps/h1.map"), region="tests/corpus/zone-map.pgm"), ValueError),
    ("zone: YAML mask in a rotated frame", "plan maps/h1.map --resolution 0.1 --keepout tests/corpus/zone-rotated.yaml",
     lambda: P(h1_frame(), keepout="tests/corpus/zone-rotated.yaml"), ValueError),
    ("zone: GeoJSON on a map without a frame", "plan maps/h1.map --region tests/corpus/zone-region.geojson",
     lambda: P(L("maps/h1.map"), region="tests/corpus/zone-region.geojson"), ValueError),
    ("zone: YAML mask on a map without a frame", "plan maps/h1.map --keepout tests/corpus/zone-empty.yaml",
     lambda: P(L("maps/h1.map"), keepout=["tests/corpus/zone-empty.yaml"]), ValueError),
    ("zone: missing zone file", "plan maps/h1.map --keepout /nonexistent-boustro-dir/k.pgm",
     lambda: P(L("maps/h1.map"), keepout="/nonexistent-boustro-dir/k.pgm"), FileNotFoundError),
    ("zone: start-pose off the map", f"plan {Z} --start-pose=5,5", lambda: P(L(Z), start_pose=(5, 5)), ValueError),
    ("zone: start-pose in an obstacle", f"plan {Z} --start-pose=-0.65,-1.35", lambda: P(L(Z), start_pose=(-0.65, -1.35)), ValueError),
    ("zone: end-pose off the map", f"plan {Z} --end-pose=0.25,-1.5", lambda: P(L(Z), end_pose=(0.25, -1.5)), ValueError),
    ("zone: end-pose unreachable", f"plan {Z} --end-pose=-0.05,-1.45", lambda: P(L(Z), end_pose=(-0.05, -1.45)), ValueError),
    ("zone: end off the map", f"plan {Z} --end 20,20", lambda: P(L(Z), end=(20, 20)), ValueError),
    ("zone: start in the keep-out", f"plan {Z} --keepout {KO} --start 6,6", lambda: P(L(Z), keepout=KO, start=(6, 6)), ValueError),
    ("zone: end-pose in the keep-out", f"plan {Z} --keepout {KO} --end-pose=-0.35,-1.65",
     lambda: P(L(Z), keepout=KO, end_pose=(-0.35, -1.65)), ValueError),
    ("zone: start outside the region with stay-inside", f"plan {Z} --region {RG} --stay-inside --start 1,10",
     lambda: P(L(Z), region=RG, stay_inside=True, start=(1, 10)), ValueError),
    ("zone: start-pose on a map without a frame", "plan maps/h1.map --start-pose=1,1",
     lambda: P(L("maps/h1.map"), start_pose=(1, 1)), ValueError),
    ("resolution on a ROS map", f"plan {Z} --resolution 0.2", lambda: L(Z, resolution=0.2), ValueError),
    ("free threshold on a ROS map", f"plan {Z} --free-threshold 200", lambda: L(Z, free_threshold=200), ValueError),
    ("tool size without a frame", "plan maps/h1.map --tool-size 0.3", lambda: L("maps/h1.map", tool_size=0.3), ValueError),
    ("inflation without a frame", "plan maps/h1.map --inflate 0.3", lambda: L("maps/h1.map", inflate=0.3), ValueError),
    ("tool smaller than a cell", f"plan {Z} --tool-size 0.01", lambda: L(Z, tool_size=0.01), ValueError),
    ("tool of no width", f"plan {Z} --tool-size 0", lambda: L(Z, tool_size=0), ValueError),
    ("tool of 0 cells", "plan maps/h1.map --tool-cells 0", lambda: L("maps/h1.map", tool_cells=0), ValueError),
    ("negative inflation", f"plan {Z} --inflate=-1", lambda: L(Z, inflate=-1.0), ValueError),
    ("bad resolution", "plan maps/h1.map --resolution=-2", lambda: L("maps/h1.map", resolution=-2.0), ValueError),
    ("straight planner with a keep-out", f"plan {Z} --planner tsp --keepout {KO}", lambda: P(L(Z), planner="tsp", keepout=KO), ValueError),
]


@pytest.mark.parametrize("case", SAME, ids=[c[0] for c in SAME])
def test_bad_input_raises_the_cli_message(case):
    _, args, call, exc = case
    expected = cli_error(*args.split(" "))
    with pytest.raises(exc) as info:
        call()
    assert type(info.value) is exc
    assert str(info.value) == expected
    assert "\n" not in str(info.value)


# the CLI's text comes from its argument parser: the exception holds the corpus's words
PARSER = [
    ("start unparsable", lambda: P(L("maps/h1.map"), start="a,b"), ValueError,
     '"a,b" is not a cell (expected ROW,COL with whole numbers, for example 4,0)'),
    ("start with one number", lambda: P(L("maps/h1.map"), start="4"), ValueError, '"4" is not a cell (expected ROW,COL'),
    ("route to an unparsable cell", lambda: R(L("maps/h1.map"), (4, 0), "x"), ValueError, '"x" is not a cell'),
    ("zone: --stay-inside without --region", lambda: P(L("maps/h1.map"), stay_inside=True), ValueError, "--region"),
    ("negative time limit", lambda: P(L("maps/h1.map"), max_seconds=-1), ValueError,
     "expected a number of seconds of at least 0 (for example 2.5)"),
]


@pytest.mark.parametrize("case", PARSER, ids=[c[0] for c in PARSER])
def test_parser_errors_raise(case):
    _, call, exc, text = case
    with pytest.raises(exc) as info:
        call()
    assert text in str(info.value)


def test_corpus_cases_cover_the_corpus():
    """Every corpus row that reads a file through `plan`/`route`/`stats` is tested here,
    or has no library twin (outputs, `view`, `resume`, the valid files)."""
    table = (REPO / "tests/corpus/README.md").read_text()
    rows = [l.split("|")[1].strip() for l in table.splitlines() if l.startswith("| ") and "`" in l]
    ours = {c[0].replace("`", "") for c in SAME} | {c[0] for c in PARSER}
    # output files, `view`, `resume` and teams (--robots) are not in the Python API
    no_twin = ("into a missing directory", "output over", "two outputs", "`view`", "resume:",
               "team:", "(valid)")
    missing = [r for r in rows if not any(t in r for t in no_twin)
               and r.replace("`", "").replace("--", "") not in {o.replace("--", "") for o in ours}]
    assert missing == [], (
        "corpus rows without a Python case: add each to SAME or PARSER in "
        "crates/python/tests/test_errors.py (or to no_twin when the API has no such call)")


# bad arguments of the Python API itself (no CLI twin): the type and the words
API = [
    ("grid of int64", lambda: P(np.ones((3, 3), dtype=np.int64)), TypeError, "dtype"),
    ("grid of float", lambda: P(np.ones((3, 3))), TypeError, "expected bool or uint8"),
    ("grid as a list", lambda: P([[1, 1], [1, 1]]), TypeError, "numpy array"),
    ("grid of three dimensions", lambda: P(np.ones((2, 2, 2), dtype=bool)), ValueError, "3 dimensions"),
    ("grid of one dimension", lambda: P(np.ones(4, dtype=bool)), ValueError, "1 dimensions"),
    ("empty grid", lambda: P(np.ones((0, 0), dtype=bool)), ValueError, "no free cell"),
    ("grid with no free cell", lambda: P(np.zeros((3, 3), dtype=bool)),
     ValueError, "the map has no free cell (expected at least one free cell to cover)"),
    ("start outside a numpy grid", lambda: P(np.ones((5, 5), dtype=bool), start=(9, 9)),
     ValueError, "start 9,9 is outside the 5 x 5 map (expected a row below 5 and a column below 5)"),
    ("negative start", lambda: P(np.ones((5, 5), dtype=bool), start=(-1, 0)), ValueError, "is not a cell"),
    ("float start", lambda: P(np.ones((5, 5), dtype=bool), start=(1.5, 0)), ValueError, "whole numbers"),
    ("start of three", lambda: P(np.ones((5, 5), dtype=bool), start=(1, 2, 3)), ValueError, "is not a cell"),
    ("start as a dict", lambda: P(np.ones((5, 5), dtype=bool), start={}), TypeError, "(row, col)"),
    ("connectivity 6", lambda: P(np.ones((5, 5), dtype=bool), connectivity=6), ValueError, "expected 8"),
    ("unknown effort", lambda: P(np.ones((5, 5), dtype=bool), effort="max"), ValueError,
     'unknown effort "max" (expected fast, normal or thorough)'),
    ("negative turn weight", lambda: P(np.ones((5, 5), dtype=bool), turn_weight=-1), ValueError, "at least 0"),
    ("nan turn weight", lambda: P(np.ones((5, 5), dtype=bool), turn_weight=float("nan")), ValueError, "at least 0"),
    ("nan time limit", lambda: P(np.ones((5, 5), dtype=bool), max_seconds=float("nan")), ValueError, "at least 0"),
    ("unknown heuristic", lambda: P(np.ones((5, 5), dtype=bool), heuristic="zero"), ValueError, "euclidean"),
    ("unknown waypoints", lambda: P(np.ones((5, 5), dtype=bool), waypoints="some"), ValueError, "turns"),
    ("start and start_pose", lambda: P(h1_frame(), start=(0, 0), start_pose=(0.1, 0.1)), ValueError, "together"),
    ("end with return_home", lambda: P(np.ones((5, 5), dtype=bool), end=(0, 0), return_home=True), ValueError, "return_home"),
    ("region of another shape", lambda: P(np.ones((5, 5), dtype=bool), region=np.ones((4, 5), dtype=bool)),
     ValueError, "the region mask is 4 x 5 cells but the grid is 5 x 5"),
    ("keep-out of another dtype", lambda: P(np.ones((5, 5), dtype=bool), keepout=np.ones((5, 5))), TypeError, "dtype"),
    ("region of a wrong type", lambda: P(np.ones((5, 5), dtype=bool), region=3), TypeError, "region"),
    ("region with no free cell", lambda: P(np.ones((5, 5), dtype=bool), region=np.zeros((5, 5), dtype=bool)),
     ValueError, "no free planned cell"),
    ("region file on a numpy grid without a frame", lambda: P(np.ones((5, 5), dtype=bool), region=RG),
     ValueError, "needs a map with a frame"),
    ("end on an obstacle", lambda: P(L("maps/h1.map"), end=(1, 1)), ValueError, "maps/h1.map: end 1,1 is an obstacle"),
    ("unknown format", lambda: L("maps/h1.map", format="gif"), ValueError, "unknown format"),
    ("unknown unknown", lambda: L("maps/h1.map", unknown="maybe"), ValueError, "obstacle or free"),
    ("unknown partial rule", lambda: L("maps/h1.map", partial_cells="half"), ValueError, "all, majority or any"),
    ("tool size and tool cells", lambda: L(Z, tool_size=0.2, tool_cells=2), ValueError, "cannot be used with"),
    ("free threshold above 255", lambda: L("maps/h1.map", free_threshold=256), OverflowError, ""),
    ("path of a wrong type", lambda: L(3), TypeError, ""),
    ("Map.from_array with a bad resolution", lambda: boustro.Map.from_array(np.ones((2, 2), bool), resolution=0),
     ValueError, "greater than 0"),
    ("route with a float cell", lambda: R(np.ones((3, 3), bool), (0, 0), (1.0, 1)), ValueError, "whole numbers"),
    ("validate an empty path", lambda: boustro.validate(np.ones((3, 3), bool), np.zeros((0, 2), int)), ValueError, "no cells"),
    ("validate a path of floats", lambda: boustro.validate(np.ones((3, 3), bool), [[0.5, 0]]), TypeError, "whole numbers"),
    ("validate a path of shape (N, 3)", lambda: boustro.validate(np.ones((3, 3), bool), [[0, 0, 0]]), ValueError, "(N, 2)"),
    ("validate a negative cell", lambda: boustro.validate(np.ones((3, 3), bool), [[0, 0], [-1, 0]]), ValueError, "from 0 to"),
    ("validate a plan on another grid", lambda: boustro.validate(np.ones((3, 3), bool), P(L("maps/h1.map"))),
     ValueError, "5 x 5"),
]


@pytest.mark.parametrize("case", API, ids=[c[0] for c in API])
def test_bad_api_arguments_raise(case):
    _, call, exc, text = case
    with pytest.raises(exc) as info:
        call()
    assert text in str(info.value)
    assert "\n" not in str(info.value)

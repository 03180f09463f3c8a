"""The Python examples of README.md, docs/python.md and the package README run as written
(with `map.yaml` standing for the shared TurtleBot3 map)."""

from __future__ import annotations

import contextlib
import io
import re

import pytest

from conftest import REPO, shared_maps

DOCS = [
    ("README.md", "## Python"),
    ("docs/python.md", "## The API in five lines"),
    ("crates/python/README.md", "# boustro (Python)"),
]


@pytest.mark.parametrize("doc,heading", DOCS)
def test_the_python_example_runs(doc, heading):
    text = (REPO / doc).read_text()
    at = text.index(heading)
    block = re.search(r"```python\n(.*?)```", text[at:], re.S).group(1)
    assert len(block.strip().splitlines()) == 5, "the example is five lines"
    ros = shared_maps() / "ros/turtlebot3/map.yaml"
    code = block.replace('"map.yaml"', repr(str(ros)))
    out = io.StringIO()
    scope: dict = {}
    with contextlib.redirect_stdout(out):
        exec(compile(code, f"{doc} example", "exec"), scope)
    assert scope["plan"].valid and scope["ros"].valid
    assert scope["ros"].waypoints is not None
    assert out.getvalue().startswith(f"{scope['plan'].length} 100.0")

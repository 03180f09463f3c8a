"""examples/python/plan_ros_map.py plans the shared TurtleBot3 map and draws it, or says
that matplotlib is missing."""

from __future__ import annotations

import subprocess
import sys

from conftest import REPO, shared_maps

SCRIPT = REPO / "examples/python/plan_ros_map.py"


def run(*code_and_args, cwd):
    return subprocess.run([sys.executable, *code_and_args], capture_output=True, text=True,
                          timeout=120, cwd=cwd)


def test_draws_the_plan_when_matplotlib_is_there(tmp_path):
    ros = shared_maps() / "ros/turtlebot3/map.yaml"
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        has_mpl = False
    else:
        has_mpl = True
    out = tmp_path / "plan.png"
    r = run(str(SCRIPT), str(ros), "--tool-size", "0.3", "-o", str(out), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "validator valid: 167 of 167 reachable cells covered" in r.stdout
    if has_mpl:
        assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"picture   {out}" in r.stdout
    else:
        assert "matplotlib is not installed" in r.stdout and not out.exists()


def test_says_so_without_matplotlib(tmp_path):
    ros = shared_maps() / "ros/turtlebot3/map.yaml"
    out = tmp_path / "plan.png"
    # a None entry in sys.modules makes `import matplotlib` raise ImportError
    code = ("import runpy, sys; sys.modules['matplotlib'] = None; "
            f"sys.argv = [{str(SCRIPT)!r}, {str(ros)!r}, '-o', {str(out)!r}]; "
            f"runpy.run_path({str(SCRIPT)!r}, run_name='__main__')")
    r = run("-c", code, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "matplotlib is not installed, so no picture is drawn" in r.stdout
    assert "pip install 'boustro[plot]'" in r.stdout
    assert not out.exists()


def test_a_bad_map_is_one_line_and_exit_2(tmp_path):
    r = run(str(SCRIPT), str(REPO / "tests/corpus/negative-resolution.yaml"), cwd=tmp_path)
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == [
        f"plan_ros_map: error: {REPO / 'tests/corpus/negative-resolution.yaml'}: `resolution` is -0.05 "
        "(expected metres per pixel, a number greater than 0)"]

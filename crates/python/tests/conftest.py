"""Shared helpers of the Python package's tests.

The tests run from the repository root (so that paths in messages read as the command
line's: ``maps/h1.map: ...``) and compare against the ``boustro`` binary built from the
workspace: ``$BOUSTRO_CLI``, else ``target/release/boustro``, else ``target/debug/boustro``
(``cargo build --release -p boustro-cli``). A missing binary fails the tests that need it.

The shared benchmark maps are read from ``$BOUSTRO_SHARED_MAPS`` (default
``../shared/maps``); tests that need them skip when absent, except under CI (``CI`` set),
where they fail unless ``BOUSTRO_SHARED_MAPS_OPTIONAL=1``, as the Rust tests do.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


def cli_path() -> Path:
    """The ``boustro`` binary to compare with."""
    env = os.environ.get("BOUSTRO_CLI")
    candidates = [Path(env)] if env else [REPO / "target/release/boustro", REPO / "target/debug/boustro"]
    for c in candidates:
        if c.is_file():
            return c
    pytest.fail(
        "no boustro binary: build it with `cargo build --release -p boustro-cli` "
        f"or set BOUSTRO_CLI (looked for {', '.join(map(str, candidates))})"
    )


@pytest.fixture(autouse=True)
def _at_repo_root(monkeypatch):
    monkeypatch.chdir(REPO)


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """Run the binary from the repository root."""
    return subprocess.run(
        [str(cli_path()), *args], cwd=REPO, capture_output=True, text=True, timeout=120
    )


def cli_json(tmp_path: Path, *args: str) -> str:
    """The text of ``boustro plan ARGS --json FILE``."""
    out = tmp_path / f"cli-{len(list(tmp_path.iterdir()))}.json"
    r = run_cli("plan", *args, "--json", str(out))
    assert r.returncode == 0, r.stderr
    return out.read_text()


def cli_error(*args: str) -> str:
    """The one-line error of a failing CLI run, without its ``boustro: error: `` prefix."""
    r = run_cli(*args)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    line = lines[0]
    for prefix in ("boustro: error: ", "boustro: "):
        if line.startswith(prefix):
            return line[len(prefix):]
    return line


def shared_maps() -> Path:
    """The shared benchmark maps, or a skip (a failure under CI) when absent."""
    d = Path(os.environ.get("BOUSTRO_SHARED_MAPS", REPO / "../shared/maps"))
    if d.is_dir():
        return d.resolve()
    required = os.environ.get("CI") and os.environ.get("BOUSTRO_SHARED_MAPS_OPTIONAL") != "1"
    msg = f"{d} not found (set BOUSTRO_SHARED_MAPS)"
    if required:
        pytest.fail(f"{msg}: under CI the shared maps are required")
    pytest.skip(f"SKIPPED: {msg}")


def random_grid(rows: int, cols: int, obstacles: float, seed: int):
    """A seeded random grid, True = free."""
    import numpy as np

    rng = np.random.default_rng(seed)
    return rng.random((rows, cols)) >= obstacles

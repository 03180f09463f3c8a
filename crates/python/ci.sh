#!/usr/bin/env bash
# CI of the Python package (called by .ci/run after the Rust tests): rustfmt and clippy of
# the extension crate (its own workspace), a fresh virtual environment with maturin, numpy,
# pytest and dask[distributed] from the package index, the package installed as the README
# says (`pip install ./crates/python`, maturin as the PEP 517 backend), and its tests
# (crates/python/tests) against the `boustro` binary `cargo test --workspace` built.
set -euo pipefail
cd "$(dirname "$0")/../.."
t0=$(date +%s)

echo "== python: cargo fmt --check, cargo clippy (crates/python)"
cargo fmt --manifest-path crates/python/Cargo.toml --check
cargo clippy --manifest-path crates/python/Cargo.toml --all-targets --quiet -- -D warnings

# the binary the tests compare with: the one the Rust tests just built
export BOUSTRO_CLI="${BOUSTRO_CLI:-$PWD/target/debug/boustro}"
if [ ! -x "$BOUSTRO_CLI" ]; then
    cargo build --quiet -p boustro-cli
fi

venv="$(mktemp -d "${TMPDIR:-/tmp}/boustro-ci-venv.XXXXXX")"
trap 'rm -rf "$venv"' EXIT
echo "== python: virtual environment in $venv"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check maturin numpy pytest "dask[distributed]"
echo "== python: pip install ./crates/python (release build of the extension)"
"$venv/bin/pip" install --quiet --disable-pip-version-check ./crates/python
echo "== python: pytest crates/python/tests"
"$venv/bin/python" -m pytest crates/python/tests -q -p no:cacheprovider
echo "== python: done in $(( $(date +%s) - t0 )) s"

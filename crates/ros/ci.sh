#!/usr/bin/env bash
# CI of the ROS 2 node (called by .ci/run after the Rust tests): rustfmt, clippy and the
# tests of crates/ros (its own workspace, built into the root's target directory by its
# .cargo/config.toml), the node built, a fresh virtual environment with cyclonedds and
# rosbags from the package index, and tests/peer.py: Cyclone DDS publishes a shared ROS
# map and an /initialpose, receives the node's paths and compares them with the `boustro`
# binary's, then 1000 requests in a row with the node's memory watched, then a second node
# started with --ros-args (a params file, __node, __ns, remaps) as launch_ros starts one.
set -euo pipefail
cd "$(dirname "$0")/../.."
root="$PWD"
t0=$(date +%s)

echo "== ros: cargo fmt --check, cargo clippy, cargo test (crates/ros)"
(
    cd crates/ros
    cargo fmt --check
    cargo clippy --all-targets --quiet -- -D warnings
    cargo test --quiet
    cargo build --quiet
)
node="$root/target/debug/boustro-ros-node"
export BOUSTRO_CLI="${BOUSTRO_CLI:-$root/target/debug/boustro}"
if [ ! -x "$BOUSTRO_CLI" ]; then
    cargo build --quiet -p boustro-cli
fi

maps="${BOUSTRO_SHARED_MAPS:-../shared/maps}"
map="$maps/ros/turtlebot3/map.yaml"
if [ ! -f "$map" ]; then
    if [ -n "${BOUSTRO_SHARED_MAPS_OPTIONAL:-}" ]; then
        echo "== ros: WARNING: no shared map $map: the peer test is skipped"
        exit 0
    fi
    echo "== ros: the shared map $map is missing" >&2
    exit 1
fi

venv="$(mktemp -d "${TMPDIR:-/tmp}/boustro-ros-venv.XXXXXX")"
trap 'rm -rf "$venv"' EXIT
echo "== ros: virtual environment in $venv (cyclonedds, rosbags)"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check cyclonedds rosbags
# a domain of its own, so that no other DDS program on the machine joins in
export ROS_DOMAIN_ID=$(( 100 + $$ % 100 ))
echo "== ros: tests/peer.py (Cyclone DDS against boustro-ros-node, domain $ROS_DOMAIN_ID)"
"$venv/bin/python" crates/ros/tests/peer.py --node "$node" --cli "$BOUSTRO_CLI" --map "$map" --soak 1000
echo "== ros: done in $(( $(date +%s) - t0 )) s"

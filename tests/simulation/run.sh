#!/usr/bin/env bash
# MuJoCo checks of the MJCF output (docs/simulation.md): needs the mujoco package in
# $SOFTBOT_VENV (.ci/run installs it) and a release build of softbot.
set -euo pipefail
cd "$(dirname "$0")/../.."
py="${SOFTBOT_VENV:-/opt/softbot-venv}/bin/python"
"$py" -c "import mujoco, numpy" || { echo "mujoco is missing: $py -m pip install mujoco==4.0.0" >&2; exit 1; }
cargo build --release --locked
"$py" tests/simulation/test_mjcf.py target/release/softbot

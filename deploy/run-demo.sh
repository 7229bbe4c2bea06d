#!/usr/bin/env bash
# Installs what situated needs, builds it, and runs the main job. Until the learning services
# exist, that is the wandering of issue 2: the simulated YAMABICO wanders paper-room under the
# paper's two-level control for 100 branch events, all services as processes over loopback DDS,
# and the results are printed (runs/demo/wander.json, runs/demo/trajectory.png).
#   deploy/run-demo.sh [--workspace W] [--events N] [--seed S] [--out DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
args=("$@")
[[ " ${args[*]} " == *" --workspace "* ]] || args+=(--workspace paper-room)
[[ " ${args[*]} " == *" --out "* ]] || args+=(--out runs/demo)
exec build/release/bin/situated experiment wander "${args[@]}"

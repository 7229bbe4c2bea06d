#!/usr/bin/env bash
# Installs what situated needs, builds it, and runs the main job, every service a process over
# loopback DDS in lock-step:
#   1. the body: the simulated YAMABICO wanders the workspace for 100 branch events
#      (runs/demo/wander/wander.json, trajectory.png: Fig. 3);
#   2. learning (section 5.1, Table 1): the robot wanders on, the Kohonen map and the forward
#      model are trained at 49, 102 and 193 samples, each model tested on 10 travels
#      (runs/demo/learn/learning.json, Figs. 6 and 7 b), the table printed.
# Planning (issue 4) joins here when `situated experiment plan` lands.
#   deploy/run-demo.sh [--workspace W] [--seed S] [--recipe paper|improved]
set -euo pipefail
cd "$(dirname "$0")/.."
workspace=paper-room seed=1 recipe=improved
while [[ $# -gt 0 ]]; do
  case "$1" in
    --workspace) workspace="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --recipe) recipe="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "run-demo.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
bin=build/release/bin
echo "== 1/2 wander: $workspace, 100 events, seed $seed"
"$bin/situated" experiment wander --workspace "$workspace" --seed "$seed" --out runs/demo/wander
echo "== 2/2 learn: $workspace, trials 49,102,193, 10 test travels each, recipe $recipe, seed $seed"
exec "$bin/situated" experiment learn --workspace "$workspace" --seed "$seed" --recipe "$recipe" --out runs/demo/learn

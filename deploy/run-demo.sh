#!/usr/bin/env bash
# Installs what situated needs, builds it, and runs the main job with `situated up`: every
# service a supervised process over loopback DDS in lock-step, then the default scenario:
#   1. learning (section 5.1, Table 1): the robot wanders, the Kohonen map and the forward model
#      are trained at 49, 102 and 193 samples, each model tested on test travels (MSPE, steps);
#   2. planning (sections 4.2-5.2): goals taken from the workspace's true graph, given as the
#      sensory image the robot met there; the robot stops, plans (chaotic steepest descent),
#      executes, and the true graph judges the route;
# results printed, runs/demo/planning.json written; then it keeps serving goals
# (`situated goal --event SEQ --sequence runs/demo/sequence.json`) until Ctrl-C. The robot live:
# http://127.0.0.1:8765/ in a browser (`situated view`; Foxglove: ws://127.0.0.1:8765/).
#   deploy/run-demo.sh [--workspace W] [--seed S] [--recipe paper|improved | --paper-literal] [--serve SECONDS]
#                      [--view PORT]
# --paper-literal: the paper's literal reading for every service (docs/DEFAULTS.md).
set -euo pipefail
cd "$(dirname "$0")/.."
workspace=paper-room seed=1 recipe=(--recipe improved) serve=-1 view=8765
while [[ $# -gt 0 ]]; do
  case "$1" in
    --workspace) workspace="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --recipe) recipe=(--recipe "$2"); shift 2 ;;
    --paper-literal) recipe=(--paper-literal); shift ;;
    --serve) serve="$2"; shift 2 ;;
    --view) view="$2"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "run-demo.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
exec build/release/bin/situated up --workspace "$workspace" --seed "$seed" "${recipe[@]}" --serve "$serve" \
  --run-dir runs/demo --view "$view"

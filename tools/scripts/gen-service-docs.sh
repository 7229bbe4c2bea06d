#!/usr/bin/env bash
# Regenerates the parameter tables of docs/services/<service>.md from the binaries themselves
# (`<service> --print-config`), so the docs list exactly what the code declares.
#   tools/scripts/gen-service-docs.sh [BIN_DIR]     (default build/release/bin)
# The test ServiceDocs.ListEveryParameter fails when a table falls behind the code.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build/release/bin}
for svc in world_simulator sensor_driver branch_detector kohonen_encoder model_trainer situator chaotic_planner; do
  out=docs/services/$svc.md
  summary=$("$bin/$svc" --help | sed -n 1p)  # sed reads it all: no SIGPIPE under pipefail
  {
    echo "# $svc"
    echo
    echo "$summary"
    echo
    echo "Run: \`$svc [--config FILE.yaml] [--domain D] [--namespace NS] [--lockstep] [--log-level L] [--PARAM VALUE ...]\`."
    echo "A config file is YAML with the parameter names below as keys (nested maps or dotted keys);"
    echo "flags override it; \`--print-config\` prints the effective values."
    echo
    echo "| parameter | default | meaning (unit) |"
    echo "|---|---|---|"
    "$bin/$svc" --print-config | sed -E 's/^([^:]+): (.*)  # (.*)$/| `\1` | `\2` | \3 |/'
  } > "$out"
  echo "wrote $out"
done

#!/usr/bin/env bash
# Installs what situated needs, builds the release preset with -Werror and runs the whole test
# suite (unit + integration over loopback DDS), then the same suite under AddressSanitizer +
# UBSan (the asan preset). The README's test command; .ci/run calls it.
#   deploy/run-tests.sh [ctest args...]     e.g. -R wander, -L integration, -LE integration
#   SITUATED_SKIP_ASAN=1 deploy/run-tests.sh   release only
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install-deps.sh
# Every DDS participant of the suite uses the project's loopback config (compiled in), unless
# the caller set CYCLONEDDS_URI deliberately.
cmake --preset release -DSITUATED_WERROR=ON >/dev/null
cmake --build --preset release
ctest --preset release "$@"
if [[ "${SITUATED_SKIP_ASAN:-0}" != "1" ]]; then
  cmake --preset asan -DSITUATED_WERROR=ON -DSITUATED_BUILD_BENCH=OFF >/dev/null
  cmake --build --preset asan
  ctest --preset asan "$@"
fi

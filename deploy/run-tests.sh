#!/usr/bin/env bash
# Installs what situated needs, builds the release preset with -Werror and runs the whole test
# suite (unit + integration over loopback DDS), then the suite under AddressSanitizer + UBSan
# (the asan preset) without the end-to-end tests labelled `e2e` (the report, `situated up`, the
# recovery experiment: the services they run are under the sanitizers in the other integration
# tests, their own CLI code only in the release half; under the sanitizers they took most of
# that half's time; `ctest --preset asan -L e2e` runs them). The README's test command; .ci/run
# calls it. Each half prints its time.
#   deploy/run-tests.sh [ctest args...]     e.g. -R wander, -L integration, -LE integration
#   SITUATED_SKIP_ASAN=1 deploy/run-tests.sh   release only
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$SECONDS
deploy/install-deps.sh
echo "run-tests: dependencies: $((SECONDS - t0)) s"
# Every DDS participant of the suite uses the project's loopback config (compiled in), unless
# the caller set CYCLONEDDS_URI deliberately.
t1=$SECONDS
cmake --preset release -DSITUATED_WERROR=ON >/dev/null
cmake --build --preset release
t_build=$((SECONDS - t1))
ctest --preset release "$@"
echo "run-tests: release half: $((SECONDS - t1)) s (build ${t_build} s, tests $((SECONDS - t1 - t_build)) s)"
if [[ "${SITUATED_SKIP_ASAN:-0}" != "1" ]]; then
  t2=$SECONDS
  cmake --preset asan -DSITUATED_WERROR=ON -DSITUATED_BUILD_BENCH=OFF >/dev/null
  cmake --build --preset asan
  t_build=$((SECONDS - t2))
  ctest --preset asan -LE e2e "$@"
  echo "run-tests: sanitizer half: $((SECONDS - t2)) s (build ${t_build} s, tests $((SECONDS - t2 - t_build)) s)"
fi
echo "run-tests: all: $((SECONDS - t0)) s"

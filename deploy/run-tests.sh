#!/usr/bin/env bash
# Installs what situated needs, builds the release preset with -Werror and runs the whole test
# suite (unit + integration over loopback DDS), then the suite under AddressSanitizer + UBSan
# (the asan preset) without the end-to-end tests labelled `e2e` (the report, `situated up`, the
# recovery experiment: the services they run are under the sanitizers in the other integration
# tests, their own CLI code only in the release half; under the sanitizers they took most of
# that half's time; `ctest --preset asan -L e2e` runs them). Beside both halves, from the
# release build on, the compose check runs on a real Docker engine with the release binaries
# (deploy/docker/check.sh --binaries build/release/bin: mostly waiting on the Debian mirror and
# the engine while the tests compute); its log is build/docker-check.log, printed at the end.
# The README's test command; .ci/run calls it. Each half prints its time.
#   deploy/run-tests.sh [ctest args...]     e.g. -R wander, -L integration, -LE integration
#   SITUATED_SKIP_ASAN=1 deploy/run-tests.sh     release only
#   SITUATED_SKIP_DOCKER=1 deploy/run-tests.sh   no compose check (it needs root)
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$SECONDS
docker_check=1
if [[ "${SITUATED_SKIP_DOCKER:-0}" == "1" ]]; then
  docker_check=0
elif [[ $(id -u) -ne 0 ]]; then
  echo "run-tests: the compose check needs root (dockerd, debootstrap): skipped; SITUATED_SKIP_DOCKER=1 says so quietly"
  docker_check=0
fi
sets=(--build --run --test)
[[ $docker_check -eq 1 ]] && sets+=(--docker)
deploy/install-deps.sh "${sets[@]}"
echo "run-tests: dependencies: $((SECONDS - t0)) s"
# Every DDS participant of the suite uses the project's loopback config (compiled in), unless
# the caller set CYCLONEDDS_URI deliberately.
t1=$SECONDS
cmake --preset release -DSITUATED_WERROR=ON >/dev/null
cmake --build --preset release
t_build=$((SECONDS - t1))

# The compose check in the background; stopped (its own cleanup: compose down, dockerd) if this
# script ends first.
check_pid=""
stop_check() {
  if [[ -n "$check_pid" ]] && kill -0 "$check_pid" 2>/dev/null; then
    kill -TERM "$check_pid" 2>/dev/null || true
    wait "$check_pid" 2>/dev/null || true
  fi
}
trap stop_check EXIT
if [[ $docker_check -eq 1 ]]; then
  t_check=$SECONDS
  deploy/docker/check.sh --binaries build/release/bin --nice 0 >build/docker-check.log 2>&1 &
  check_pid=$!
fi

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
if [[ -n "$check_pid" ]]; then
  rc=0
  wait "$check_pid" || rc=$?
  check_pid=""
  echo "run-tests: compose check (deploy/docker/check.sh, build/docker-check.log):"
  sed 's/^/  /' build/docker-check.log
  own=$(grep -Eo '(passed|failed) in [0-9]+ s' build/docker-check.log | tail -1 || true)
  echo "run-tests: compose check: ${own:-no result} beside the tests (waited for $((SECONDS - t_check)) s after its start), $( [[ $rc -eq 0 ]] && echo passed || echo "FAILED ($rc)")"
  [[ $rc -eq 0 ]] || exit "$rc"
fi
echo "run-tests: all: $((SECONDS - t0)) s"

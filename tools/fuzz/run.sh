#!/usr/bin/env bash
# Fuzzes every parser of outside input with libFuzzer (the targets in tests/fuzz), each for
# SECONDS, and prints a table: runs, coverage, corpus size and findings per target.
#
#   tools/fuzz/run.sh [-t SECONDS] [TARGET...]     SECONDS: 60 by default; TARGET: map_yaml, ...
#
# Builds the fuzz preset (clang, ASan + UBSan; deploy/install-deps.sh --fuzz) in build/fuzz.
# The corpus each target grows is kept in build/fuzz/work/corpus/TARGET and starts from
# tests/fuzz/corpus/TARGET; an input that crashes, leaks, times out (10 s) or allocates beyond
# 2 GiB is written to build/fuzz/work/findings/TARGET/ (emptied when TARGET runs again). Copy
# it to tests/fuzz/regressions/TARGET/ with the fix: CTest runs every regression in every
# build. Exit status 1 if anything was found.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
seconds=60
usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; }
while getopts "t:h" opt; do
  case $opt in
    t) seconds=$OPTARG ;;
    h) usage; exit 0 ;;
    *) usage >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if ! [[ $seconds =~ ^[0-9]+$ ]] || (( seconds < 1 )); then
  echo "run.sh: -t takes a whole number of seconds >= 1, got '$seconds'" >&2
  exit 2
fi
mapfile -t all < <(cd "$root/tests/fuzz" && ls ./*_fuzz.cpp | sed 's|^\./||; s|_fuzz\.cpp$||')
targets=("$@")
(( ${#targets[@]} )) || targets=("${all[@]}")
for t in "${targets[@]}"; do
  [[ -f $root/tests/fuzz/${t}_fuzz.cpp ]] || { echo "run.sh: no fuzz target '$t' (have: ${all[*]})" >&2; exit 2; }
done

cd "$root"
command -v clang++ > /dev/null || { echo "run.sh: no clang++: deploy/install-deps.sh --fuzz installs it" >&2; exit 2; }
mkdir -p build
cmake --preset fuzz > build/fuzz-configure.log 2>&1 || { cat build/fuzz-configure.log >&2; exit 1; }
cmake --build --preset fuzz
work=$root/build/fuzz/work
found=0
printf '\n%-14s %10s %8s %8s %9s\n' target runs cov corpus findings
for t in "${targets[@]}"; do
  rm -rf "$work/findings/$t"  # this run's findings only
  mkdir -p "$work/corpus/$t" "$work/findings/$t" "$work/logs"
  log=$work/logs/$t.log
  echo "fuzzing $t for ${seconds} s ..." >&2
  "$root/build/fuzz/bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/findings/$t/" \
    "$work/corpus/$t" "$root/tests/fuzz/corpus/$t" > "$log" 2>&1 || true
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  n_findings=$(find "$work/findings/$t" -type f | wc -l)
  printf '%-14s %10s %8s %8s %9s\n' "$t" "${runs:-?}" "${cov:-?}" "$(ls "$work/corpus/$t" | wc -l)" "$n_findings"
  if (( n_findings > 0 )); then
    found=1
    grep -m1 -E 'ERROR: |SUMMARY: |terminate called|deadly signal' "$log" | sed 's/^/    /' >&2 || true
  fi
done
echo "logs in $work/logs, findings in $work/findings" >&2
exit $found

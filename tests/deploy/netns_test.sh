#!/usr/bin/env bash
# The seven services on three hosts: network namespaces made here, joined by veth pairs to a
# bridge in a fourth, with addresses assigned here from 192.0.2.0/24 (TEST-NET-1) that exist
# only inside them. Each host's Cyclone DDS config names its interface and the three peers, no
# multicast (tests/deploy/netns-cyclonedds.xml.in).
#   body:     world_simulator, sensor_driver, branch_detector   192.0.2.1
#   learning: kohonen_encoder, model_trainer, situator          192.0.2.2
#   planning: chaotic_planner and `situated scenario`           192.0.2.3
# The scenario runs (lock-step, t-maze, one trial, one goal) while the learning host's link is cut
# for CUT seconds (below the DDS lease) and restored, then degraded (20% loss, 50 ms delay) where
# the kernel has netem: it completes, and the trainer's dataset holds every event once (none
# missing, none dropped; repeats delivered are ignored).
# Usage: tests/deploy/netns_test.sh BIN_DIR SOURCE_DIR   (root; exit 77 = skipped)
#   SITUATED_NETNS_CUT=S   cut the link for S s instead of 4;  SITUATED_NETNS_KEEP=1  keep the logs
set -euo pipefail
BIN=${1:?BIN_DIR}
SRC=${2:?SOURCE_DIR}
DOMAIN=${SITUATED_NETNS_DOMAIN:-89}
CUT=${SITUATED_NETNS_CUT:-4}  # s, the learning host's link down (Cyclone's lease is 10 s)
TAG=$$
HOSTS=(body learn plan)
SW=sw$TAG
PIDS=()
WORK=$(mktemp -d /tmp/situated-netns.XXXXXX)
T0=$(date +%s)
say() { echo "netns: [$(($(date +%s) - T0))s] $*"; }
skip() { echo "netns: skipped: $*"; exit 77; }
die() {
  echo "netns: FAIL: $*" >&2
  shopt -s nullglob
  for f in "$WORK"/*.log; do echo "--- $(basename "$f") (last lines)" >&2; tail -15 "$f" >&2; done
  exit 1
}
ns() { echo "$1$TAG"; }

cleanup() {
  set +e
  for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
  done
  for h in "${HOSTS[@]}"; do ip netns del "$(ns "$h")" 2>/dev/null; done
  ip netns del "$SW" 2>/dev/null
  if [[ -n ${SITUATED_NETNS_KEEP:-} ]]; then echo "netns: logs kept in $WORK"; else rm -rf "$WORK"; fi
}

[[ $(id -u) -eq 0 ]] || skip "needs root to make network namespaces"
command -v ip > /dev/null || skip "no ip (iproute2)"
ip netns add "$SW" 2> /dev/null || skip "cannot make network namespaces here"
trap cleanup EXIT
trap 'exit 143' TERM INT

# The bridge, and one host per namespace on a veth pair to it.
ip -n "$SW" link add br0 type bridge
ip -n "$SW" link set br0 up
for i in 1 2 3; do
  h=$(ns "${HOSTS[$((i - 1))]}")
  ip netns add "$h"
  ip -n "$h" link set lo up
  ip link add "h$TAG$i" type veth peer name "s$TAG$i"
  ip link set "h$TAG$i" netns "$h"
  ip link set "s$TAG$i" netns "$SW"
  ip -n "$h" link set "h$TAG$i" name eth0
  ip -n "$h" addr add "192.0.2.$i/24" dev eth0
  ip -n "$h" link set eth0 up
  ip -n "$SW" link set "s$TAG$i" master br0 up
  sed "s/@INTERFACE@/eth0/" "$SRC/tests/deploy/netns-cyclonedds.xml.in" > "$WORK/$h.xml"
done
say "3 hosts on 192.0.2.0/24"

# run_on HOST NAME ARGS...: a binary of this build on a host, its output in WORK/NAME.log.
run_on() {
  local h
  h=$(ns "$1")
  shift
  local name=$1
  shift
  ip netns exec "$h" env CYCLONEDDS_URI="file://$WORK/$h.xml" SITUATED_DOMAIN="$DOMAIN" SITUATED_LOCKSTEP=1 \
    "$BIN/$name" "$@" > "$WORK/$name.log" 2>&1 &
  PIDS+=($!)
}
service() { local host=$1 name=$2; shift 2; run_on "$host" "$name" --config "$SRC/deploy/config/$name.yaml" "$@"; }
service learn kohonen_encoder --state_dir "$WORK/state/kohonen_encoder"
service learn model_trainer --state_dir "$WORK/state/model_trainer" --train.iterations 3000
service learn situator
service plan chaotic_planner
service body world_simulator --workspace t-maze
service body sensor_driver
service body branch_detector
run_on plan situated scenario --workspace t-maze --trials 49 --tests 1 --goals 1 --serve 0 --wait 120 \
  --status-every 0 --run-dir "$WORK/run"
SCENARIO=${PIDS[-1]}

# wait_for S WHAT CMD...: polls CMD every 0.2 s for S seconds.
wait_for() {
  local until=$(($(date +%s) + $1)) what=$2
  shift 2
  until "$@"; do
    [[ $(date +%s) -lt $until ]] || die "no $what after $(($(date +%s) - T0)) s"
    kill -0 "$SCENARIO" 2> /dev/null || die "the scenario ended before $what"
    sleep 0.2
  done
}
logged() { grep -q "$2" "$WORK/$1.log" 2> /dev/null; }
wait_for 120 "robot moving" logged situated "learn: seed"
say "the services see each other across the hosts; the robot learns"

# The learning host's link cut and restored while the robot wanders.
ip -n "$SW" link set "s${TAG}2" down
say "learning host cut off for $CUT s"
sleep "$CUT"
ip -n "$SW" link set "s${TAG}2" up
say "link restored"
# Then, for the rest of the run, a degraded link (where the kernel has netem).
if tc -n "$SW" qdisc add dev "s${TAG}2" root netem loss 20% delay 50ms 2> /dev/null; then
  say "learning host's link degraded: 20% loss, 50 ms delay"
else
  say "netem is not available in this kernel: the degraded link is not tried"
fi

for _ in $(seq 1 3000); do kill -0 "$SCENARIO" 2> /dev/null || break; sleep 0.2; done
wait "$SCENARIO" && rc=0 || rc=$?
[[ $rc -eq 0 ]] || die "the scenario exited with $rc"
grep -q "goals 1, success rate" "$WORK/situated.log" || die "the scenario printed no planning result"
say "scenario done: $(grep -o "goals 1, success rate [0-9.]*" "$WORK/situated.log" | head -1)"

# Every event in the dataset once: the trainer says so when it stops.
trainer=${PIDS[1]}
kill -TERM "$trainer"
for _ in $(seq 1 100); do kill -0 "$trainer" 2> /dev/null || break; sleep 0.1; done
line=$(grep -o '[0-9]* samples, [0-9]* dropped, [0-9]* repeats ignored, [0-9]* missing' "$WORK/model_trainer.log" | tail -1)
[[ -n "$line" ]] || die "the trainer did not report its dataset at stop"
say "trainer: $line"
[[ "$line" =~ ^([0-9]+)\ samples,\ 0\ dropped,\ [0-9]+\ repeats\ ignored,\ 0\ missing$ ]] || die "the dataset lost or dropped events: $line"
(( BASH_REMATCH[1] >= 49 )) || die "the dataset holds only ${BASH_REMATCH[1]} samples"
say "passed"

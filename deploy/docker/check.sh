#!/usr/bin/env bash
# deploy/docker/check.sh: docker compose for real, on a real Docker engine, on this machine.
#   1. a Docker engine: the running one, else dockerd started here (--bridge=none
#      --iptables=false: host networking only), stopped again at the end;
#   2. the debian:12 base, made with debootstrap when the engine has none (no registry needed);
#   3. the image situated:latest: `docker compose build` (compiles, from the sources), or with
#      --binaries DIR the runtime-base stage plus DIR's eight binaries (deploy/docker/Dockerfile.prebuilt);
#   4. `docker compose up -d` (lock-step) under its own project name and DDS domain; then, from
#      the host: `situated status` lists the seven services ready, the scenario prints its
#      results, `situated echo /plan` gets a plan;
#   5. one container restarted (the model trainer): it rejoins, ready, with the state it kept
#      (its samples and model from the volume), and a goal given afterwards gets a plan;
#   6. `docker compose down -v`: no container, volume or service is left.
# With --security, all of it under DDS Security (`situated security init` in the work
# directory, SITUATED_SECURITY for compose and the host's tools), and a tool without it hears
# no service.
# It stops whatever it started (containers, volumes, dockerd); the images stay, as a cache.
# Usage: deploy/docker/check.sh [--binaries DIR] [--domain N] [--compose CMD] [--nice N] [--security] [--help]
#   --binaries DIR  use these binaries (a Debian 12 release build, e.g. build/release/bin)
#                   instead of compiling them in the image; also the host's situated tool
#   --domain N      the DDS domain of the check (default 88, or $SITUATED_CHECK_DOMAIN)
#   --compose CMD   "docker compose" or "docker-compose" (default: the first that works)
#   --nice N        niceness of dockerd (so of the containers), debootstrap and the builds
#                   (default 15: the machine stays responsive; 0 beside other CPU-bound work)
#   --security      run it under DDS Security
# Needs root (dockerd, debootstrap); installs the engine with deploy/install-deps.sh --docker
# if it is missing. Exits non-zero, naming the step, on the first failure.
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BINARIES=""
DOMAIN=${SITUATED_CHECK_DOMAIN:-88}
COMPOSE_CMD=""
NICE=15
SECURITY=0
PROJECT=situated-check
BINS=(situated world_simulator sensor_driver branch_detector kohonen_encoder model_trainer situator chaotic_planner)
SERVICES=(world_simulator sensor_driver branch_detector kohonen_encoder model_trainer situator chaotic_planner)

usage() { sed -n '2,27p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --binaries) BINARIES=${2:?--binaries: a directory}; shift 2 ;;
    --domain) DOMAIN=${2:?--domain: a number}; shift 2 ;;
    --compose) COMPOSE_CMD=${2:?--compose: a command}; shift 2 ;;
    --nice) NICE=${2:?--nice: a number}; shift 2 ;;
    --security) SECURITY=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "check.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[[ "$DOMAIN" =~ ^[0-9]+$ ]] || { echo "check.sh: --domain: '$DOMAIN' is not a number" >&2; exit 2; }
[[ "$NICE" =~ ^-?[0-9]+$ ]] || { echo "check.sh: --nice: '$NICE' is not a number" >&2; exit 2; }
if [[ -n "$BINARIES" ]]; then
  BINARIES=$(cd "$BINARIES" 2>/dev/null && pwd) || { echo "check.sh: --binaries: no directory $BINARIES" >&2; exit 2; }
  for b in "${BINS[@]}"; do
    [[ -x "$BINARIES/$b" ]] || { echo "check.sh: --binaries: no $BINARIES/$b" >&2; exit 2; }
  done
fi

T0=$(date +%s)
WORK=$(mktemp -d /tmp/situated-check.XXXXXX)
DOCKERD_PID=""
UP=0
PASSED=0
step() { echo "check: [$(($(date +%s) - T0))s] $*"; }
ok() { PASSED=$((PASSED + 1)); step "ok: $*"; }
die() { echo "check: FAIL: $*" >&2; exit 1; }

cleanup() {
  local rc=$?
  set +e
  if [[ $UP -eq 1 ]]; then
    if [[ $rc -ne 0 ]]; then
      echo "check: the containers' last log lines:" >&2
      $COMPOSE logs --no-color --tail 30 >&2 2>&1
    fi
    $COMPOSE down -v --remove-orphans >/dev/null 2>&1
  fi
  if [[ -n "$DOCKERD_PID" ]]; then
    kill "$DOCKERD_PID" 2>/dev/null
    for _ in $(seq 1 100); do kill -0 "$DOCKERD_PID" 2>/dev/null || break; sleep 0.2; done
    kill -0 "$DOCKERD_PID" 2>/dev/null && echo "check: dockerd $DOCKERD_PID did not stop" >&2
  fi
  rm -rf "$WORK"
  echo "check: $([[ $rc -eq 0 ]] && echo passed || echo failed) in $(($(date +%s) - T0)) s"
  echo "check: $PASSED passed, $([[ $rc -eq 0 ]] && echo 0 || echo 1) failed"
  exit $rc
}
trap cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT

# --- 1. the engine --------------------------------------------------------------------------
if ! command -v dockerd >/dev/null || ! command -v debootstrap >/dev/null || ! command -v docker >/dev/null; then
  step "installing the Docker engine (deploy/install-deps.sh --docker)"
  "$REPO/deploy/install-deps.sh" --docker
fi
if docker info >/dev/null 2>&1; then
  step "a Docker engine runs already: using it"
else
  step "starting dockerd --bridge=none --iptables=false (log $WORK/dockerd.log)"
  nice -n "$NICE" dockerd --bridge=none --iptables=false >"$WORK/dockerd.log" 2>&1 &
  DOCKERD_PID=$!
  for _ in $(seq 1 150); do docker info >/dev/null 2>&1 && break; kill -0 "$DOCKERD_PID" 2>/dev/null || break; sleep 0.2; done
  docker info >/dev/null 2>&1 || { tail -20 "$WORK/dockerd.log" >&2; DOCKERD_PID=""; die "dockerd did not come up"; }
fi
# Without the buildx plugin a current docker CLI refuses to build with BuildKit: the classic
# builder then (what docker-compose 1.29 uses anyway; the Dockerfile works with both).
if ! docker buildx version >/dev/null 2>&1; then export DOCKER_BUILDKIT=0 COMPOSE_DOCKER_CLI_BUILD=0; fi
if [[ -z "$COMPOSE_CMD" ]]; then
  if docker compose version >/dev/null 2>&1; then COMPOSE_CMD="docker compose"
  elif command -v docker-compose >/dev/null; then COMPOSE_CMD="docker-compose"
  else die "neither docker compose nor docker-compose"; fi
fi
COMPOSE="$COMPOSE_CMD --project-directory $REPO -f $REPO/docker-compose.yml -p $PROJECT"
export SITUATED_DOMAIN=$DOMAIN SITUATED_LOCKSTEP=1
# The view container listens here on the host (not the default 8765, which a user may be using).
export SITUATED_VIEW_PORT=${SITUATED_CHECK_VIEW_PORT:-18088}
step "engine $(docker version --format '{{.Server.Version}}'), $($COMPOSE_CMD version --short 2>/dev/null || echo "$COMPOSE_CMD"), domain $DOMAIN"

# The host's situated tool: the binaries' own, else the build tree's, else the image's (host network).
if [[ -n "$BINARIES" ]]; then HOST_SITUATED=("$BINARIES/situated")
elif [[ -x "$REPO/build/release/bin/situated" ]]; then HOST_SITUATED=("$REPO/build/release/bin/situated")
else HOST_SITUATED=(docker run --rm --init --network host situated:latest situated); fi
situated() { "${HOST_SITUATED[@]}" "$@"; }
if [[ "$SECURITY" == 1 ]]; then
  situated security init "$WORK/sec" >"$WORK/security.log" 2>&1 || { cat "$WORK/security.log" >&2; die "situated security init"; }
  export SITUATED_SECURITY="$WORK/sec"
  step "DDS Security: identities in $SITUATED_SECURITY"
fi

# no_service: `situated status` hears no service on the domain (its exit status 1).
no_service() {
  local rc=0
  status_out=$(situated status --domain "$DOMAIN" --wait "$1" 2>&1) || rc=$?
  [[ $rc -eq 1 ]]
}
# Nothing of ours may be on the domain already (another check, or services left behind).
no_service 1.5 || die "services run on domain $DOMAIN already (pick --domain):"$'\n'"$status_out"

# --- 2. the base image ------------------------------------------------------------------------
if docker image inspect debian:12 >/dev/null 2>&1; then
  step "debian:12 is there"
else
  step "making debian:12 with debootstrap --variant=minbase bookworm"
  nice -n "$NICE" debootstrap --variant=minbase bookworm "$WORK/rootfs" http://deb.debian.org/debian >"$WORK/debootstrap.log" 2>&1 \
    || { tail -20 "$WORK/debootstrap.log" >&2; die "debootstrap"; }
  rm -rf "$WORK"/rootfs/var/cache/apt/archives/*.deb "$WORK"/rootfs/var/lib/apt/lists/*
  tar -C "$WORK/rootfs" -c . | docker import - debian:12 >/dev/null
  rm -rf "$WORK/rootfs"
fi

# --- 3. the image -----------------------------------------------------------------------------
if [[ -n "$BINARIES" ]]; then
  step "building situated:runtime-base, then situated:latest with the binaries of $BINARIES"
  nice -n "$NICE" docker build -q --network host -f "$REPO/deploy/docker/Dockerfile" --target runtime-base \
    -t situated:runtime-base "$REPO" >"$WORK/build.log" 2>&1 || { tail -30 "$WORK/build.log" >&2; die "docker build runtime-base"; }
  mkdir "$WORK/bin"
  for b in "${BINS[@]}"; do cp "$BINARIES/$b" "$WORK/bin/"; done
  strip "$WORK"/bin/* 2>/dev/null || true
  nice -n "$NICE" docker build -q --network host -f "$REPO/deploy/docker/Dockerfile.prebuilt" -t situated:latest "$WORK/bin" >>"$WORK/build.log" 2>&1 \
    || { tail -30 "$WORK/build.log" >&2; die "docker build Dockerfile.prebuilt"; }
else
  step "$COMPOSE_CMD build (compiles the services in the image)"
  nice -n "$NICE" $COMPOSE build >"$WORK/build.log" 2>&1 || { tail -30 "$WORK/build.log" >&2; die "$COMPOSE_CMD build"; }
fi
ok "image situated:latest, $(docker image inspect situated:latest --format '{{.Size}}' | awk '{printf "%.0f MB", $1 / 1e6}')"

# --- 4. up ------------------------------------------------------------------------------------
step "$COMPOSE_CMD up -d"
UP=1
$COMPOSE up -d >"$WORK/up.log" 2>&1 || { cat "$WORK/up.log" >&2; die "$COMPOSE_CMD up -d"; }

# logs SERVICE: its log so far, in $WORK/SERVICE.log (grep the file: `... | grep -q` under
# pipefail fails when grep stops reading early).
logs() { $COMPOSE logs --no-color "$1" >"$WORK/$1.log" 2>&1 || true; }
count_in() { grep -c -- "$2" "$WORK/$1.log" || true; }

# wait_for SECONDS WHAT COMMAND...: until COMMAND succeeds.
wait_for() {
  local seconds=$1 what=$2; shift 2
  local until=$(($(date +%s) + seconds))
  until "$@"; do
    [[ $(date +%s) -lt $until ]] || die "$what: not within $seconds s"
    sleep 2
  done
}
seven_ready() {
  local out
  out=$(situated status --domain "$DOMAIN" --wait 2 2>&1) || return 1
  [[ $(grep -c " ready " <<<"$out") -eq 7 ]] || return 1
  echo "$out"
}
wait_for 180 "situated status: 7 services ready" seven_ready >"$WORK/status.txt"
ok "situated status on the host: 7 services ready"
cat "$WORK/status.txt"
if [[ "$SECURITY" == 1 ]]; then
  stranger_rc=0
  SITUATED_SECURITY= situated status --domain "$DOMAIN" --wait 5 >"$WORK/stranger.txt" 2>&1 || stranger_rc=$?
  [[ $stranger_rc -ne 0 ]] || die "a situated status without DDS Security heard the services: $(cat "$WORK/stranger.txt")"
  ok "a situated status without DDS Security hears no service"
fi

scenario_done() {
  local state
  state=$(docker inspect -f '{{.State.Status}} {{.State.ExitCode}}' "$($COMPOSE ps -q scenario)" 2>/dev/null || echo gone)
  logs scenario
  [[ "$state" == running* ]] || die "the scenario container is $state:"$'\n'"$(tail -30 "$WORK/scenario.log")"
  [[ $(count_in scenario "scenario: serving goals") -gt 0 ]]
}
wait_for 900 "the scenario's results" scenario_done
grep -E "trial [0-9]: [0-9]+ samples|goal [0-9]+:|success rate" "$WORK/scenario.log" | sed 's/^/  /'
[[ $(count_in scenario "goals 3, success rate") -gt 0 ]] || die "the scenario printed no results of its 3 goals"
for f in planning.json sequence.json graph.json; do
  $COMPOSE exec -T scenario test -s "/situated/results/$f" || die "no /situated/results/$f in the results volume"
done
ok "the scenario printed its results and wrote them to the volume"

# The view container: its page and the workspace it draws, on the host's loopback.
VIEW_PORT=$SITUATED_VIEW_PORT
fetch() { python3 -c 'import sys, urllib.request; sys.stdout.write(urllib.request.urlopen(sys.argv[1], timeout=5).read().decode())' "$1"; }
view_up() { fetch "http://127.0.0.1:$VIEW_PORT/" 2>/dev/null | grep -q "<title>situated view</title>"; }
wait_for 60 "the view's page on port $VIEW_PORT" view_up
fetch "http://127.0.0.1:$VIEW_PORT/map.json" | grep -q '"resolution"' || die "the view serves no /map.json"
ok "the view serves its page and the workspace at http://127.0.0.1:$VIEW_PORT/"

plan=$(situated echo /plan --domain "$DOMAIN" --count 1 --timeout 30 2>/dev/null) || die "situated echo /plan: no plan"
ok "situated echo /plan on the host: $(cut -c1-160 <<<"$plan")"

# --- 5. a restart ----------------------------------------------------------------------------
logs model_trainer
before=$(count_in model_trainer "state in /situated/state")
step "$COMPOSE_CMD restart model_trainer"
$COMPOSE restart model_trainer >/dev/null 2>&1 || die "$COMPOSE_CMD restart model_trainer"
restored() {
  logs model_trainer
  [[ $(count_in model_trainer "state in /situated/state") -gt $before ]] || return 1
  # the restarted trainer's: its samples and its model from the volume
  grep "state in /situated/state" "$WORK/model_trainer.log" | tail -1 >"$WORK/restored.txt"
  grep -Eq ": (19[3-9]|[2-9][0-9]{2,}|[0-9]{4,}) samples, model v" "$WORK/restored.txt"
}
wait_for 60 "the restarted model trainer's state" restored
ok "the model trainer restarted with its state: $(sed 's/.*state in/state in/' "$WORK/restored.txt" | cut -c1-200)"
wait_for 60 "situated status: 7 services ready after the restart" seven_ready >"$WORK/status.txt"
grep model_trainer "$WORK/status.txt"
model=$(situated echo /model --domain "$DOMAIN" --count 1 --timeout 30 2>/dev/null) || die "no /model after the restart"
[[ "$model" == *'"samples":193'* ]] || die "the restarted trainer's model is not the one of 193 samples: $(cut -c1-200 <<<"$model")"
ok "status: 7 ready again; /model: the model of 193 samples, as before the restart"
# A goal after the restart: one of the robot's own events, from the results volume.
event=$($COMPOSE exec -T scenario sh -c 'grep -o "\"seq\":[0-9]*" /situated/results/sequence.json | sed -n 150p | cut -d: -f2')
[[ -n "$event" ]] || die "no event 150 in the scenario's sequence.json"
logs scenario
plans_before=$(count_in scenario "scenario: plan ")
$COMPOSE run --rm -T situated goal --event "$event" --sequence /situated/results/sequence.json >"$WORK/goal.txt" 2>&1 \
  || { cat "$WORK/goal.txt" >&2; die "situated goal --event $event"; }
new_plan() { logs scenario; [[ $(count_in scenario "scenario: plan ") -gt $plans_before ]]; }
wait_for 120 "a plan for the goal given after the restart" new_plan
ok "goal --event $event after the restart: $(grep "scenario: plan " "$WORK/scenario.log" | tail -1 | sed 's/.*scenario: //')"

# --- 6. down ----------------------------------------------------------------------------------
step "$COMPOSE_CMD down -v"
$COMPOSE down -v --remove-orphans >"$WORK/down.log" 2>&1 || { cat "$WORK/down.log" >&2; die "$COMPOSE_CMD down"; }
UP=0
left=$(docker ps -aq --filter "label=com.docker.compose.project=$PROJECT")
[[ -z "$left" ]] || die "containers left after down: $left"
vols=$(docker volume ls -q --filter "label=com.docker.compose.project=$PROJECT")
[[ -z "$vols" ]] || die "volumes left after down: $vols"
no_service 3 || die "services still on domain $DOMAIN:"$'\n'"$status_out"
ok "nothing left: no container, no volume, no service on domain $DOMAIN"

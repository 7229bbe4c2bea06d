#!/usr/bin/env bash
# Checks the Docker deployment without a Docker engine (deploy/docker/check.sh runs it for real):
#   1. docker-compose.yml is valid: `docker-compose config` when docker-compose is installed,
#      else a YAML parse with /usr/bin/python3 + python3-yaml, else skipped (with a message);
#   2. every compose service that runs with --config runs /situated/bin/<service> with
#      /situated/deploy/config/<service>.yaml, and that file exists, restarts unless-stopped and
#      has a health check `situated status --service <service>`; a service without --config runs
#      the situated tool and is not restarted (the one-shot scenario, tools in a profile), but
#      for the live view (`situated view`), which restarts unless-stopped;
#      every host path mounted from ./ exists; every deploy/config/*.yaml has a compose service;
#   3. each deploy/config/<service>.yaml loads: `<service> --config FILE --print-config` exits 0
#      and prints exactly the parameters and values of the file, and the file holds every
#      parameter the binary has (the key set of `<service> --print-config`);
#   4. the configs are the robot of `situated up` (so the compose scenario is up's): every
#      parameter `situated up --print-services` gives a service has that value in its file
#      (state_dir aside, the workspace by name).
# Usage: tests/deploy/compose_test.sh BIN_DIR [REPO_DIR]   (REPO_DIR: default, this script's ../..)
# Exits non-zero on any failure.
set -uo pipefail

if [[ $# -lt 1 ]]; then
  echo "usage: $0 BIN_DIR [REPO_DIR]" >&2
  exit 2
fi
BIN_DIR=$(cd "$1" && pwd) || { echo "FAIL: no bin dir $1" >&2; exit 2; }
REPO_DIR=${2:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}
COMPOSE="$REPO_DIR/docker-compose.yml"
CONFIG_DIR="$REPO_DIR/deploy/config"
PY=${COMPOSE_TEST_PYTHON:-/usr/bin/python3}  # override only to test the fallbacks

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok:   $*"; }

[[ -f "$COMPOSE" ]] || { echo "FAIL: no $COMPOSE"; exit 1; }
[[ -d "$CONFIG_DIR" ]] || { echo "FAIL: no $CONFIG_DIR"; exit 1; }

have_pyyaml=0
if [[ -x "$PY" ]] && "$PY" -c 'import yaml' 2>/dev/null; then have_pyyaml=1; fi

# --- 1. the compose file is valid -------------------------------------------------------------
if command -v docker-compose >/dev/null 2>&1; then
  if out=$(cd "$REPO_DIR" && docker-compose -f "$COMPOSE" config -q 2>&1); then
    pass "docker-compose config ($(docker-compose version --short 2>/dev/null || echo '?'))"
  else
    fail "docker-compose config: $out"
  fi
elif [[ $have_pyyaml -eq 1 ]]; then
  if out=$("$PY" -c 'import sys, yaml; d = yaml.safe_load(open(sys.argv[1])); assert isinstance(d.get("services"), dict) and d["services"], "no services"' "$COMPOSE" 2>&1); then
    pass "YAML parse of docker-compose.yml (python3-yaml; docker-compose not installed: schema not checked)"
  else
    fail "YAML parse of docker-compose.yml: $out"
  fi
else
  echo "skip: neither docker-compose nor /usr/bin/python3 with python3-yaml: docker-compose.yml not validated"
fi

if [[ $failures -gt 0 ]]; then
  echo "compose_test: docker-compose.yml is not valid; nothing else checked"
  exit 1
fi

# --- 2. compose services <-> deploy/config ----------------------------------------------------
# Lines "name|config-path-or-empty|binary|in-a-profile(0/1)" for every service.
services_tsv=""
if [[ $have_pyyaml -eq 1 ]]; then
  if ! services_tsv=$("$PY" - "$COMPOSE" "$REPO_DIR" <<'PYEOF'
import os, shlex, sys, yaml
compose, repo = sys.argv[1], sys.argv[2]
doc = yaml.safe_load(open(compose))
bad = False
def err(msg):
    global bad
    print(msg, file=sys.stderr)
    bad = True
for name, svc in doc["services"].items():
    cmd = svc.get("command", [])
    if isinstance(cmd, str):
        cmd = shlex.split(cmd)
    entry = svc.get("entrypoint", [])
    if isinstance(entry, str):
        entry = shlex.split(entry)
    cfg = cmd[cmd.index("--config") + 1] if "--config" in cmd and cmd.index("--config") + 1 < len(cmd) else ""
    binary = (entry or cmd or [""])[0]
    print(f"{name}|{cfg}|{binary}|{1 if svc.get('profiles') else 0}")
    restart = str(svc.get("restart", "no"))
    test = (svc.get("healthcheck") or {}).get("test", [])
    if cfg:
        if restart != "unless-stopped":
            err(f"service {name}: restart {restart}, expected unless-stopped")
        if test[:5] != ["CMD", "situated", "status", "--service", name]:
            err(f"service {name}: health check {test}, expected CMD situated status --service {name} ...")
    else:
        if binary != "/situated/bin/situated":
            err(f"service {name}: no --config and runs {binary}, not the situated tool")
        # the live view is a server of the situated tool: restarted like a service
        expected = "unless-stopped" if cmd[1:2] == ["view"] else "no"
        if restart != expected:
            err(f"service {name}: the situated tool's {' '.join(cmd[1:2])} with restart {restart}, expected \"{expected}\"")
    if svc.get("network_mode") != "host":
        err(f"service {name}: network_mode {svc.get('network_mode')}, expected host (DDS on the host's loopback)")
    for v in svc.get("volumes", []):
        src = v.split(":")[0] if isinstance(v, str) else str(v.get("source", ""))
        if src.startswith("./") and not os.path.exists(os.path.join(repo, src)):
            err(f"service {name}: mounted host path {src} does not exist")
    build = svc.get("build")
    if isinstance(build, dict):
        df = os.path.join(repo, build.get("context", "."), build.get("dockerfile", "Dockerfile"))
        if not os.path.isfile(df):
            err(f"service {name}: no Dockerfile {df}")
        if build.get("network") != "host":
            err(f"service {name}: build.network {build.get('network')}, expected host (apt in the build)")
sys.exit(1 if bad else 0)
PYEOF
  ); then
    fail "compose volumes or Dockerfile (see above)"
  fi
else
  # No YAML parser: service names are the two-space keys of the top-level services: block,
  # each with the --config path on its command line.
  services_tsv=$(awk '
    /^[^ #]/ { in_s = ($0 ~ /^services:/) }
    in_s && /^  [A-Za-z0-9_.-]+:[[:space:]]*$/ { if (n) print n "|" c "|" b "|" p; n = $1; sub(":", "", n); c = ""; b = ""; p = 0 }
    in_s && n && /profiles:/ { p = 1 }
    in_s && n && /(command|entrypoint):/ {
      line = $0; gsub(/[\[\]",]/, " ", line); k = split(line, w, /[[:space:]]+/)
      for (i = 1; i <= k; i++) {
        if (w[i] == "entrypoint:") { b = w[i + 1]; e = 1 }
        if (w[i] == "command:" && !e) b = w[i + 1]
        if (w[i] == "--config") c = w[i + 1]
      }
    }
    in_s && /^  [A-Za-z0-9_.-]+:[[:space:]]*$/ { e = 0 }
    END { if (n) print n "|" c "|" b "|" p }' "$COMPOSE")
  echo "note: no python3-yaml: compose services read with awk"
fi

if [[ -z "$services_tsv" ]]; then
  fail "no services found in docker-compose.yml"
fi

declare -A in_compose=()
while IFS='|' read -r name cfg binary profiled; do
  [[ -n "$name" ]] || continue
  if [[ -z "$cfg" ]]; then
    if [[ "$binary" == */situated ]]; then
      pass "service $name: the situated tool$([[ "$profiled" == 1 ]] && echo ' in a profile'), no config needed"
    else
      fail "service $name: no --config on its command and it does not run the situated tool"
    fi
    continue
  fi
  in_compose[$name]=1
  [[ "$cfg" == "/situated/deploy/config/$name.yaml" ]] \
    || fail "service $name: --config $cfg, expected /situated/deploy/config/$name.yaml"
  [[ "$binary" == "/situated/bin/$name" ]] \
    || fail "service $name: runs $binary, expected /situated/bin/$name"
  if [[ -f "$CONFIG_DIR/$name.yaml" ]]; then
    pass "service $name: deploy/config/$name.yaml exists"
  else
    fail "service $name: no deploy/config/$name.yaml"
  fi
done <<<"$services_tsv"

# --- 3. each config file loads and holds every parameter --------------------------------------
# "key=value" per parameter line, sorted: comments and blank lines dropped, the trailing
# "  # meaning" dropped, a quoted empty string ("" or '') taken as empty.
normalise() {
  sed -E -e '/^[[:space:]]*(#|$)/d' -e 's/[[:space:]]+#.*$//' -e 's/[[:space:]]+$//' \
    -e 's/^([^:]+):[[:space:]]*/\1=/' -e 's/=""$/=/' -e "s/=''\$/=/" | sort
}

shopt -s nullglob
configs=("$CONFIG_DIR"/*.yaml)
[[ ${#configs[@]} -gt 0 ]] || fail "no deploy/config/*.yaml"
for f in "${configs[@]}"; do
  svc=$(basename "$f" .yaml)
  [[ -n "${in_compose[$svc]:-}" ]] || fail "deploy/config/$svc.yaml: no compose service $svc runs it"
  exe="$BIN_DIR/$svc"
  if [[ ! -x "$exe" ]]; then
    fail "deploy/config/$svc.yaml: no binary $exe"
    continue
  fi
  if ! loaded=$("$exe" --config "$f" --print-config 2>&1); then
    fail "deploy/config/$svc.yaml does not load: $loaded"
    continue
  fi
  if ! defaults=$("$exe" --print-config 2>&1); then
    fail "$svc --print-config: $defaults"
    continue
  fi
  file_kv=$(normalise <"$f")
  if d=$(diff <(echo "$file_kv") <(echo "$loaded" | normalise)); then
    pass "deploy/config/$svc.yaml loads and prints the same ($(echo "$file_kv" | wc -l) parameters)"
  else
    fail "deploy/config/$svc.yaml: --print-config differs from the file (< file, > printed):"$'\n'"$d"
  fi
  if d=$(diff <(echo "$file_kv" | cut -d= -f1) <(echo "$defaults" | normalise | cut -d= -f1)); then
    pass "deploy/config/$svc.yaml has every parameter of $svc"
  else
    fail "deploy/config/$svc.yaml: parameters differ from $svc --print-config (< file, > binary):"$'\n'"$d"
  fi
done

# --- 4. the configs are the robot of `situated up` ----------------------------------------------
# `situated up --print-services`: "NAME --param value ..." per service; each value must be the
# file's (numbers compared as numbers: 0.000000 is 0), state_dir aside (a path of the run
# directory there, of the volume here), the workspace by name.
if [[ ! -x "$BIN_DIR/situated" ]]; then
  fail "no $BIN_DIR/situated: the configs are not compared with situated up"
elif ! up_services=$(cd "$REPO_DIR" && "$BIN_DIR/situated" up --print-services 2>&1); then
  fail "situated up --print-services: $up_services"
else
  while read -r svc args; do
    [[ -n "$svc" ]] || continue
    f="$CONFIG_DIR/$svc.yaml"
    if [[ ! -f "$f" ]]; then
      fail "situated up starts $svc, which has no deploy/config/$svc.yaml"
      continue
    fi
    printed=$("$BIN_DIR/$svc" --config "$f" --print-config 2>&1 | normalise)
    read -r -a words <<<"$args"
    mismatched=0
    for ((i = 0; i + 1 < ${#words[@]}; i += 2)); do
      key=${words[i]#--}
      want=${words[i + 1]}
      [[ "$want" == '""' ]] && want=""
      [[ "$key" == state_dir ]] && continue
      have=$(grep -m1 "^$key=" <<<"$printed" | cut -d= -f2-)
      if [[ "$key" == workspace ]]; then
        want=$(basename "$want"); want=${want%%.*}
      fi
      if [[ "$have" == "$want" ]] || { [[ "$have" =~ ^-?[0-9.eE+-]+$ && "$want" =~ ^-?[0-9.eE+-]+$ ]] &&
                                          awk -v a="$have" -v b="$want" 'BEGIN { exit !(a + 0 == b + 0) }'; }; then
        continue
      fi
      fail "deploy/config/$svc.yaml: $key is '$have', situated up starts $svc with '$want'"
      mismatched=1
    done
    [[ $mismatched -eq 0 ]] && pass "deploy/config/$svc.yaml: every parameter situated up gives $svc"
  done <<<"$up_services"
fi

if [[ $failures -gt 0 ]]; then
  echo "compose_test: $failures failure(s)"
  exit 1
fi
echo "compose_test: all checks passed"

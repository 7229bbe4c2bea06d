#!/usr/bin/env bash
# Installs every Debian 12 package situated needs to build, test and run.
# Idempotent: packages already present are left alone. Run as root (or with sudo).
#   deploy/install-deps.sh            build + run + test dependencies
#   deploy/install-deps.sh --bench    also the benchmark peers (libtorch-dev, large)
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev
  libprotobuf-dev protobuf-compiler
  libspdlog-dev libfmt-dev
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libpng-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib python3-numpy
  iproute2 procps
  docker-compose            # lints docker-compose.yml in the tests (no engine is needed)
  nodejs npm                # tools/mcap-check: the reference MCAP reader (@mcap/core) in the tests
)
if [[ "${1:-}" == "--bench" ]]; then
  PACKAGES+=(libtorch-dev)
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  # A nodejs that bundles npm (NodeSource's) conflicts with Debian's npm package: an npm
  # command is enough.
  if [[ "$p" == npm ]] && command -v npm >/dev/null; then continue; fi
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
else
  echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
  echo "install-deps: done"
fi

# The node packages of tools/mcap-check, exactly as package-lock.json pins them (as the
# invoking user, not root). npm ci again only when the lock file changed since the last one.
MCAP_CHECK="$(cd "$(dirname "$0")/.." && pwd)/tools/mcap-check"
if [[ ! -f "$MCAP_CHECK/node_modules/.package-lock.json" ||
      "$MCAP_CHECK/package-lock.json" -nt "$MCAP_CHECK/node_modules/.package-lock.json" ]]; then
  echo "install-deps: npm ci in tools/mcap-check"
  (cd "$MCAP_CHECK" && npm ci --no-audit --no-fund --loglevel=error)
else
  echo "install-deps: tools/mcap-check node packages up to date"
fi

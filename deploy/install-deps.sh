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
)
if [[ "${1:-}" == "--bench" ]]; then
  PACKAGES+=(libtorch-dev)
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"

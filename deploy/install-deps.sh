#!/usr/bin/env bash
# Installs the Debian 12 packages situated needs, by sets. Idempotent: packages already present
# are left alone. Run as root (or with sudo).
#   deploy/install-deps.sh                 build + run + test (what the README's commands need)
#   deploy/install-deps.sh --bench         the same and the benchmark peers (libtorch-dev, large)
#   deploy/install-deps.sh --build --run   only the sets named:
#     --build    compile the services and the situated tool (compilers, CMake, -dev packages)
#     --run      run them (the shared libraries only: the runtime Docker image)
#     --test     build and run the tests and benchmarks (GoogleTest, Google Benchmark, matplotlib,
#                docker-compose for the compose lint, Node.js and the npm packages of
#                tools/mcap-check and tools/view-check, Chromium for the page test, openssl
#                for `situated security init`)
#     --bench    the benchmark peers (libtorch-dev)
#     --docker   a Docker engine for deploy/docker/check.sh (docker.io, debootstrap, docker-compose)
#     --fuzz     clang and libFuzzer for tools/fuzz/run.sh
set -euo pipefail

BUILD=(
  build-essential cmake ninja-build pkg-config git
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev
  libprotobuf-dev protobuf-compiler
  libspdlog-dev libfmt-dev
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libpng-dev zlib1g-dev
  libwebsocketpp-dev libasio-dev   # situated view (header-only: nothing at run time)
)
# What the binaries link against (ldd of build/release/bin/*), nothing else.
RUN=(
  libddsc0debian
  libprotobuf32
  libspdlog1.10 libfmt9
  libyaml-cpp0.7
  libpng16-16 zlib1g
)
TEST=(
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib python3-numpy
  iproute2 procps
  docker-compose            # lints docker-compose.yml in the tests (no engine is needed)
  nodejs npm                # the reference MCAP reader (tools/mcap-check) and Foxglove client (tools/view-check)
  chromium                  # headless, loads situated view's page in the tests (tools/view-check/page.js)
  openssl                   # `situated security init` and the DDS Security tests
)
BENCH=(libtorch-dev)
DOCKER=(docker.io debootstrap docker-compose)
FUZZ=(clang)

want_build=0 want_run=0 want_test=0 want_bench=0 want_docker=0 want_fuzz=0 named=0
for arg in "$@"; do
  case "$arg" in
    --build) want_build=1 named=1 ;;
    --run) want_run=1 named=1 ;;
    --test) want_test=1 named=1 ;;
    --bench) want_bench=1 ;;
    --docker) want_docker=1 named=1 ;;
    --fuzz) want_fuzz=1 named=1 ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "install-deps: unknown option '$arg' (--build, --run, --test, --bench, --docker, --fuzz, --help)" >&2; exit 2 ;;
  esac
done
if [[ $named -eq 0 ]]; then want_build=1 want_run=1 want_test=1; fi

PACKAGES=()
[[ $want_build -eq 1 ]] && PACKAGES+=("${BUILD[@]}")
[[ $want_run -eq 1 ]] && PACKAGES+=("${RUN[@]}")
[[ $want_test -eq 1 ]] && PACKAGES+=("${TEST[@]}")
[[ $want_bench -eq 1 ]] && PACKAGES+=("${BENCH[@]}")
[[ $want_docker -eq 1 ]] && PACKAGES+=("${DOCKER[@]}")
[[ $want_fuzz -eq 1 ]] && PACKAGES+=("${FUZZ[@]}")

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  # A nodejs that bundles npm (NodeSource's) conflicts with Debian's npm package: an npm
  # command is enough.
  if [[ "$p" == npm ]] && command -v npm >/dev/null; then continue; fi
  if [[ " ${missing[*]} " == *" $p "* ]]; then continue; fi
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

[[ $want_test -eq 1 ]] || exit 0
# The node packages of tools/mcap-check and tools/view-check, exactly as their package-lock.json
# pin them (as the invoking user, not root). npm ci again only when a lock file changed since
# the last one.
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
for dir in "$ROOT/tools/mcap-check" "$ROOT/tools/view-check"; do
  name="tools/$(basename "$dir")"
  if [[ ! -f "$dir/node_modules/.package-lock.json" ||
        "$dir/package-lock.json" -nt "$dir/node_modules/.package-lock.json" ]]; then
    echo "install-deps: npm ci in $name"
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
  else
    echo "install-deps: $name node packages up to date"
  fi
done

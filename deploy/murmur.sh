#!/usr/bin/env bash
# murmur's one entry point: set-up (Debian packages), build, run, test.
#   bash deploy/murmur.sh setup    install missing Debian packages (as root), nothing else
#   bash deploy/murmur.sh build    setup + configure + build (Release) into build/, tests included
#   bash deploy/murmur.sh run      setup + build the programs only + the default scenario with the live monitor
#   bash deploy/murmur.sh test     build + the test tools (node, @mcap/core) + the whole test suite through ctest
# Extra arguments after `run` go to murmur_launch (e.g. --set team.robots=5).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${MURMUR_BUILD_DIR:-$ROOT/build}"
JOBS="${MURMUR_JOBS:-$(nproc)}"

# Every Debian package murmur needs to build, test and run.
PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen
  libeigen3-dev libspdlog-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libtinyxml2-dev libtbb-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-ml-dev
  libembree-dev libassimp-dev liboctomap-dev libcpp-httplib-dev
  iproute2 nftables openssl python3 python3-matplotlib python3-yaml
  libjs-chart.js libjs-three chromium tshark
)

# What only the tests need: node runs the MCAP format's reference reader and Foxglove's IDL
# decoder on murmur's recordings.
TEST_PACKAGES=(nodejs npm)
# npm packages the tests use, installed into the build folder (never into the source tree).
NPM_TEST_PACKAGES=("@mcap/core@2.2.2" "@foxglove/omgidl-parser@1.1.0" "@foxglove/omgidl-serialization@1.0.3")

log() { printf '[murmur] %s\n' "$*"; }

# setup [PACKAGE...]: installs the missing ones of PACKAGES and the given extra packages.
setup() {
  local missing=()
  for pkg in "${PACKAGES[@]}" "$@"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  if [ "$(id -u)" -ne 0 ]; then
    log "missing Debian packages: ${missing[*]}"
    log "run this script as root (or install them with apt-get) and try again"
    exit 1
  fi
  log "installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" > /tmp/murmur-apt.log 2>&1 || {
    tail -30 /tmp/murmur-apt.log
    log "apt-get install failed (full log: /tmp/murmur-apt.log)"
    exit 1
  }
}

# test_tools: the test-only Debian packages and the npm packages in $BUILD_DIR/node.
test_tools() {
  # A node and npm already on the PATH (e.g. from another repository) serve as well.
  if ! command -v node > /dev/null || ! command -v npm > /dev/null; then
    setup "${TEST_PACKAGES[@]}"
  fi
  if [ ! -d "$BUILD_DIR/node/node_modules/@foxglove/omgidl-serialization" ] || [ ! -d "$BUILD_DIR/node/node_modules/@mcap/core" ]; then
    log "installing npm packages for the tests into $BUILD_DIR/node: ${NPM_TEST_PACKAGES[*]}"
    mkdir -p "$BUILD_DIR/node"
    npm install --prefix "$BUILD_DIR/node" --no-audit --no-fund --loglevel=error "${NPM_TEST_PACKAGES[@]}" \
      > "$BUILD_DIR.npm.log" 2>&1 || {
      tail -20 "$BUILD_DIR.npm.log"
      log "npm install failed (full log: $BUILD_DIR.npm.log)"
      exit 1
    }
  fi
}

# build [TARGET]: configures if needed and builds TARGET (default: everything, tests included).
build() {
  local target="${1:-all}"
  setup
  if [ ! -f "$BUILD_DIR/build.ninja" ]; then
    log "configuring (Release) in $BUILD_DIR"
    cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release > "$BUILD_DIR.configure.log" 2>&1 || {
      cat "$BUILD_DIR.configure.log"
      exit 1
    }
  fi
  log "building $target with $JOBS jobs"
  local start=$SECONDS
  if ! cmake --build "$BUILD_DIR" -j "$JOBS" --target "$target" > "$BUILD_DIR.build.log" 2>&1; then
    grep -E "error|Error|FAILED" -A5 "$BUILD_DIR.build.log" | head -80
    log "build failed (full log: $BUILD_DIR.build.log)"
    exit 1
  fi
  log "build done in $((SECONDS - start)) s"
}

cmd="${1:-run}"
shift || true
case "$cmd" in
  setup) setup ;;
  build) build ;;
  run)
    build murmur_programs  # the programs only: the tests and benchmarks are `build` and `test`
    cd "$ROOT"
    exec "$BUILD_DIR/bin/murmur_launch" --scenario "$ROOT/deploy/scenarios/default.yaml" --runs-dir "$ROOT/runs" "$@"
    ;;
  test)
    build
    test_tools
    log "running the test suite"
    exec ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" --timeout 900 "$@"
    ;;
  *)
    echo "usage: bash deploy/murmur.sh {setup|build|run|test} [args]" >&2
    exit 2
    ;;
esac

#!/usr/bin/env bash
# SilentSwarm's two entry points.
#   ./run.sh demo   set up, build, run the main job
#   ./run.sh test   set up, build, run every test (release, then under clang's ASan+UBSan the unit
#                   tests and, briefly, the libFuzzer targets)
#   ./run.sh setup  only install the Debian packages (--build-only: not the test tools; the container
#                   image's build stage uses that)
set -euo pipefail
cd "$(dirname "$0")"

# Debian packages. Keep these lists the only place they are named.
# What the services and swarmctl need to build:
PACKAGES=(
  cmake g++ ninja-build pkg-config
  libeigen3-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libprotobuf-dev protobuf-compiler zlib1g-dev libzstd-dev liblz4-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools iproute2 iptables procps
)
# ... and the tests and benchmarks: GoogleTest, Google Benchmark, a second DDS vendor for the interop
# tests (Cyclone DDS and its idlc), a browser for the plot's render test, clang and its libFuzzer
# runtime for the fuzz targets, tcpdump for the secure-wire capture; Node for the npm MCAP tools that
# check the recordings (tests/mcap: @mcap/core and Lichtblick's CDR decoder, pinned by its lock file).
TEST_PACKAGES=(
  libgtest-dev libgmock-dev libbenchmark-dev
  cyclonedds-dev cyclonedds-tools
  chromium-headless-shell fonts-dejavu-core
  clang libclang-rt-14-dev
  tcpdump
)
# Commands rather than packages: a machine with NodeSource's nodejs (which bundles npm and conflicts
# with Debian's npm package) has them already.
TEST_COMMANDS=(node:nodejs npm:npm)

log() { printf '\033[1m[run.sh]\033[0m %s\n' "$*" >&2; }

setup() {   # setup [--build-only]
  local wanted=("${PACKAGES[@]}") missing=()
  [[ "${1:-}" == --build-only ]] || wanted+=("${TEST_PACKAGES[@]}")
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if [[ "${1:-}" != --build-only ]]; then
    for c in "${TEST_COMMANDS[@]}"; do
      command -v "${c%%:*}" >/dev/null || missing+=("${c#*:}")
    done
  fi
  if ((${#missing[@]})); then
    log "installing ${missing[*]}"
    local sudo=()
    [[ $(id -u) -eq 0 ]] || sudo=(sudo)
    "${sudo[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

werror() { [[ -n "${CI:-}" ]] && echo ON || echo OFF; }

build() {   # build PRESET
  local preset=$1
  cmake --preset "$preset" -G Ninja -DSWARM_WERROR="$(werror)" >/dev/null
  cmake --build --preset "$preset"
}

case "${1:-}" in
  demo)
    setup
    build release
    log "demo: swarmctl run scenarios/cumcm-q1-3.textproto (10 drone processes, positioning, formation over Fast DDS, loopback only)"
    build/bin/swarmctl run scenarios/cumcm-q1-3.textproto
    ;;
  setup)
    setup "${2:-}"
    ;;
  test)
    setup
    # The container test needs rootful podman and a local base image (about a minute of package
    # installs and debootstrap, mostly I/O): prepared while the release build compiles.
    podman_setup=
    if [[ $(id -u) -eq 0 ]]; then
      mkdir -p build/podman-setup
      podman_log=build/podman-setup/setup.log
      log "podman setup for the container test in the background (log: $podman_log)"
      tests/containers/podman_setup.sh build/podman-setup > "$podman_log" 2>&1 &
      podman_setup=$!
    fi
    # The npm packages of the MCAP checks, exactly as locked (npm's cache makes a repeat fast).
    log "npm ci --prefix tests/mcap"
    npm ci --prefix tests/mcap --no-audit --no-fund --loglevel=error >/dev/null
    build release
    if [[ -n $podman_setup ]] && ! wait "$podman_setup"; then
      log "podman setup failed; the container test will fail: $(tail -3 "$podman_log")"
    fi
    # The sanitizer build compiles at the lowest priority while the release tests run: those mostly
    # wait on DDS rounds and timers (about 0.7 of a core), and a nice-19 compiler yields to them
    # at once; run after them, it would add its whole build time to the run's
    # (docs/results/2026-12-25-ci-durations.md).
    mkdir -p build-asan
    asan_log=build-asan/build.log
    log "asan build in the background, at nice 19 (log: $asan_log)"
    ( cmake --preset asan -G Ninja -DSWARM_WERROR="$(werror)" >/dev/null && nice -n 19 ionice -c 3 cmake --build --preset asan ) > "$asan_log" 2>&1 &
    asan_build=$!
    trap 'kill -- "$asan_build" 2>/dev/null || true' EXIT   # (a failed kill here would be the script's exit status)
    release_rc=0
    ctest --preset release || release_rc=$?
    if ! wait "$asan_build"; then
      tail -30 "$asan_log" >&2
      log "asan build failed"
      exit 1
    fi
    ((release_rc == 0)) || exit "$release_rc"
    ctest --preset asan
    ;;
  *)
    echo "usage: $0 demo|test|setup" >&2
    exit 2
    ;;
esac

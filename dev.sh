#!/usr/bin/env bash
# CADInspect developer entry point.
#   ./dev.sh demo    install what is missing, build, inspect the demo part
#   ./dev.sh test    install what is missing, build, run every test, then the sanitizer build's
#                    reader tests and a bounded fuzz run of every reader (non-zero on any failure;
#                    CADINSPECT_FUZZ=off skips the sanitizer stage in a local loop)
#   ./dev.sh build   install what is missing and build only
#   ./dev.sh fuzz    the sanitizer build and a long fuzz run: CADINSPECT_FUZZ_SECONDS (default
#                    600) per target, corpora kept in build-fuzz/fuzz/corpus (fuzz/README.md)
#   ./dev.sh bench   build and run the benchmarks (figures for bench/README.md)
# Tests that need a server (PostgreSQL, a one-node Slurm cluster) start their own from the
# packages below; with CADINSPECT_REQUIRE_SERVERS=1 (.ci/run sets it) one that cannot start
# fails, otherwise it is skipped with the reason.
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$(pwd)
BUILD_DIR=${CADINSPECT_BUILD_DIR:-$ROOT/build}
FUZZ_BUILD_DIR=${CADINSPECT_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}

# Debian 12 packages the project builds and tests with (README "Packages").
PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libtbb-dev libembree-dev
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
  libocct-data-exchange-dev libocct-ocaf-dev
  libnanoflann-dev libflann-dev
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
  libhpdf-dev libopencv-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  qtbase5-dev libvtk9-dev libvtk9-qt-dev
  poppler-utils xvfb xauth libgl1-mesa-dri fonts-dejavu-core
  libsqlite3-dev sqlite3 libpq-dev libssl-dev
  postgresql slurm-wlm munge libxml2-utils
  clang-14 libfuzzer-14-dev libclang-rt-14-dev
)

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "dev.sh: installing ${#missing[@]} Debian packages: ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

build() {
  install_packages
  local generator=()
  command -v ninja >/dev/null && generator=(-G Ninja)
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD_DIR" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$BUILD_DIR" -j "$(nproc)"
}

# The sanitizer build (fuzz/README.md): clang, AddressSanitizer + UBSan, only the modules the
# readers live in, in a build directory of its own.
build_fuzz() {
  local generator=()
  command -v ninja >/dev/null && generator=(-G Ninja)
  if [ ! -f "$FUZZ_BUILD_DIR/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$FUZZ_BUILD_DIR" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DCADINSPECT_FUZZ=ON \
      -DCADINSPECT_BUILD_BENCH=OFF -DCADINSPECT_BUILD_GUI=OFF >/dev/null
  fi
  cmake --build "$FUZZ_BUILD_DIR" -j "$(nproc)"
}

# Runs the sanitizer build's tests: $1 = ctest arguments (labels), fuzz targets for
# CADINSPECT_FUZZ_SECONDS each.
test_fuzz() {
  build_fuzz
  local seconds=${CADINSPECT_FUZZ_SECONDS:-40}
  CADINSPECT_FUZZ_SECONDS=$seconds ctest --test-dir "$FUZZ_BUILD_DIR" --output-on-failure -j "$(nproc)" \
    --timeout $((seconds + 300)) "$@"
}

# Runs a command with an X display: GUI tests need one; Xvfb when none is set.
with_display() {
  if [ -z "${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then
    xvfb-run -a -s "-screen 0 1600x1200x24" "$@"
  else
    "$@"
  fi
}

case "${1:-}" in
  build)
    build
    ;;
  test)
    build
    (cd "$BUILD_DIR" && with_display ctest --output-on-failure -j "$(nproc)" "${@:2}")
    if [ "${CADINSPECT_FUZZ:-on}" != off ]; then test_fuzz; fi
    ;;
  fuzz)
    install_packages
    CADINSPECT_FUZZ_SECONDS=${CADINSPECT_FUZZ_SECONDS:-600} test_fuzz -L fuzz "${@:2}"
    ;;
  demo)
    build
    exec "$ROOT/fixtures/demo/run_demo.sh" "$BUILD_DIR/app/cadinspect"
    ;;
  bench)
    build
    "$ROOT/bench/run_all.sh" "$BUILD_DIR"
    ;;
  *)
    echo "usage: ./dev.sh demo | test | build | fuzz | bench" >&2
    exit 2
    ;;
esac

#!/usr/bin/env bash
# One-command set-up for a fresh Debian 12 machine (run as root, or with sudo available).
#   bash tools/setup.sh demo   install packages if missing, configure, build, run `gpeio demo`
#   bash tools/setup.sh test   install packages if missing, configure, build, run the whole ctest suite
# Options through the environment: BUILD_DIR (default build), JOBS (default nproc),
# DEMO_OUT (default $BUILD_DIR/demo_out).
set -euo pipefail
mode="${1:-}"
case "$mode" in demo|test|build) ;; *) echo "usage: bash tools/setup.sh demo|test|build" >&2; exit 2;; esac

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
BUILD_DIR="${BUILD_DIR:-build}"
JOBS="${JOBS:-$(nproc)}"

# Debian 12 packages the project needs (build, tests, simulator, plots, fuzzing).
# libopenblas0-serial becomes the system's liblapack.so.3 (update-alternatives): the back-end's
# dense factorisations run on it (single-threaded, the CPU's own vector kernels).
# clang-14 + libclang-rt-14-dev: the libFuzzer job (.ci/fuzz.sh); g++ brings ASan/UBSan/TSan.
# python3-yaml: the report tools and their tests read study files.
pkgs=(cmake make g++ pkg-config libeigen3-dev libceres-dev libopencv-dev libosmesa6-dev
      libassimp-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev
      python3 python3-matplotlib python3-yaml libopenblas0-serial clang-14 libclang-rt-14-dev
      liblz4-dev libzstd-dev libflatbuffers-dev librosbag-storage-dev libhdf5-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "[setup] installing: ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j "$JOBS"

case "$mode" in
  demo)
    out="${DEMO_OUT:-$BUILD_DIR/demo_out}"
    "$BUILD_DIR/tools/gpeio" demo --out "$out" --force
    ;;
  test)
    # Smoke-run every tool's --help, then the whole suite (unit tests and gates).
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" --timeout 900
    ;;
  build) ;;
esac

#!/usr/bin/env bash
# ASan + UBSan (GCC) build of the whole project and its ctest (tests/README.md "Sanitizers").
# The test registration sets ASAN_OPTIONS / UBSAN_OPTIONS / LSAN_OPTIONS, so a plain ctest
# in the build folder runs with them. Excluded by label (too slow under ASan for CI, and
# they test accuracy, which the Release stage already checks; the code they run is covered
# by the unit tests): SAN_EXCLUDE_LABELS.
# Environment: SAN_BUILD_DIR (build_asan), JOBS (nproc), SAN_EXCLUDE_LABELS (see below).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source .ci/stage.sh
dir="${SAN_BUILD_DIR:-build_asan}"
jobs="${JOBS:-$(nproc)}"
exclude="${SAN_EXCLUDE_LABELS:-^gate$|^frontend_accuracy$}"

stage asan-configure cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DGPEIO_SANITIZE=address,undefined
stage asan-build cmake --build "$dir" -j "$jobs"
stage asan-ctest ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 900 -LE "$exclude"
stage_summary

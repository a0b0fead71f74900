#!/usr/bin/env bash
# ASan + UBSan (GCC) build of the whole project and its ctest (tests/README.md "Sanitizers").
# The test registration sets ASAN_OPTIONS / UBSAN_OPTIONS / LSAN_OPTIONS, so a plain ctest
# in the build folder runs with them. Excluded by label, SAN_EXCLUDE_LABELS: gate and
# frontend_accuracy (whole simulated sequences checked against accuracy thresholds, which the
# Release stage already checks), faults (the fault gate: whole sequences per fault and twin),
# harness (the Python driver of `gpeio montecarlo`, a fifth of the Release suite's test time),
# memory (peak RSS of `gpeio run`, which ASan's shadow memory would distort) and outputs (the
# full-disk and interrupt tests of `gpeio run`, timing-bound process tests that the Release
# stage runs); tests/README.md has the time budget behind this.
# Environment: SAN_BUILD_DIR (build_asan), JOBS (nproc), SAN_EXCLUDE_LABELS (see below).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source .ci/stage.sh
dir="${SAN_BUILD_DIR:-build_asan}"
jobs="${JOBS:-$(nproc)}"
exclude="${SAN_EXCLUDE_LABELS:-^gate$|^faults$|^frontend_accuracy$|^harness$|^memory$|^outputs$}"

stage asan-configure cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DGPEIO_SANITIZE=address,undefined
stage asan-build cmake --build "$dir" -j "$jobs"
stage asan-ctest ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 900 -LE "$exclude"
stage_summary

#!/usr/bin/env bash
# ThreadSanitizer (GCC) on the threaded code (tests/README.md "Sanitizers"): the front-end
# pipeline's tracker worker threads (tests/frontend test_pipeline) and a short `gpeio run` on
# simulated events (event reader thread + front-end thread beside the back-end, 2 tracker
# threads), and the simulator's render-thread hand-off (tests/simulator: the sample ring with a
# fake renderer; it needs no OSMesa). Only the targets these need are built; the simulator is
# off in this build, the events come from the Release build's `gpeio simulate`
# (RELEASE_BUILD_DIR, default build).
# Environment: TSAN_BUILD_DIR (build_tsan), RELEASE_BUILD_DIR (build), JOBS (nproc).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source .ci/stage.sh
dir="${TSAN_BUILD_DIR:-build_tsan}"
release="${RELEASE_BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"
[ -x "$release/tools/gpeio" ] || { echo "tsan.sh: $release/tools/gpeio missing (run the Release build first)" >&2; exit 2; }
work="$dir/tsan_run"

simulate() {
  rm -rf "$work" && mkdir -p "$work"
  "$release/tools/gpeio" simulate --scene scenes/shapes.yaml --duration 1.5 --seed 1 \
    --out "$work/sim" --force > "$work/simulate.log" 2>&1 || { cat "$work/simulate.log"; return 1; }
}

# TSAN_OPTIONS comes from the test registration inside ctest; the same options for the CLI run.
tsan_options() {
  echo "halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizers/tsan.supp"
}

run_events() {
  TSAN_OPTIONS="$(tsan_options)" "$dir/tools/gpeio" run --dataset "$work/sim" --method gp-imu \
    --frontend-threads 2 --no-covariance --out "$work/run" --force --quiet
  [ -s "$work/run/trajectory.txt" ] || { echo "tsan.sh: gpeio run wrote no trajectory" >&2; return 1; }
}

stage tsan-configure cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DGPEIO_SANITIZE=thread \
  -DGPEIO_BUILD_SIMULATOR=OFF
stage tsan-build cmake --build "$dir" -j "$jobs" --target test_frontend_pipeline test_simulator_ring gpeio
stage tsan-pipeline ctest --test-dir "$dir" --output-on-failure --timeout 900 -R '^Pipeline\.'
stage tsan-sample-ring ctest --test-dir "$dir" --output-on-failure --timeout 300 -R '^SampleRing\.'
stage tsan-simulate simulate
stage tsan-run run_events
stage_summary

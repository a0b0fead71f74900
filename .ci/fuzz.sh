#!/usr/bin/env bash
# libFuzzer job (tests/README.md "Fuzzing"): builds every fuzz target with Debian's clang
# (-fsanitize=fuzzer,address,undefined) and runs each for FUZZ_SECONDS from its committed seed
# corpus (tests/fuzz/corpus/<target>/, read only; new inputs go to the build folder). A
# crash, leak, UB report, timeout or out-of-memory fails the job and prints the reproducer.
# Environment: FUZZ_BUILD_DIR (build_fuzz), FUZZ_SECONDS per target (20), FUZZ_SEED (1),
# FUZZ_TARGETS (default: every corpus folder), JOBS (nproc; targets run this many at a time).
# Inputs are capped at 4096 bytes, 16384 for the binary recordings (aedat4, rosbag), whose seeds
# carry a 3 KB header.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source .ci/stage.sh
dir="${FUZZ_BUILD_DIR:-build_fuzz}"
seconds="${FUZZ_SECONDS:-20}"
seed="${FUZZ_SEED:-1}"
jobs="${JOBS:-$(nproc)}"
targets="${FUZZ_TARGETS:-$(ls tests/fuzz/corpus)}"
case "$dir" in /*) work="$dir/fuzz_work" ;; *) work="$PWD/$dir/fuzz_work" ;; esac  # absolute or repo-relative

# One target: fuzz from a scratch copy of the corpus, then report.
fuzz_one() {
  local t="$1" bin="$dir/tests/fuzz/fuzz_$1" w="$work/$1"
  rm -rf "$w" && mkdir -p "$w/corpus" "$w/artifacts"
  if [ ! -x "$bin" ]; then echo "[fuzz] $t: FAILED, no binary $bin" >&2; return 1; fi
  local rc=0 max_len=4096
  case "$t" in aedat4|rosbag) max_len=16384 ;; esac
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
  LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp" \
    "$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 \
      -max_len="$max_len" -seed="$seed" -print_final_stats=1 -artifact_prefix="$w/artifacts/" \
      "$w/corpus" "tests/fuzz/corpus/$t" > "$w/log.txt" 2>&1 || rc=$?
  local execs
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$w/log.txt" | tail -1)"
  if [ $rc -ne 0 ]; then
    echo "[fuzz] $t: FAILED (exit $rc) after ${execs:-?} inputs; log tail:" >&2
    tail -n 60 "$w/log.txt" >&2
    for a in "$w"/artifacts/*; do
      [ -e "$a" ] || continue
      echo "[fuzz] $t: reproducer $a (reproduce: $bin $a); its bytes, base64:" >&2
      base64 -w 100 "$a" | head -n 40 >&2
    done
    return 1
  fi
  echo "[fuzz] $t: ok, ${execs:-?} inputs in ${seconds} s, corpus $(ls "$w/corpus" | wc -l) new" >&2
}
export -f fuzz_one
export dir seconds seed work

build() {
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DGPEIO_BUILD_FUZZERS=ON
  cmake --build "$dir" -j "$jobs" --target fuzzers
}

run_all() {
  # Every target runs to the end (a failure does not hide the others); any failure fails.
  printf '%s\n' $targets | xargs -P "$jobs" -I{} bash -c 'fuzz_one "$1"' _ {}
}

stage fuzz-build build
stage fuzz-run run_all
stage_summary

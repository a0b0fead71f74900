#!/usr/bin/env bash
# gpeio bench-pipeline end to end on 1.5 s of the poster scene: the dataset is made
# once into the cache folder and reused, a build measured against itself gives identical
# outputs and ratio rows, the simulator table has one row per renderer, and a missing
# baseline or an existing --out is refused by name.
set -u
GPEIO="$1"
SRC="$2"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
cd "$SRC" || exit 1
# The poster scene replays a trajectory of the shared data folder.
[ -d "${GPEIO_SHARED_DATA:-}/ecd" ] || { echo "no shared data folder: skipped"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
args=(--data "$T/cache" --duration 1.5 --methods gp-imu --mc-duration 0)
"$GPEIO" bench-pipeline "${args[@]}" --sim-duration 0 --out "$T/a" --baseline "$GPEIO" > "$T/a.txt" 2> "$T/a.err" ||
  { cat "$T/a.txt" "$T/a.err"; fail "bench-pipeline against itself exited non-zero"; }
grep -q "^| gp-imu | this build | " "$T/a.txt" || fail "no mean row with ratios for this build"
grep -q "outputs (trajectory, covariance, states): identical" "$T/a.txt" || fail "outputs not reported identical"
grep -q "simulating" "$T/a.err" || fail "the first run did not simulate the dataset"
# The runs take the scene's calibration from the Kalibr files beside the bag.
grep -q "T_b_c = identity" "$T"/a/run_*.log && fail "a run took T_b_c = identity, not the bag's camchain"
grep -q "assuming the DAVIS" "$T"/a/run_*.log && fail "a run took the DAVIS IMU noise, not the bag's imu.yaml"
"$GPEIO" bench-pipeline "${args[@]}" --sim-duration 0.2 --renderers cpu_planar --out "$T/b" \
  > "$T/b.txt" 2> "$T/b.err" || fail "second run failed"
grep -q "simulating" "$T/b.err" && fail "the cached dataset was simulated again"
grep -q "| 0 | gp-imu | this build |" "$T/b.txt" || fail "no run row without a baseline"
# One simulator row per renderer: bench-sim's stage tables are not taken for renderer rows.
[ "$(grep -c "^| this build | cpu_planar | " "$T/b.txt")" = 1 ] ||
  { grep "^| this build |" "$T/b.txt"; fail "not exactly one simulator row for cpu_planar"; }
grep -q "^| this build | cpu_planar | [0-9.]* | [0-9.]* |$" "$T/b.txt" ||
  fail "the simulator row does not hold two real-time factors"
"$GPEIO" bench-pipeline "${args[@]}" --sim-duration 0 --out "$T/c" --baseline "$T/no_such_gpeio" > /dev/null 2> "$T/c.err" &&
  fail "a missing baseline was accepted"
grep -q "no_such_gpeio' is not a file" "$T/c.err" || fail "the missing baseline is not named"
"$GPEIO" bench-pipeline "${args[@]}" --sim-duration 0 --out "$T/b" > /dev/null 2> "$T/d.err" && fail "an existing --out was accepted"
grep -q "exists" "$T/d.err" || fail "the existing --out is not named"
echo "bench-pipeline: ok"

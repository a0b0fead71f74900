#!/usr/bin/env bash
# Bad numbers and inputs given to the CLI: each must exit non-zero with a message naming the
# option, key or file (and line) and the value. Usage: cli_inputs.sh GPEIO SOURCE_DIR
set -u
gpeio="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0

# refuse WHAT PATTERN... -- COMMAND...: COMMAND must exit non-zero and print every PATTERN.
refuse() {
  local what="$1"; shift
  local pats=()
  while [ "$1" != "--" ]; do pats+=("$1"); shift; done
  shift
  out="$("$@" 2>&1)"
  rc=$?
  if [ $rc -eq 0 ]; then echo "FAIL ($what): exit 0 for: $*"; echo "$out"; fail=1; return; fi
  for p in "${pats[@]}"; do
    if ! grep -qF -- "$p" <<<"$out"; then
      echo "FAIL ($what): output lacks '$p' (exit $rc) for: $*"; echo "$out"; fail=1
    fi
  done
}

scene="$src/scenes/shapes.yaml"
for v in -1 0 nan inf 1e308; do
  refuse "simulate --duration $v" "--duration" "'$v'" "(0, 100000]" -- \
    "$gpeio" simulate --scene "$scene" --out "$tmp/sim_$v" --duration "$v"
  [ -e "$tmp/sim_$v" ] && { echo "FAIL: simulate --duration $v wrote output"; fail=1; }
done
refuse "run --max-duration inf" "--max-duration" "'inf'" -- \
  "$gpeio" run --dataset "$tmp/none" --tracks "$tmp/none.txt" --out "$tmp/o" --max-duration inf
refuse "eval --t-offset nan" "--t-offset" "'nan'" -- \
  "$gpeio" eval --gt "$scene" --est "$scene" --t-offset nan
refuse "track --threads 0" "--threads" "'0'" -- \
  "$gpeio" track --dataset "$tmp/none" --out "$tmp/o" --threads 0
refuse "track --update-every 0" "--update-every" "'0'" "[1, 1e+06]" -- \
  "$gpeio" track --dataset "$tmp/none" --out "$tmp/o" --update-every 0
refuse "demo --duration nan" "--duration" "'nan'" -- "$gpeio" demo --out "$tmp/d" --duration nan

# One ground-truth value of 1e308: refused by the reader, naming the file and line.
printf '1.0 0 0 0 0 0 0 1\n1.1 0.1 0 0 0 0 0 1\n1.2 1e308 0 0 0 0 0 1\n1.3 0.3 0 0 0 0 0 1\n' > "$tmp/gt.txt"
printf '1.0 0 0 0 0 0 0 1\n1.1 0.1 0 0 0 0 0 1\n1.2 0.2 0 0 0 0 0 1\n1.3 0.3 0 0 0 0 0 1\n' > "$tmp/est.txt"
refuse "eval 1e308" "$tmp/gt.txt:3:" "position (1e+308, 0, 0) m is out of range" -- \
  "$gpeio" eval --gt "$tmp/gt.txt" --est "$tmp/est.txt"

# A small simulated dataset (no rendering) for the back-end cases.
if ! "$gpeio" simulate --scene "$scene" --out "$tmp/ds" --duration 1 --no-render \
     --set tracks.num_landmarks=20 > "$tmp/sim.log" 2>&1; then
  echo "FAIL: simulate"; cat "$tmp/sim.log"; exit 1
fi
refuse "run --set num_threads=-3" "num_threads = -3 is out of range (allowed: [1, 256])" -- \
  "$gpeio" run --dataset "$tmp/ds" --tracks "$tmp/ds/tracks_ideal.txt" --out "$tmp/r1" \
  --set num_threads=-3 --no-covariance --quiet
# An observation 5000 px to the right of a 240 px wide image, on line 4 of the track file.
awk 'NR == 4 { $3 = 5000 } { print }' "$tmp/ds/tracks_ideal.txt" > "$tmp/far.txt"
refuse "run --tracks u=5000" "$tmp/far.txt:4:" "pixel (5000," "outside the 240x180 image" -- \
  "$gpeio" run --dataset "$tmp/ds" --tracks "$tmp/far.txt" --out "$tmp/r2" --no-covariance --quiet
# A calib.txt cut inside its last number (no camera.yaml, so calib.txt is the camera).
mkdir -p "$tmp/cut"
cp "$tmp/ds/imu.txt" "$tmp/ds/events.txt" "$tmp/cut/"
head -c -4 "$tmp/ds/calib.txt" > "$tmp/cut/calib.txt"
refuse "calib.txt cut" "$tmp/cut/calib.txt:1:" "truncated last line" -- \
  "$gpeio" run --dataset "$tmp/cut" --tracks "$tmp/ds/tracks_ideal.txt" --out "$tmp/r3" --quiet

# --calib: a camchain cut inside T_cam_imu is refused naming the file and line; a complete one
# is used, and the run says where the camera, T_b_c and IMU noise came from.
head -n 18 "$src/estimator/core/calib/ecd_davis240c.yaml" > "$tmp/cut_calib.yaml"
printf '  - [0.999905117246, 0.0121780171243,\n' >> "$tmp/cut_calib.yaml"
refuse "--calib cut" "$tmp/cut_calib.yaml:" "YAML syntax error" -- \
  "$gpeio" run --dataset "$tmp/ds" --tracks "$tmp/ds/tracks_ideal.txt" --out "$tmp/r5" --quiet \
  --calib "$tmp/cut_calib.yaml"
[ -e "$tmp/r5" ] && { echo "FAIL: run with a cut --calib wrote output"; fail=1; }
# The dataset without camera.yaml (calib.txt only): T_b_c is identity unless --calib gives it.
mkdir -p "$tmp/txt"
cp "$tmp/ds/imu.txt" "$tmp/ds/events.txt" "$tmp/ds/calib.txt" "$tmp/txt/"
run_txt() {  # out_dir extra_args...
  local d="$1"; shift
  "$gpeio" run --dataset "$tmp/txt" --tracks "$tmp/ds/tracks_ideal.txt" --out "$d" --quiet \
    --no-covariance --max-duration 0.6 "$@" 2>&1
}
out="$(run_txt "$tmp/r6")"
grep -qF "T_b_c = identity" <<<"$out" || { echo "FAIL: no identity warning without --calib"; echo "$out"; fail=1; }
out="$(run_txt "$tmp/r7" --calib "$src/estimator/core/calib/ecd_davis240c.yaml" \
       --imu-calib "$src/estimator/core/calib/ecd_davis240c_imu.yaml")"
for p in "camera: $src/estimator/core/calib/ecd_davis240c.yaml (--calib, cam0)" \
         "T_b_c: $src/estimator/core/calib/ecd_davis240c.yaml (--calib)" \
         "IMU noise: $src/estimator/core/calib/ecd_davis240c_imu.yaml (--imu-calib)"; do
  grep -qF -- "$p" <<<"$out" || { echo "FAIL (--calib sources): output lacks '$p'"; echo "$out"; fail=1; }
done
if grep -qF "identity" <<<"$out"; then echo "FAIL: identity warning with --calib"; echo "$out"; fail=1; fi

# A 0-byte events.txt beside real frames: the event front-end names the empty file.
if ! "$gpeio" simulate --scene "$scene" --out "$tmp/ev" --duration 0.3 \
     --set tracks.num_landmarks=10 > "$tmp/sim_ev.log" 2>&1; then
  echo "FAIL: simulate with rendering"; cat "$tmp/sim_ev.log"; exit 1
fi
: > "$tmp/ev/events.txt"
refuse "empty events.txt" "$tmp/ev/events.txt:0: empty file (no events" -- \
  "$gpeio" run --dataset "$tmp/ev" --out "$tmp/r4" --quiet

# Study files: every back-end value parsed and the effective configuration validated at --list.
study() {  # name body
  printf 'name: %s\nscene_dir: %s/scenes\nduration_s: 1\nscenes: [shapes]\nmethods: [gp-imu]\nseeds: [1]\n%s' \
    "$1" "$src" "$2" > "$tmp/$1.yaml"
}
study many $'sweeps:\n  max_iterations: [10, many]\n'
refuse "study max_iterations: many" "$tmp/many.yaml:8: key 'sweeps.max_iterations'" "'many'" -- \
  "$gpeio" montecarlo --study "$tmp/many.yaml" --out "$tmp/mc" --list
study threads $'set:\n  backend.num_threads: -3\n'
refuse "study num_threads: -3" "$tmp/threads.yaml" "backend.num_threads=-3 (line 8)" \
  "num_threads = -3 is out of range" -- \
  "$gpeio" montecarlo --study "$tmp/threads.yaml" --out "$tmp/mc" --list
study knots $'set:\n  window_knots: 4\n  backend.solve_every_knots: 4\n'
refuse "study solve_every_knots" "solve_every_knots must be >= 1 and below window_knots" -- \
  "$gpeio" montecarlo --study "$tmp/knots.yaml" --out "$tmp/mc" --list
study unknown $'set:\n  backend.no_such_key: 1\n'
refuse "study unknown key" "$tmp/unknown.yaml:8: key 'set.backend.no_such_key'" "unknown key 'no_such_key'" -- \
  "$gpeio" montecarlo --study "$tmp/unknown.yaml" --out "$tmp/mc" --list
study bare_sigma $'set:\n  pixel_sigma: 1\n'
refuse "study bare pixel_sigma" "$tmp/bare_sigma.yaml" "backend.assumed_pixel_sigma" "tracks.pixel_sigma" -- \
  "$gpeio" montecarlo --study "$tmp/bare_sigma.yaml" --out "$tmp/mc" --list
study old_sigma $'set:\n  backend.pixel_sigma: 1\n'
refuse "study backend.pixel_sigma" "$tmp/old_sigma.yaml:8: key 'set.backend.pixel_sigma'" \
  "renamed assumed_pixel_sigma" -- \
  "$gpeio" montecarlo --study "$tmp/old_sigma.yaml" --out "$tmp/mc" --list
refuse "run --set fej=1" "setting fej: removed" "what_did_not_work.md" -- \
  "$gpeio" run --dataset "$tmp/ds" --tracks "$tmp/ds/tracks_ideal.txt" --out "$tmp/r2" --set fej=1
refuse "run --profile nopaper" "--profile" "unknown profile 'nopaper'" "paper" -- \
  "$gpeio" run --dataset "$tmp/ds" --tracks "$tmp/ds/tracks_ideal.txt" --out "$tmp/r3" --profile nopaper
[ -e "$tmp/mc" ] && { echo "FAIL: a refused study created its output folder"; fail=1; }
exit $fail

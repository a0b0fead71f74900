#!/usr/bin/env bash
# reports/report/imu_variant.sh (reports/frontend/track_set.md, section 11): the variant keeps
# SRC's camera data (links) and poses and carries the re-simulated IMU: with no noise and no
# biases its gyro samples are the ground truth's body rates. Keys other than imu.* and another
# trajectory (another duration) are refused by name, leaving no output.
# Usage: imu_variant.sh GPEIO SOURCE_DIR
set -eu
gpeio="$1"; src="$2"; tool="$src/reports/report/imu_variant.sh"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
"$gpeio" simulate --scene "$src/scenes/shapes.yaml" --duration 1 --seed 3 --no-render --out "$tmp/src" > "$tmp/sim.log" 2>&1 \
  || { cat "$tmp/sim.log"; exit 1; }
bash "$tool" "$gpeio" "$src/scenes/shapes.yaml" 3 1 "$tmp/src" "$tmp/out" --set imu.add_noise=false \
  --set 'imu.initial_accel_bias=[0,0,0]' --set 'imu.initial_gyro_bias=[0,0,0]' > /dev/null
for f in events.txt groundtruth.txt images.txt tracks_ideal.txt; do
  [ -L "$tmp/out/$f" ] && cmp -s "$tmp/out/$f" "$tmp/src/$f" || { echo "$f is not SRC's (linked)" >&2; exit 1; }
done
! cmp -s "$tmp/out/imu.txt" "$tmp/src/imu.txt" || { echo "imu.txt is SRC's" >&2; exit 1; }
# The 1 kHz gyro against the 200 Hz ground truth's body rate at the same times: equal without noise and bias.
awk 'FNR == 1 { f++ } /^#/ { next }
     f == 1 { t = sprintf("%.0f", $1 * 1e9); g[t] = $5 " " $6 " " $7; next }
     ($1 in g) { split(g[$1], w, " "); for (i = 1; i <= 3; i++) { d = w[i] - $(11 + i); if (d < 0) d = -d; if (d > m) m = d } n++ }
     END { printf "gyro vs ground-truth rate: %d samples, max difference %.3g rad/s\n", n, m; exit !(n >= 150 && m < 1e-9) }' \
  "$tmp/out/imu.txt" "$tmp/out/groundtruth_full.txt"
if bash "$tool" "$gpeio" "$src/scenes/shapes.yaml" 3 1 "$tmp/src" "$tmp/bad" --set events.C_pos=0.2 2> "$tmp/err"; then
  echo "a non-imu key was accepted" >&2; exit 1
fi
grep -q "events.C_pos=0.2" "$tmp/err" && [ ! -e "$tmp/bad" ] || { cat "$tmp/err"; exit 1; }
if bash "$tool" "$gpeio" "$src/scenes/shapes.yaml" 3 2 "$tmp/src" "$tmp/bad" 2> "$tmp/err"; then
  echo "another trajectory was accepted" >&2; exit 1
fi
grep -q "groundtruth.txt" "$tmp/err" && [ ! -e "$tmp/bad" ] && [ ! -e "$tmp/bad.partial" ] || { cat "$tmp/err"; exit 1; }
echo "imu_variant.sh: links, poses, the noise-free IMU and the refusals as expected"

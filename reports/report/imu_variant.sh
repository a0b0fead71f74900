#!/usr/bin/env bash
# A simulated dataset with another IMU (reports/frontend/track_set.md, section 11): the scene and
# seed are simulated again without rendering (gpeio simulate --no-render) with the imu.* overrides
# given, and their imu.txt, imu.yaml, scene_effective.yaml and groundtruth_full.txt (whose bias
# columns follow the IMU) go into OUT; every other file of SRC (events, frames, images.txt,
# groundtruth.txt, landmarks, ideal tracks) is linked, so a back-end run sees the same camera data with the other IMU. The new
# poses must equal SRC's (the same scene, seed and duration), else it stops naming the file.
#   reports/report/imu_variant.sh GPEIO SCENE_YAML SEED DURATION_S SRC OUT [--set imu.KEY=VALUE ...]
#   e.g. ... build/tools/gpeio scenes/room.yaml 101 10 W/sim_room_101 W2/sim_room_101 \
#        --set imu.add_noise=false --set 'imu.initial_accel_bias=[0,0,0]' --set 'imu.initial_gyro_bias=[0,0,0]'
set -euo pipefail
[ $# -ge 6 ] || { echo "usage: imu_variant.sh GPEIO SCENE_YAML SEED DURATION_S SRC OUT [--set imu.KEY=VALUE ...]" >&2; exit 2; }
G="$1"; scene="$2"; seed="$3"; dur="$4"; src="$5"; out="$6"; shift 6
sets=("$@")
for ((i = 0; i < ${#sets[@]}; i += 2)); do
  [ "${sets[i]}" = --set ] && [ $((i + 1)) -lt ${#sets[@]} ] \
    || { echo "imu_variant.sh: expected '--set imu.KEY=VALUE', got '${sets[i]}'" >&2; exit 2; }
  [[ ${sets[i + 1]} == imu.* ]] \
    || { echo "imu_variant.sh: '${sets[i + 1]}': only imu.* keys (the camera data stays SRC's)" >&2; exit 2; }
done
for f in imu.txt groundtruth.txt groundtruth_full.txt events.txt; do
  [ -f "$src/$f" ] || { echo "imu_variant.sh: $src/$f: missing (SRC must be a gpeio simulate folder)" >&2; exit 2; }
done
[ ! -e "$out" ] || { echo "imu_variant.sh: $out exists" >&2; exit 2; }
tmp="$out.partial"
rm -rf "$tmp"
trap 'rm -rf "$tmp" "$tmp.log"' EXIT  # nothing partial is left behind
"$G" simulate --scene "$scene" --duration "$dur" --seed "$seed" --no-render "${sets[@]}" --out "$tmp/sim" \
  > "$tmp.log" 2>&1 || { cat "$tmp.log" >&2; echo "imu_variant.sh: gpeio simulate failed" >&2; exit 1; }
cmp -s "$tmp/sim/groundtruth.txt" "$src/groundtruth.txt" \
  || { echo "imu_variant.sh: $src/groundtruth.txt: the poses differ from $scene at seed $seed, $dur s" >&2; exit 1; }
srcabs="$(cd "$src" && pwd)"
for f in "$srcabs"/*; do
  b="${f##*/}"
  case "$b" in
    imu.txt|imu.yaml|scene_effective.yaml|groundtruth_full.txt) cp "$tmp/sim/$b" "$tmp/$b";;
    sim) ;;
    *) ln -s "$f" "$tmp/$b";;
  esac
done
rm -rf "$tmp/sim"
mv "$tmp" "$out"
echo "$out: the IMU files from $scene seed $seed ${sets[*]:-(no overrides)}; the rest linked to $srcabs"

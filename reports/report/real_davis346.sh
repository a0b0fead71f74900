#!/usr/bin/env bash
# The front-end on the real DAVIS346 recording (both containers), for
# reports/frontend/real_davis346.md: converts the AEDAT4 file to an ECD folder (its first APS
# frame and events.txt), runs `gpeio track` on the AEDAT4 file and on the bag with the nominal
# pinhole, with the default release gates and with them relaxed (--min-parallax 0
# --no-ransac), and prints the statistics and draws the picture of the relaxed run.
#   GPEIO_SHARED_DATA=../shared/data reports/report/real_davis346.sh build/tools/gpeio OUT_DIR
set -eu
gpeio="$1"; out="$2"
src="$(cd "$(dirname "$0")/../.." && pwd)"
real="${GPEIO_SHARED_DATA:?set GPEIO_SHARED_DATA}/real"
calib="$src/estimator/core/calib/davis346_nominal_pinhole.yaml"
mkdir -p "$out"
echo "source: $(git -C "$src" describe --always --dirty)"
[ -d "$out/conv" ] || "$gpeio" convert "$real/davis346_lab.aedat4" --out "$out/conv" > /dev/null
for c in aedat4 bag; do
  for gates in default relaxed; do
    extra=""; [ $gates = relaxed ] && extra="--min-parallax 0 --no-ransac"
    echo "== gpeio track --dataset davis346_lab.$c --calib davis346_nominal_pinhole.yaml $extra"
    # shellcheck disable=SC2086
    "$gpeio" track --dataset "$real/davis346_lab.$c" --calib "$calib" --out "$out/${c}_$gates" \
      --force $extra 2>&1 | grep -E "features born|tracker:|frame verification|wrote"
  done
done
cmp -s "$out/aedat4_default/tracks.txt" "$out/bag_default/tracks.txt" || echo "default runs differ"
/usr/bin/python3 "$src/reports/report/real_davis346_tracks.py" --tracks "$out/aedat4_relaxed/tracks.txt" \
  --same-as "$out/bag_relaxed/tracks.txt" --events "$out/conv/events.txt" --imu "$out/conv/imu.txt" \
  --frame "$out/conv/images/frame_00000000.png" --png "$src/reports/frontend/figures/real_davis346_tracks.png"

#!/usr/bin/env bash
# `gpeio run`, `track` and `inspect` on one container of the real DAVIS346 fixture pair
# (real/davis346_lab.bag or .aedat4), opened through the dataset source. The fixture has no
# calibration: the test writes a nominal DAVIS346 pinhole (f = 300 px at the image centre,
# no distortion) and passes it with --calib. 0.13 s of data is too short for the estimator to
# initialise, so `run` must read the events to the end, write its outputs and exit 3 with its
# message (or 0 should it initialise); without --calib it must exit 2 naming --calib. `track`
# with its release gates relaxed must give at least 10 tracks of >= 8 observations over 50 ms.
# Usage: test_readers_cli.sh GPEIO DEFAULT_DATA_DIR bag|aedat4. Exit 77 (skip) without the data.
set -u
gpeio="$1"
data="${GPEIO_SHARED_DATA:-$2}"
ext="$3"
file="$data/real/davis346_lab.$ext"
if [ ! -f "$file" ]; then echo "fixture not found at $file: skipping"; exit 77; fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }
cat >"$tmp/davis346_nominal.yaml" <<'YAML'
cam0:
  camera_model: pinhole
  intrinsics: [300.0, 300.0, 172.5, 129.5]
  distortion_model: none
  distortion_coeffs: []
  resolution: [346, 260]
YAML

"$gpeio" run --dataset "$file" --out "$tmp/nocalib" --quiet >"$tmp/nocalib.log" 2>&1
rc=$?
[ $rc -eq 2 ] || bad "run without --calib exited $rc, expected 2"
grep -q -- "give one with --calib FILE" "$tmp/nocalib.log" || { bad "run without --calib does not name --calib:"; cat "$tmp/nocalib.log"; }
[ ! -e "$tmp/nocalib" ] || bad "run without --calib created its output"

"$gpeio" run --dataset "$file" --calib "$tmp/davis346_nominal.yaml" --out "$tmp/run" --quiet >"$tmp/run.log" 2>&1
rc=$?
if [ $rc -eq 3 ]; then
  grep -q "the estimator did not initialise" "$tmp/run.log" || { bad "run exit 3 without its message:"; cat "$tmp/run.log"; }
elif [ $rc -ne 0 ]; then
  bad "run exited $rc:"; cat "$tmp/run.log"
fi
for f in trajectory.txt covariance.txt states.txt timing.csv failures.txt run.json; do
  [ -f "$tmp/run/$f" ] || bad "run did not write $f"
done
# The front-end read the events up to the last IMU sample (117452 of 117667) and all 3 frames.
/usr/bin/python3 - "$tmp/run/run.json" <<'PY' || bad "run.json does not show the whole recording read"
import json, sys
j = json.load(open(sys.argv[1]))
ok = j["frontend_events"] == 117452 and j["frontend_frames"] == 3 and j["interrupted"] is False
print("run.json:", {k: j[k] for k in ("frontend_events", "frontend_frames", "poses", "interrupted")})
sys.exit(0 if ok else 1)
PY

"$gpeio" track --dataset "$file" --calib "$tmp/davis346_nominal.yaml" --out "$tmp/track" >"$tmp/track.log" 2>&1
rc=$?
[ $rc -eq 0 ] || { bad "track exited $rc:"; cat "$tmp/track.log"; }
grep -q "117667 events, 3 frames" "$tmp/track.log" || { bad "track did not read the whole recording:"; cat "$tmp/track.log"; }
head -1 "$tmp/track/tracks.txt" 2>/dev/null | grep -q "# gpeio tracks v1" || bad "track did not write tracks.txt"
# The release gates (8 px parallax, epipolar RANSAC) hold everything back in 0.13 s of slow
# rotation; relaxed, the tracker's tracks come out: 17 of 38 have >= 8 observations over
# >= 50 ms (reports/frontend/real_davis346.md); at least 10 must.
"$gpeio" track --dataset "$file" --calib "$tmp/davis346_nominal.yaml" --out "$tmp/relaxed" \
  --min-parallax 0 --no-ransac >"$tmp/relaxed.log" 2>&1 || { bad "track with relaxed gates failed:"; cat "$tmp/relaxed.log"; }
long="$(awk '!/^#/ { n[$2]++; if (!($2 in t0)) t0[$2] = $1; t1[$2] = $1 }
             END { k = 0; for (f in n) if (n[f] >= 8 && t1[f] - t0[f] >= 50000000) k++; print k }' \
        "$tmp/relaxed/tracks.txt" 2>/dev/null)"
[ "${long:-0}" -ge 10 ] || { bad "track gave ${long:-no} tracks of >= 8 observations over >= 50 ms, expected >= 10"; cat "$tmp/relaxed.log"; }
# --update-every sets the tracker's update interval: every 10 events gives more updates.
"$gpeio" track --dataset "$file" --calib "$tmp/davis346_nominal.yaml" --out "$tmp/every10" \
  --min-parallax 0 --no-ransac --update-every 10 >"$tmp/every10.log" 2>&1 || { bad "track --update-every 10 failed:"; cat "$tmp/every10.log"; }
u_def="$(grep -o '[0-9]* updates' "$tmp/relaxed.log" | cut -d' ' -f1)"
u_10="$(grep -o '[0-9]* updates' "$tmp/every10.log" | cut -d' ' -f1)"
[ "${u_10:-0}" -gt "${u_def:-0}" ] || bad "track --update-every 10 gave ${u_10:-no} updates, the default ${u_def:-no}: expected more"

out="$("$gpeio" inspect "$file" 2>&1)" || { bad "inspect exited non-zero:"; echo "$out"; }
grep -q "as a dataset" <<<"$out" || { bad "inspect does not show the dataset view:"; echo "$out"; }
grep -q "camera: none in the recording (gpeio run / track need --calib FILE)" <<<"$out" || bad "inspect does not say the camera is missing"
exit $fail

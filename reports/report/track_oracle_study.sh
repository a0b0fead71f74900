#!/usr/bin/env bash
# Which part of the from-events error is the tracker's error process and which the track set:
# for each scene, the back-end (both twins, defaults) on the simulator's ideal tracks, on the
# event tracks, and on the event tracks with their pixels replaced by the truth (exact) or by
# the truth plus independent noise (iid, sigma 0.26 px) (reports/report/track_oracle.py).
# Prints a markdown table: mean position error (% of the path) and rotation RMS (deg) under the
# first-pose alignment, the paper's RMS after an SE(3) fit on the first 5 s (m), and the NEES.
#   reports/report/track_oracle_study.sh GPEIO WORK SCENE...
# WORK holds sim_SCENE (gpeio simulate) and trk_SCENE (gpeio track + eval-tracks --details).
set -euo pipefail
G="$1"; W="$2"; shift 2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$here/eval_text.sh"
echo "| scene | twin | tracks | mean err % | rot RMS deg | RMS 5 s SE(3) m | ANEES pos | ANEES ori |"
echo "|---|---|---|---:|---:|---:|---:|---:|"
for s in "$@"; do
  D="$W/sim_$s"; T="$W/trk_$s"
  for mode in exact iid; do
    [ -f "$W/oracle_${s}_$mode.txt" ] || /usr/bin/python3 "$here/track_oracle.py" --tracks "$T/tracks.txt" \
        --errors "$T/track_errors.csv" --mode $mode --out "$W/oracle_${s}_$mode.txt" >/dev/null
  done
  for m in ct-imu gp-imu; do
    for src in ideal events exact iid; do
      case $src in
        ideal) tr="$D/tracks_ideal.txt";; events) tr="$T/tracks.txt";; *) tr="$W/oracle_${s}_$src.txt";;
      esac
      R="$W/run_${s}_${m}_$src"
      [ -f "$R/trajectory.txt" ] || "$G" run --dataset "$D" --method $m --tracks "$tr" --out "$R" >/dev/null 2>&1
      e1=$("$G" eval --gt "$D/groundtruth_full.txt" --est "$R/trajectory.txt" --cov "$R/covariance.txt" --align posyaw-first)
      e2=$("$G" eval --gt "$D/groundtruth_full.txt" --est "$R/trajectory.txt" --align se3)
      read -r mean rot npos nori <<< "$(eval_row "$e1")"
      rms=$(eval_rms "$e2")
      echo "| $s | $m | $src | $mean | $rot | $rms | $npos | $nori |"
    done
  done
done

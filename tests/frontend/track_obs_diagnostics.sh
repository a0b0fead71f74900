#!/usr/bin/env bash
# gpeio track --obs-diagnostics FILE: one row per observation of tracks.txt, in its order (the
# same t_ns and feature_id line by line), with the tracker's diagnostics of the update that made
# it, and tracks.txt unchanged by it. Checked on a short boxes run: each row's quality is at
# least the tracker's threshold (0.6; lower loses the feature) and at most 1, its track's
# running mean quality too, its batch between the batch-size clamps (5 and 300 events), its age
# non-negative and its batch span positive, and a row after a passed frame check has that
# check's NCC at least the frame check's limit (0.95).
# Usage: track_obs_diagnostics.sh GPEIO SOURCE_DIR
set -eu
gpeio="$1"; src="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
"$gpeio" simulate --scene "$src/scenes/boxes.yaml" --duration 1.5 --seed 3 --out "$tmp/sim" > "$tmp/sim.log" 2>&1 \
  || { cat "$tmp/sim.log"; exit 1; }
"$gpeio" track --dataset "$tmp/sim" --out "$tmp/plain" > /dev/null
"$gpeio" track --dataset "$tmp/sim" --out "$tmp/diag" --obs-diagnostics "$tmp/diag/obs_diag.csv" > /dev/null
cmp "$tmp/plain/tracks.txt" "$tmp/diag/tracks.txt" \
  || { echo "track_obs_diagnostics.sh: --obs-diagnostics changed tracks.txt" >&2; exit 1; }
head -1 "$tmp/diag/obs_diag.csv" | grep -q '^t_ns,feature_id,quality,track_mean_quality,' \
  || { echo "track_obs_diagnostics.sh: unexpected header" >&2; exit 1; }
n=$(grep -vc '^#' "$tmp/diag/tracks.txt"); m=$(($(wc -l < "$tmp/diag/obs_diag.csv") - 1))
echo "tracks.txt: $n observations; obs_diag.csv: $m rows"
[ "$n" -ge 1000 ] && [ "$n" -eq "$m" ] || { echo "track_obs_diagnostics.sh: row count differs" >&2; exit 1; }
cmp <(grep -v '^#' "$tmp/diag/tracks.txt" | awk '{ print $1, $2 }') <(awk -F, 'NR > 1 { print $1, $2 }' "$tmp/diag/obs_diag.csv") \
  || { echo "track_obs_diagnostics.sh: rows not in tracks.txt's order" >&2; exit 1; }
awk -F, 'NR == 1 { next }
  { if ($3 < 0.6 || $3 > 1 || $4 < 0.6 || $4 > 1 || $7 < 5 || $7 > 300 || $12 < 0 || $11 <= 0) bad++
    if ($13 > 0) { checked++; if ($14 < 0.95) bad++ } }
  END { printf "rows after a passed frame check: %d, out of range: %d\n", checked, bad; exit !(bad == 0 && checked > 0) }' \
  "$tmp/diag/obs_diag.csv"

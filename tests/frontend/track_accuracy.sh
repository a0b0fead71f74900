#!/usr/bin/env bash
# End-to-end front-end accuracy: simulate 2 s of the shapes scene (seed 1), run `gpeio track`
# and `gpeio eval-tracks`, and require the mean track error below MAX_PX (default 0.6 px;
# measured 0.43 px on 4 s, see reports/frontend/tracking_accuracy.md).
# Usage: track_accuracy.sh GPEIO SOURCE_DIR [MAX_PX]
set -eu
gpeio="$1"; src="$2"; max="${3:-0.6}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
"$gpeio" simulate --scene "$src/scenes/shapes.yaml" --duration 2 --seed 1 --out "$tmp/sim" > "$tmp/sim.log" 2>&1 \
  || { cat "$tmp/sim.log"; exit 1; }
"$gpeio" track --dataset "$tmp/sim" --out "$tmp/trk" 2> "$tmp/track.err"
"$gpeio" eval-tracks --dataset "$tmp/sim" --tracks "$tmp/trk/tracks.txt" --out "$tmp/trk"
mean="$(sed -n 's/.*"mean_error_px": *\([0-9.eE+-]*\).*/\1/p' "$tmp/trk/track_accuracy.json")"
tracks="$(sed -n 's/.*"tracks": *\([0-9]*\).*/\1/p' "$tmp/trk/track_accuracy.json")"
echo "mean track error $mean px over $tracks tracks (threshold $max px)"
awk -v m="$mean" -v t="$tracks" -v x="$max" 'BEGIN { exit !(m != "" && m < x && t >= 20) }'

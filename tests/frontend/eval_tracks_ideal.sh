#!/usr/bin/env bash
# Validation of `gpeio eval-tracks` (its definition is in tools/cmd_eval_tracks.cpp): the
# simulator's ideal tracks of the boxes scene (exact projections + 0.5 px Gaussian noise; boxes
# has silhouette corners and occlusions) must score near the noise level, sigma sqrt(pi/2) =
# 0.63 px, with the default anchor: below MAX_PX (default 0.8). The old first-ray anchor must
# score worse (it counts the first observation's noise twice and, at silhouettes, can put the
# point on the wrong surface). --details: each track's first observation, against the point
# refined on the later ones alone (track_first_errors.csv), carries the same noise: its mean
# error is near 0.63 px too and its mean error vector (the bias) within 0.15 px of zero.
# Usage: eval_tracks_ideal.sh GPEIO SOURCE_DIR [MAX_PX]
set -eu
gpeio="$1"; src="$2"; max="${3:-0.8}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
"$gpeio" simulate --scene "$src/scenes/boxes.yaml" --duration 3 --seed 2 --no-render --out "$tmp/sim" > "$tmp/sim.log" 2>&1 \
  || { cat "$tmp/sim.log"; exit 1; }
num() { sed -n "s/.*\"$2\": *\([0-9.eE+-]*\).*/\1/p" "$1"; }
"$gpeio" eval-tracks --dataset "$tmp/sim" --tracks "$tmp/sim/tracks_ideal.txt" --out "$tmp/best" --details > /dev/null
"$gpeio" eval-tracks --dataset "$tmp/sim" --tracks "$tmp/sim/tracks_ideal.txt" --out "$tmp/first" --anchor first > /dev/null
best="$(num "$tmp/best/track_accuracy.json" mean_error_px)"
first="$(num "$tmp/first/track_accuracy.json" mean_error_px)"
n="$(num "$tmp/best/track_accuracy.json" evaluated_observations)"
echo "ideal boxes tracks: mean error $best px (best anchor), $first px (first-ray anchor), $n observations; limit $max px"
awk -v b="$best" -v f="$first" -v x="$max" -v n="$n" 'BEGIN { exit !(b != "" && b > 0.5 && b < x && f > b && n >= 1000) }' \
  || { echo "eval_tracks_ideal.sh: the later observations score outside the limits" >&2; exit 1; }
read -r fn fmean fbias <<< "$(awk -F, 'NR > 1 { du = $5 - $7; dv = $6 - $8; s += sqrt(du * du + dv * dv); su += du; sv += dv; n++ }
  END { if (n) printf "%d %.4f %.4f\n", n, s / n, sqrt((su / n) ^ 2 + (sv / n) ^ 2) }' "$tmp/best/track_first_errors.csv")"
echo "first observations: $fn tracks, mean error $fmean px, mean error vector length $fbias px"
awk -v n="$fn" -v m="$fmean" -v b="$fbias" -v x="$max" 'BEGIN { exit !(n >= 100 && m > 0.5 && m < x && b < 0.15) }'

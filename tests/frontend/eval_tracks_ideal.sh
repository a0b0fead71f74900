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
# --patch-depths H: each row's largest relative depth step between neighbouring rays of a 9 x 9
# grid spanning +-H px about its true pixel, the other columns unchanged. Boxes' patches straddle
# its silhouettes: at H = 12 (the tracker's 25 x 25 patch) a share of the rows steps by more than
# 0.3 (an occlusion edge: the depth ratio of a box against the floor behind it, minus 1; a plane
# steps far less between rays 3 px apart unless it is seen nearly edge-on), and at H = 1 a far
# smaller one (a 3 px patch meets fewer edges).
"$gpeio" eval-tracks --dataset "$tmp/sim" --tracks "$tmp/sim/tracks_ideal.txt" --out "$tmp/pd12" --details --patch-depths 12 > /dev/null
"$gpeio" eval-tracks --dataset "$tmp/sim" --tracks "$tmp/sim/tracks_ideal.txt" --out "$tmp/pd1" --details --patch-depths 1 > /dev/null
cmp <(cut -d, -f1-8 "$tmp/pd12/track_errors.csv") "$tmp/best/track_errors.csv" \
  || { echo "eval_tracks_ideal.sh: --patch-depths changed the other columns" >&2; exit 1; }
share() { awk -F, -v q="$2" 'NR == 1 { if ($9 != "patch_depth_step") exit 1; next } { n++; if ($9 + 0 >= q) k++ } END { if (!n) exit 1; printf "%.4f\n", k / n }' "$1"; }
e12="$(share "$tmp/pd12/track_errors.csv" 0.3)"; e1="$(share "$tmp/pd1/track_errors.csv" 0.3)"
echo "patch depth step >= 0.3: $e12 of the rows at H = 12 px, $e1 at H = 1 px"
awk -v a="$e12" -v b="$e1" 'BEGIN { exit !(a > 0.05 && a > 3 * b) }' \
  || { echo "eval_tracks_ideal.sh: the patch depth steps do not mark boxes' silhouettes" >&2; exit 1; }
# Without --details there is no track_errors.csv for the column: refused by name, nothing written.
if "$gpeio" eval-tracks --dataset "$tmp/sim" --tracks "$tmp/sim/tracks_ideal.txt" --out "$tmp/pd_alone" \
    --patch-depths 12 > /dev/null 2> "$tmp/pd_alone.err"; then
  echo "eval_tracks_ideal.sh: --patch-depths without --details was accepted" >&2; exit 1
fi
grep -q -- "--details" "$tmp/pd_alone.err" && [ ! -e "$tmp/pd_alone/track_accuracy.json" ] \
  || { echo "eval_tracks_ideal.sh: --patch-depths alone did not name --details:" >&2; cat "$tmp/pd_alone.err" >&2; exit 1; }

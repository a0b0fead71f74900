#!/usr/bin/env bash
# A front-end variant on the fixed simulated datasets (reports/frontend/track_set.md): for each
# DATA/sim_SCENE_SEED, `gpeio track --lifecycle` with the extra arguments into WORK/trk_SCENE_SEED,
# `gpeio eval-tracks --details` of it and (once, kept in WORK/..) of the ideal tracks, the
# exact-pixel oracle of it (track_oracle.py --mode exact) into WORK/exact/trk_SCENE_SEED, then
# the track_set.py tables (label LABEL) and the back-end on the event and the exact-pixel tracks
# (track_variants.sh, both twins, defaults). Existing outputs are reused.
#   reports/report/track_life.sh GPEIO DATA WORK LABEL "SEEDS" "SCENES" [gpeio track args...]
#   e.g. ... build/tools/gpeio D W border "101 102 103 104" "shapes poster boxes room" --border-margin 2
set -euo pipefail
G="$1"; D="$2"; W="$3"; label="$4"; seeds="$5"; scenes="$6"; shift 6
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
I="$W/../ideal"
mkdir -p "$W/exact" "$I"
cases=()
for s in $scenes; do
  for seed in $seeds; do
    tag=${s}_$seed; d="$D/sim_$tag"; t="$W/trk_$tag"
    [ -d "$d" ] || { echo "track_life.sh: missing dataset $d" >&2; exit 2; }
    ln -sfn "$d" "$W/sim_$tag"; ln -sfn "$d" "$W/exact/sim_$tag"
    [ -f "$t/tracks.txt" ] || "$G" track --dataset "$d" --out "$t" --lifecycle "$@" > "$t.log" 2>&1
    [ -f "$t/track_errors.csv" ] || "$G" eval-tracks --dataset "$d" --tracks "$t/tracks.txt" --out "$t" --details > "$t.eval.log" 2>&1
    [ -f "$I/$tag/track_errors.csv" ] || "$G" eval-tracks --dataset "$d" --tracks "$d/tracks_ideal.txt" --out "$I/$tag" --details > "$I/$tag.log" 2>&1
    size=$(sed -n 's/^ *resolution: *\[ *\([0-9]*\) *, *\([0-9]*\) *\].*/\1 \2/p' "$d/camera.yaml" | head -1)
    [ -n "$size" ] || { echo "track_life.sh: no 'resolution: [W, H]' in $d/camera.yaml" >&2; exit 2; }
    mkdir -p "$W/exact/trk_$tag"
    [ -f "$W/exact/trk_$tag/tracks.txt" ] || /usr/bin/python3 "$here/track_oracle.py" --tracks "$t/tracks.txt" \
        --errors "$t/track_errors.csv" --mode exact --image-size $size --out "$W/exact/trk_$tag/tracks.txt" > /dev/null
    cases+=(--case "$s" "$d" "$t" "$I/$tag")
  done
done
/usr/bin/python3 "$here/track_set.py" "${cases[@]}" --label "$label" > "$W/track_set.md"
"$here/track_variants.sh" "$G" "$W" events > "$W/variants_events.md"
"$here/track_variants.sh" "$G" "$W/exact" exact > "$W/variants_exact.md"
cat "$W/track_set.md" "$W/variants_events.md" "$W/variants_exact.md"

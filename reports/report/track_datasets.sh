#!/usr/bin/env bash
# The fixed datasets and event tracks that track_variants.sh runs back-end variants on: for
# each scene and seed, `gpeio simulate` (10 s) into WORK/sim_SCENE_SEED and `gpeio track` into
# WORK/trk_SCENE_SEED (the tracks `gpeio run` makes from events). Existing ones are kept.
#   reports/report/track_datasets.sh GPEIO WORK "SEEDS" [SCENES...]
#   e.g. ... build/tools/gpeio W "101 102 103 104" shapes poster boxes room
set -euo pipefail
G="$1"; W="$2"; seeds="$3"; shift 3
scenes=("$@"); [ ${#scenes[@]} -gt 0 ] || scenes=(shapes poster boxes room)
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
mkdir -p "$W"
for seed in $seeds; do
  for s in "${scenes[@]}"; do
    d="$W/sim_${s}_$seed"; t="$W/trk_${s}_$seed"
    [ -d "$d" ] || "$G" simulate --scene "$root/scenes/$s.yaml" --duration 10 --seed "$seed" --out "$d" > "$d.log" 2>&1
    [ -f "$t/tracks.txt" ] || "$G" track --dataset "$d" --out "$t" > "$t.log" 2>&1
    echo "$s $seed done"
  done
done

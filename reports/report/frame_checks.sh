#!/usr/bin/env bash
# The frame checks of a front-end variant against the truth (reports/frontend/track_set.md): for
# each DATA/sim_SCENE_SEED, `gpeio track --checks-out` with the extra arguments into
# WORK/chk_SCENE_SEED, then frame_checks.py (birth-point truth, label LABEL) on all of them.
# Existing outputs are reused.
#   reports/report/frame_checks.sh GPEIO DATA WORK LABEL "SEEDS" "SCENES" [gpeio track args...]
#   e.g. ... build/tools/gpeio D W noreanchor "101 102 103 104" "shapes poster boxes room" --reanchor 1
set -euo pipefail
G="$1"; D="$2"; W="$3"; label="$4"; seeds="$5"; scenes="$6"; shift 6
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$W"
cases=()
for s in $scenes; do
  for seed in $seeds; do
    tag=${s}_$seed; d="$D/sim_$tag"; c="$W/chk_$tag"
    [ -d "$d" ] || { echo "frame_checks.sh: missing dataset $d" >&2; exit 2; }
    [ -f "$c/checks.csv" ] || "$G" track --dataset "$d" --out "$c" --checks-out "$c/checks.csv" --force "$@" > "$c.log" 2>&1
    cases+=(--case "$s" "$d" "$c/checks.csv" -)
  done
done
/usr/bin/python3 "$here/frame_checks.py" --gpeio "$G" --work "$W/truth" --label "$label" "${cases[@]}"

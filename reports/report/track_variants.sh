#!/usr/bin/env bash
# A back-end variant on fixed event tracks: both twins on every WORK/sim_SCENE_SEED dataset with
# its WORK/trk_SCENE_SEED/tracks.txt (gpeio track), the extra `gpeio run` arguments given, then
# the mean over seeds per scene and twin of the mean position error (% of the path, first-pose
# alignment), the single-run NEES (position, orientation; time averages) and the restarts.
# Runs are kept in WORK/v_NAME_* and reused.
#   reports/report/track_variants.sh GPEIO WORK NAME [gpeio run args...]
#   e.g. ... build/tools/gpeio W ps10 --set assumed_pixel_sigma=1.0
set -euo pipefail
G="$1"; W="$2"; name="$3"; shift 3
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/eval_text.sh"
rows="$W/v_$name.rows"
: > "$rows"
for d in "$W"/sim_*_*; do
  [ -d "$d" ] || continue
  tag=${d##*/sim_}
  [ -f "$W/trk_$tag/tracks.txt" ] || continue
  for m in gp-imu ct-imu; do
    R="$W/v_${name}_${m}_$tag"
    [ -f "$R/trajectory.txt" ] || "$G" run --dataset "$d" --method $m --tracks "$W/trk_$tag/tracks.txt" \
        --quiet "$@" --out "$R" > "$R.log" 2>&1
    e=$("$G" eval --gt "$d/groundtruth_full.txt" --est "$R/trajectory.txt" --cov "$R/covariance.txt" --align posyaw-first 2>&1)
    read -r mean _rot npos nori <<< "$(eval_row "$e")"
    nees="$npos $nori"
    nf=$(grep -vc '^#' "$R/failures.txt" || true)
    echo "$m ${tag%_*} $mean $nees $nf" >> "$rows"
  done
done
/usr/bin/python3 - "$rows" "$name" "$*" <<'PY'
import collections, sys
rows = collections.defaultdict(list)
for line in open(sys.argv[1]):
    m, scene, mean, npos, nori, nf = line.split()
    rows[(scene, m)].append((float(mean), float(npos), float(nori), int(nf)))
print(f"| variant | scene | twin | seeds | mean err % | NEES pos | NEES ori | restarts |")
print("|---|---|---|---:|---:|---:|---:|---:|")
for (scene, m), v in sorted(rows.items()):
    n = len(v)
    print(f"| {sys.argv[2]} `{sys.argv[3]}` | {scene} | {m} | {n} | {sum(x[0] for x in v) / n:.3f} | "
          f"{sum(x[1] for x in v) / n:.2f} | {sum(x[2] for x in v) / n:.2f} | {sum(x[3] for x in v)} |")
PY

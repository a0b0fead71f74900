#!/usr/bin/env bash
# Rebuilds this folder's table1.md / table1.csv / manifest.json (README.md says what they are):
#   reports/results/table1_simulated/REGENERATE.sh OUT   (OUT: a new folder outside the repository)
# Uses build/tools/gpeio and GPEIO_SHARED_DATA (default ../shared/data) for the poster replay.
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
out="${1:?usage: REGENERATE.sh OUT (a new folder)}"
[[ -e "$out" ]] && { echo "REGENERATE.sh: $out exists; give a new folder" >&2; exit 2; }
gpeio="$src/build/tools/gpeio"
[[ -x "$gpeio" ]] || { echo "REGENERATE.sh: $gpeio not built" >&2; exit 2; }
export GPEIO_SHARED_DATA="${GPEIO_SHARED_DATA:-$src/../shared/data}"
mkdir -p "$out/data"
"$gpeio" simulate --scene "$src/scenes/poster.yaml" --duration 15 --seed 1 \
    --set renderer.backend=cpu_planar --format bag --out "$out/data/poster_6dof.bag"
"$gpeio" simulate --scene "$src/scenes/shapes.yaml" --duration 10 --seed 1 \
    --set renderer.backend=cpu_planar --out "$out/data/shapes_6dof"
"$gpeio" table1 --data "$out/data" --out "$out/out" --jobs 2 --timeout 1800
echo "written: $out/out/table1.md (compare with $src/reports/results/table1_simulated/table1.md)"

#!/usr/bin/env bash
# Do two gpeio builds give the same default outputs? Simulates poster and boxes (6 s, seed 1)
# with the first, runs both twins from the ideal tracks and from the events with each build
# (default settings) and compares trajectory.txt, covariance.txt and states.txt with cmp.
# Used to check that a restructuring leaves the default outputs byte-identical.
#   GPEIO_SHARED_DATA=../shared/data tests/backend/same_default_outputs.sh GPEIO_A GPEIO_B OUT_DIR
# Exit 0 when every file is identical, 1 otherwise (the differing files are listed).
set -eu
a="$1"; b="$2"; out="$3"
src="$(cd "$(dirname "$0")/../.." && pwd)"
mkdir -p "$out"
for s in poster boxes; do
  [ -d "$out/ds_$s" ] || "$a" simulate --scene "$src/scenes/$s.yaml" --duration 6 --seed 1 \
                           --out "$out/ds_$s" > "$out/sim_$s.log"
done
for build in a b; do
  exe="$a"; [ $build = b ] && exe="$b"
  for s in poster boxes; do for m in ct-imu gp-imu; do
    "$exe" run --dataset "$out/ds_$s" --method $m --tracks "$out/ds_$s/tracks_ideal.txt" \
      --out "$out/$build/${s}_${m}_ideal" --force --quiet > /dev/null
    "$exe" run --dataset "$out/ds_$s" --method $m --out "$out/$build/${s}_${m}_events" \
      --force --quiet > /dev/null
  done; done
done
same=1
for d in "$out"/a/*/; do
  n="$(basename "$d")"
  for f in trajectory.txt covariance.txt states.txt; do
    cmp -s "$out/a/$n/$f" "$out/b/$n/$f" || { echo "differs: $n/$f"; same=0; }
  done
done
[ $same = 1 ] && echo "identical: $(ls -d "$out"/a/*/ | wc -l) runs x 3 files"
[ $same = 1 ]

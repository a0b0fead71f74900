#!/usr/bin/env bash
# Instruction counts (valgrind callgrind: repeatable on a loaded machine) of `gpeio track` for
# two binaries on the first 3 s of poster and room (seed 1), the tracks of both compared byte
# for byte, and the per-function table (callgrind_table.py) of each scene.
#   usage: tracker_cpu.sh BEFORE_GPEIO AFTER_GPEIO WORK_DIR
# Needs GPEIO_SHARED_DATA (poster's trajectory). Prints markdown; the outputs stay in WORK_DIR.
set -euo pipefail
if [ $# -ne 3 ]; then
  sed -n 2,6p "$0" >&2
  exit 2
fi
before=$1 after=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
scenes=$(cd "$here/../../scenes" && pwd)
for b in "$before" "$after"; do
  [ -x "$b" ] || { echo "tracker_cpu.sh: $b is not an executable gpeio" >&2; exit 2; }
done
mkdir -p "$work"
for scene in poster room; do
  data=$work/${scene}3
  [ -f "$data/events.txt" ] ||
    "$after" simulate --scene "$scenes/$scene.yaml" --duration 3 --seed 1 --out "$data" >"$data.log" 2>&1
  for tag in before after; do
    bin=$before
    [ $tag = after ] && bin=$after
    rm -rf "$work/${scene}_$tag"
    valgrind --tool=callgrind --callgrind-out-file="$work/${scene}_$tag.callgrind" \
      "$bin" track --dataset "$data" --out "$work/${scene}_$tag" >"$work/${scene}_$tag.log" 2>&1
  done
  echo "### $scene, 3 s, seed 1"
  echo
  if cmp -s "$work/${scene}_before/tracks.txt" "$work/${scene}_after/tracks.txt"; then
    echo "tracks.txt: byte-identical ($(wc -l <"$work/${scene}_after/tracks.txt") lines)"
  else
    echo "tracks.txt: DIFFERENT"
  fi
  echo
  python3 "$here/callgrind_table.py" "$work/${scene}_before.callgrind" "$work/${scene}_after.callgrind" 0.01
  echo
done

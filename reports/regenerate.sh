#!/bin/bash
# Rebuilds the committed report of a study from the repository and says what changed:
#   reports/regenerate.sh STUDY [--jobs N] [--out DIR] [--smoke]
# STUDY is reports/studies/STUDY.yaml. Nothing is built: the script uses BUILD/tools/gpeio
# (BUILD: $GPEIO_BUILD_DIR, default build/) and refuses a binary built from another commit
# than HEAD. It runs `gpeio montecarlo` into DIR/study (DIR: --out, which must not exist or be
# empty, default a fresh temporary folder), then each command of the study file's `report:`
# list with DIR set to that folder, GPEIO to the binary and RESULTS to DIR/results (in place of
# reports/results), and compares every file they made with the committed one of the same path
# (markdown tables cell by cell, JSON by value). --smoke runs one seed of 3 s per scene (sparse
# ideal tracks, one value per sweep): a test of the recipe, not of its numbers.
# Exit: 0 done (the summary says what differs), 2 bad usage or input, else the failing step's.
set -euo pipefail

usage() {  # usage [EXIT]: the first lines of this header; 2 (bad usage) unless told
  sed -n '2,3p' "$0" | sed 's/^# *//' >&2
  exit "${1:-2}"
}
die() {
  echo "regenerate: error: $*" >&2
  exit 2
}

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
study="" jobs=2 out="" smoke=0
while (($#)); do
  case "$1" in
    --jobs) (($# >= 2)) || usage; jobs=$2; shift 2 ;;
    --out) (($# >= 2)) || usage; out=$2; shift 2 ;;
    --smoke) smoke=1; shift ;;
    -h | --help) usage 0 ;;
    -*) die "unknown option '$1' (allowed: --jobs N, --out DIR, --smoke)" ;;
    *) [ -z "$study" ] || die "one STUDY only (got '$study' and '$1')"; study=$1; shift ;;
  esac
done
[ -n "$study" ] || usage
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || die "--jobs '$jobs': expected a positive whole number"
study=${study%.yaml}
study=${study##*/}
study_file="$repo/reports/studies/$study.yaml"
[ -f "$study_file" ] || die "no study file reports/studies/$study.yaml (the committed studies: $(cd "$repo/reports/studies" && ls -- *.yaml | sed 's/\.yaml$//' | tr '\n' ' '))"

build=${GPEIO_BUILD_DIR:-$repo/build}
gpeio="$build/tools/gpeio"
[ -x "$gpeio" ] || die "'$gpeio' does not exist; build it first: cmake --build $build --target gpeio"
# The binary's source version (tools/source_version.cmake): `git describe --always --dirty`.
version_h="$build/tools/generated/gpeio_source_version.h"
built=$(sed -n 's/^#define GPEIO_SOURCE_VERSION "\(.*\)"$/\1/p' "$version_h" 2>/dev/null || true)
head=$(git -C "$repo" rev-parse HEAD 2>/dev/null) || die "'$repo' is not a git checkout"
built_commit=$(sed -E 's/-dirty$//; s/.*-g([0-9a-f]+)$/\1/' <<<"$built")
built_full=$(git -C "$repo" rev-parse --verify -q "${built_commit:-none}^{commit}" 2>/dev/null || true)
if [ "$built_full" != "$head" ]; then
  die "'$gpeio' was built from '${built:-an unknown tree}', HEAD is $(git -C "$repo" describe --always --dirty); rebuild it: cmake --build $build --target gpeio"
fi
[[ "$built" != *-dirty ]] || echo "regenerate: warning: '$gpeio' was built from a modified tree ($built)" >&2
[ -z "$(git -C "$repo" status --porcelain -- reports/studies reports/report)" ] ||
  echo "regenerate: warning: reports/studies or reports/report has uncommitted changes" >&2

tool=(/usr/bin/python3 "$repo/reports/report/regenerate_tool.py")
mapfile -d '' cmds < <("${tool[@]}" commands "$study_file") || exit 2
((${#cmds[@]})) || die "$study_file: key 'report': no command"

if [ -z "$out" ]; then
  out=$(mktemp -d "${TMPDIR:-/tmp}/regenerate_${study}_XXXXXX")
elif [ -e "$out" ] && [ -n "$(ls -A -- "$out" 2>/dev/null)" ]; then
  die "--out '$out' exists and is not empty; give a new folder (nothing is overwritten)"
fi
mkdir -p "$out/results"
out=$(cd "$out" && pwd)
run_study=$study_file
if ((smoke)); then
  run_study="$out/smoke_$study.yaml"
  "${tool[@]}" smoke "$study_file" "$run_study"
fi
# The report commands write into RESULTS/<folder>/ like they would into reports/results/.
(cd "$repo/reports/results" && find . -mindepth 1 -type d) | while read -r d; do mkdir -p "$out/results/$d"; done

echo "regenerate: $study at $(git -C "$repo" describe --always --dirty), gpeio $built -> $out" >&2
cd "$repo"
"$gpeio" montecarlo --study "$run_study" --out "$out/study" --jobs "$jobs"
export DIR="$out/study" GPEIO="$gpeio" RESULTS="$out/results"
for c in "${cmds[@]}"; do
  echo "regenerate: $c" >&2
  bash -euo pipefail -c "$c" || { rc=$?; echo "regenerate: error: report command failed (exit $rc): $c" >&2; exit "$rc"; }
done
find "$out/results" -type d -empty -delete
echo "regenerate: $study: the files made against the committed reports/results/:"
"${tool[@]}" diff "$repo/reports/results" "$out/results"
echo "regenerate: outputs in $out"

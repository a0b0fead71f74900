#!/usr/bin/env bash
# `gpeio convert` on the real recordings: the ECD folder it writes reads back with the counts
# of the recording; an existing output is refused; a cut recording fails and leaves nothing.
# Usage: convert_fixtures.sh GPEIO DEFAULT_DATA_DIR. Exit 77 (skip) when the data is absent.
set -u
gpeio="$1"
data="${GPEIO_SHARED_DATA:-$2}"
if [ ! -d "$data" ]; then echo "shared data not found at $data: skipping"; exit 77; fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # description, then the command's exit status
  if [ "$2" != "0" ]; then echo "FAIL: $1"; fail=1; fi
}
for f in davis346_lab.aedat4 davis346_lab.bag; do
  out="$tmp/${f//./_}"
  "$gpeio" convert "$data/real/$f" --out "$out" >/dev/null; check "convert $f exits 0" $?
  insp="$("$gpeio" inspect "$out")"
  grep -q "events: 117667" <<<"$insp"; check "$f: events.txt holds 117667 events" $?
  grep -q "IMU samples: 130" <<<"$insp"; check "$f: imu.txt holds 130 samples" $?
  grep -q "images: 3 (all files present)" <<<"$insp"; check "$f: images.txt lists 3 frames" $?
  "$gpeio" convert "$data/real/$f" --out "$out" 2>/dev/null; [ $? = 2 ]; check "$f: an existing output is refused" $?
done
cmp -s "$tmp/davis346_lab_aedat4/images/frame_00000002.png" "$tmp/davis346_lab_bag/images/frame_00000002.png"
check "both recordings give the same PNG frames" $?
head -c 600000 "$data/real/davis346_lab.bag" >"$tmp/cut.bag"
"$gpeio" convert "$tmp/cut.bag" --out "$tmp/cut" 2>"$tmp/err"; [ $? = 1 ]; check "a cut bag exits 1" $?
grep -q "cut.bag" "$tmp/err"; check "the error names the file" $?
[ ! -e "$tmp/cut" ] && [ ! -e "$tmp/cut.partial" ]; check "a failed conversion leaves no folder" $?
"$gpeio" convert "$data/real/README.md" --out "$tmp/readme" 2>/dev/null; [ $? = 2 ]; check "a text file is refused" $?
exit $fail

#!/usr/bin/env bash
# Which event observations cost the accuracy (reports/frontend/track_set.md, section 6): for each
# partial oracle of track_oracle.py (only the gross errors, the young observations, the ones before
# the first frame check, the tracks the front-end dropped later replaced by the truth; or each
# track's bias removed; or the trail along the motion removed; or the tracked pixels perturbed by
# something neutral) a track file per dataset from TRK/trk_SCENE_SEED (gpeio track, --lifecycle for
# the doomed modes, and eval-tracks --details), then the back-end on it (track_variants.sh, both twins, defaults)
# into WORK/MODE. Existing outputs are reused. Prints the track_variants.sh table per mode.
#   reports/report/track_oracle_parts.sh GPEIO TRK WORK "SEEDS" "SCENES" [MODE...]
#   MODE: gross2 gross3 young50 young200 unchecked doomed debias (default: these), or
#   unchecked-drop young50-drop young20-drop doomed-drop (the selected observations dropped, not replaced),
#   exact (every observation), along (each observation's along-motion error removed), along-mean
#   (each track's mean along-motion error removed), along-line (each track's least-squares line in
#   time through its along-motion errors removed; track_set.md, section 14), jitter20 / jitter20b (iid N(0, 0.02^2) px per
#   axis, seeds 1 / 2), offset50 / offset50b (a 0.05 px shift per track in a random direction,
#   seeds 1 / 2), lead30 / lead50 (every observation moved 0.03 / 0.05 px forward along its true
#   motion) (track_set.md, section 9); exact for a subset only, the rest tracked: early / late
#   (observed before / from 2.75 s), short / long (tracks living under / from 0.5 s), centre /
#   periphery (truth under / from 100 px from the principal point), or exact re-stamped: lag05 /
#   lead05 (the truth 0.5 ms before / after each stamp) (track_set.md, section 11); young50-early /
#   young50-late (the observations younger than 0.05 s, observed before / from 2.75 s), young20-drop
#   (those younger than 0.02 s dropped) (track_set.md, section 14); along-young / along-old (the
#   along-motion error removed from the observations younger than / from 0.05 s), edge / edge-along
#   / flat-along / edge-drop (the tracks whose patch straddles an occlusion edge at some observation,
#   stepmax >= 0.3: exact, their along-motion error removed, the others' along-motion error removed,
#   those tracks dropped; needs eval-tracks --patch-depths 12) (track_set.md, section 16)
set -euo pipefail
G="$1"; T="$2"; W="$3"; seeds="$4"; scenes="$5"; shift 5
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
modes=("$@")
[ ${#modes[@]} -gt 0 ] || modes=(gross2 gross3 young50 young200 unchecked doomed debias)
for mode in "${modes[@]}"; do
  case $mode in
    gross2) args=(--mode exact-gross --threshold 2);;
    gross3) args=(--mode exact-gross --threshold 3);;
    young50) args=(--mode exact-young --age 0.05);;
    young200) args=(--mode exact-young --age 0.2);;
    unchecked) args=(--mode exact-unchecked);;
    doomed) args=(--mode exact-doomed);;
    debias) args=(--mode debias);;
    unchecked-drop) args=(--mode exact-unchecked --drop-selected);;
    young50-drop) args=(--mode exact-young --age 0.05 --drop-selected);;
    young20-drop) args=(--mode exact-young --age 0.02 --drop-selected);;
    young50-early) args=(--mode exact-young --age 0.05 --select "t<2.75");;
    young50-late) args=(--mode exact-young --age 0.05 --select "t>=2.75");;
    doomed-drop) args=(--mode exact-doomed --drop-selected);;
    exact) args=(--mode exact);;
    along) args=(--mode exact-along);;
    along-mean) args=(--mode debias-along);;
    along-line) args=(--mode detrend-along);;
    lead30) args=(--mode lead-along --shift 0.03);;
    lead50) args=(--mode lead-along --shift 0.05);;
    jitter20) args=(--mode jitter --sigma 0.02 --seed 1);;
    jitter20b) args=(--mode jitter --sigma 0.02 --seed 2);;
    offset50) args=(--mode offset --shift 0.05 --seed 1);;
    offset50b) args=(--mode offset --shift 0.05 --seed 2);;
    early) args=(--mode exact --select "t<2.75");;
    late) args=(--mode exact --select "t>=2.75");;
    short) args=(--mode exact --select "life<0.5");;
    long) args=(--mode exact --select "life>=0.5");;
    centre) args=(--mode exact --select "radius<100");;
    periphery) args=(--mode exact --select "radius>=100");;
    lag05) args=(--mode exact --time-shift -0.0005);;
    along-young) args=(--mode exact-along --select "age<0.05");;
    along-old) args=(--mode exact-along --select "age>=0.05");;
    edge) args=(--mode exact --select "stepmax>=0.3");;
    edge-along) args=(--mode exact-along --select "stepmax>=0.3");;
    flat-along) args=(--mode exact-along --select "stepmax<0.3");;
    edge-drop) args=(--mode exact-gross --threshold 0 --drop-selected --select "stepmax>=0.3");;
    lead05) args=(--mode exact --time-shift 0.0005);;
    *) echo "track_oracle_parts.sh: unknown mode '$mode' (see the header)" >&2; exit 2;;
  esac
  for s in $scenes; do
    for seed in $seeds; do
      tag=${s}_$seed; d="$T/sim_$tag"; t="$T/trk_$tag"; o="$W/$mode/trk_$tag"
      [ -f "$t/track_errors.csv" ] || { echo "track_oracle_parts.sh: $t needs track_errors.csv" >&2; exit 2; }
      life=()
      if [[ $mode == doomed* ]]; then
        [ -f "$t/track_lifecycle.csv" ] || { echo "track_oracle_parts.sh: $t needs track_lifecycle.csv" >&2; exit 2; }
        life=(--lifecycle "$t/track_lifecycle.csv")
      fi
      size=$(sed -n 's/^ *resolution: *\[ *\([0-9]*\) *, *\([0-9]*\) *\].*/\1 \2/p' "$d/camera.yaml" | head -1)
      [ -n "$size" ] || { echo "track_oracle_parts.sh: no 'resolution: [W, H]' in $d/camera.yaml" >&2; exit 2; }
      pp=()
      if [[ $mode == centre || $mode == periphery ]]; then
        pp=($(sed -n 's/^ *intrinsics: *\[ *[^,]*, *[^,]*, *\([^,]*\), *\([^] ]*\) *\].*/\1 \2/p' "$d/camera.yaml" | head -1))
        [ ${#pp[@]} -eq 2 ] || { echo "track_oracle_parts.sh: no 'intrinsics: [fx, fy, cx, cy]' in $d/camera.yaml" >&2; exit 2; }
        pp=(--principal-point "${pp[@]}")
      fi
      mkdir -p "$o"
      ln -sfn "$(readlink -f "$d")" "$W/$mode/sim_$tag"
      [ -f "$o/tracks.txt" ] || /usr/bin/python3 "$here/track_oracle.py" --tracks "$t/tracks.txt" \
          --errors "$t/track_errors.csv" "${life[@]}" --frames "$d/images.txt" \
          --image-size $size "${args[@]}" "${pp[@]}" --out "$o/tracks.txt" > "$o.log"
    done
  done
  "$here/track_variants.sh" "$G" "$W/$mode" "$mode"
done

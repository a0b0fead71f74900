# Whole sequences: both twins on poster (real ECD poster_6dof motion, its whole 59.5 s) and
# boxes (59.5 s of a circle around textured boxes), ideal tracks (ground-truth projections + 0.5 px
# noise at asynchronous times), DAVIS IMU noise, automatic initialisation, default back-end
# (window 40 knots, solve every 4 knots). 2 seeds. The room flight (40 s) is whole_room.yaml.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/whole_sequences.yaml --out DIR --jobs 2
#   reports/regenerate.sh whole_sequences   (runs it, then the `report:` commands below)
name: whole_sequences
description: whole 59.5 s runs of both twins on poster and boxes, ideal tracks
scenes: [poster, boxes]
duration_s: 59.5
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 2}
input: ideal
timeout_s: 1800
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '"$GPEIO" report "$DIR" --out "$RESULTS/whole_sequences"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --out "$RESULTS/whole_sequences/consistency.md"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/whole_sequences/consistency_posyaw_first.md"'

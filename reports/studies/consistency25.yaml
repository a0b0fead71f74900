# Consistency and accuracy over 25 noise seeds (issues 5 and 7): both twins on every shipped
# scene, 10 s each, ideal tracks (ground-truth projections + 0.5 px noise at asynchronous
# times), DAVIS IMU noise, automatic initialisation, default back-end and scene settings.
# The report's Monte-Carlo NEES (average over the 25 runs per step, 95 % band for 3 dof
# over 25 runs) is the consistency figure; 10 s keeps the 200 runs within ~25 min on 2 cores.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/consistency25.yaml --out DIR --jobs 2
#   reports/regenerate.sh consistency25   (runs it, then the `report:` commands below)
name: consistency25
description: both twins x 4 scenes x 25 seeds, 10 s, ideal tracks
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 25}
input: ideal
timeout_s: 1200
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '"$GPEIO" report "$DIR" --out "$RESULTS/consistency25"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --out "$RESULTS/consistency25/consistency.md"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/consistency25/consistency_posyaw_first.md"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --seeds 1-8 --out "$RESULTS/consistency25/consistency_posyaw_first_seeds1-8.md"'

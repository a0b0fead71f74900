# Back-end consistency without the initialiser: the 6 first seeds of consistency25 (same
# datasets: same scenes, seeds and duration), every run started from the ground-truth state
# (`gpeio run --init gt`: tilt 0.01 rad, velocity 0.01 m/s, gyro bias 0.05 rad/s prior
# sigmas; position and yaw pinned as the gauge). The NEES is then taken without alignment
# (the estimator's frame is the ground truth's), which isolates the back-end's covariance from
# the automatic start's errors:
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/consistency_gtinit.yaml --out DIR --jobs 2
#   reports/regenerate.sh consistency_gtinit   (runs it, then the `report:` commands below)
name: consistency_gtinit
description: both twins x 4 scenes x 6 seeds, 10 s, ideal tracks, ground-truth start
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 6}
input: ideal
init: gt
timeout_s: 1200
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '"$GPEIO" report "$DIR" --out "$RESULTS/consistency_gtinit"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --out "$RESULTS/consistency_gtinit/consistency.md"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/consistency_gtinit/consistency_posyaw_first.md"'

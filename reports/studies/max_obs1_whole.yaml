# CT-IMU with one observation per feature and grid interval (max_obs_per_interval=1) on the
# whole poster sequence, 4 seeds, ideal tracks (see max_obs1.yaml).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/max_obs1_whole.yaml --out DIR --jobs 2
#   reports/regenerate.sh max_obs1_whole   (runs it, then the `report:` commands below)
name: max_obs1_whole
description: CT-IMU, one observation per feature and interval, whole poster, 4 seeds
scenes: [poster]
duration_s: 59.5
methods: [ct-imu]
seeds: {first: 1, count: 4}
input: ideal
set:
  backend.max_obs_per_interval: 1
timeout_s: 1800
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/ct_fine_grid/max_obs1_whole.md"'

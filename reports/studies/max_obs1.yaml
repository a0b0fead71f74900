# Both twins with one observation per feature and grid interval (max_obs_per_interval=1,
# default 3), 4 scenes x 8 seeds, 10 s, ideal tracks (the consistency25 datasets of seeds
# 1-8). With one observation a feature has no second observation sharing its interval's
# interpolation error, so ct_interp_shared has no effect here (test
# Estimator.CtInterpSharedCountsEachLandmarksObservationsInTheInterval).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/max_obs1.yaml --out DIR --jobs 2
#   reports/regenerate.sh max_obs1   (runs it, then the `report:` commands below)
name: max_obs1
description: both twins, one observation per feature and interval, 4 scenes x 8 seeds, 10 s
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  backend.max_obs_per_interval: 1
timeout_s: 1200
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/ct_fine_grid/max_obs1.md"'

# Is shapes' under-confidence (position ANEES 1.4-1.9 under the first pose, 25 seeds) the
# Huber loss? The marginalization and the covariance take each projection's information
# scaled by the loss' first derivative, which for inliers of 0.5 px noise and a threshold of
# 1.5 sigma lowers the 2-D information by about 7 % on average. huber_px 1e3 switches it off
# for inliers. 10 s shapes and room, both twins, 8 seeds; the reference is consistency25's
# seeds 1-8 (reports/results/ct_fine_grid/default_grid_seeds1-8.md).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/huber_shapes.yaml --out DIR --jobs 2
#   reports/regenerate.sh huber_shapes   (runs it, then the `report:` commands below)
name: huber_shapes
description: shapes and room, 10 s, both twins, 8 seeds, Huber threshold 1e3 sigma
scenes: [shapes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  backend.huber_px: 1e3
timeout_s: 1200
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/trust_region/huber_shapes.md"'

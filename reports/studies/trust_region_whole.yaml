# Levenberg-Marquardt's initial trust region 1e8 instead of Ceres' 1e4 on whole sequences over
# 8 seeds (reports/backend/trust_region.md): GP-IMU on poster and boxes (59.5 s), ideal
# tracks. The references are the default back-end's poster8_default.yaml and boxes8_default.yaml
# (the same seeds); the room flight is trust_region_room8.yaml.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/trust_region_whole.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/trust_region/whole.md
#   /usr/bin/python3 reports/report/gauge_decomp.py "DIR/runs/poster_gp-imu_s*" --times 10 30 59
name: trust_region_whole
description: whole poster and boxes, GP-IMU, 8 seeds, initial trust region 1e8
scenes: [poster, boxes]
duration_s: 59.5
methods: [gp-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.initial_trust_region_radius: 1e8
timeout_s: 1800
diverge_threshold_m: 5

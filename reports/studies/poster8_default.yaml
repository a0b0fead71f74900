# The default back-end on the whole poster sequence over 8 seeds, the reference of
# parallax_prior_poster8.yaml: GP-IMU, poster, 59.5 s, ideal tracks.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/poster8_default.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/fej/poster8_default.md
#   /usr/bin/python3 reports/report/gauge_decomp.py "DIR/runs/poster_gp-imu_s*" --times 10 30 59
name: poster8_default
description: whole poster, GP-IMU, 8 seeds, default back-end
scenes: [poster]
duration_s: 59.5
methods: [gp-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.initial_trust_region_radius: 1e4  # Ceres' default radius, the solver of the committed results
timeout_s: 1800
diverge_threshold_m: 5

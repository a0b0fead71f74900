# Low-parallax landmarks kept out of the prior on poster over 25 seeds: GP-IMU, 10 s,
# ideal tracks, default back-end except backend.marginalize_min_parallax_deg (0 = off; 20).
# Report: reports/backend/fej.md.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/parallax_poster25.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/fej/parallax_poster25.md
name: parallax_poster25
description: poster GP-IMU, 25 seeds, 10 s, min parallax 0 / 20 deg
scenes: [poster]
duration_s: 10
methods: [gp-imu]
seeds: {first: 1, count: 25}
input: ideal
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.initial_trust_region_radius: 1e4  # Ceres' default radius, the solver of the committed results
sweeps:
  backend.marginalize_min_parallax_deg: [0, 20]
timeout_s: 1200
diverge_threshold_m: 5

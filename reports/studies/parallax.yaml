# Keeping low-parallax landmarks out of the marginalization prior: both twins on every
# shipped scene, 10 s, 8 seeds, ideal tracks, DAVIS IMU noise, automatic initialisation,
# default back-end except backend.marginalize_min_parallax_deg (0 = off, the default).
# Report: reports/backend/fej.md.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/parallax.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/fej/parallax.md
name: parallax
description: low-parallax landmarks stay in the window, both twins x 4 scenes x 8 seeds, 10 s
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.qc_adaptive_lag_s: 0  # pinned: the knot spacing as the adaptive Qc's lag, as measured
  # pinned to the CT-IMU settings of the measurement (fixed Qc, pixel noise only)
  backend.qc_adaptive: 0
  backend.ct_interp_uncertainty: 0
  backend.initial_trust_region_radius: 1e4  # Ceres' default radius, the solver of the committed results
sweeps:
  backend.marginalize_min_parallax_deg: [0, 20]
timeout_s: 1200
diverge_threshold_m: 5

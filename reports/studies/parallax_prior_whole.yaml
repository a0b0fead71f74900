# Low-parallax landmarks marginalized into the prior as prior blocks, on whole sequences
#: both twins on poster and boxes (59.5 s) and the room flight (40 s), 2 seeds, ideal
# tracks, default back-end except backend.marginalize_min_parallax_deg = 20 and
# backend.low_parallax_into_prior (0: the kept landmark's leaving observations are dropped, as
# in parallax_whole.yaml; 1: they go into the prior with the landmark as a prior block), and
# the latter with backend.landmark_inverse_depth = 1 (world-anchored inverse-depth landmarks),
# and that with backend.fej = 1 (first estimates for the knots and the prior's landmarks).
# Report: reports/backend/fej.md (yaw: reports/report/gauge_decomp.py on the run folders).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/parallax_prior_whole.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/fej/parallax_prior_whole.md
name: parallax_prior_whole
description: whole poster, boxes and room, both twins, 2 seeds, min parallax 20 deg, leaving observations dropped / into the prior / into the prior with inverse depth / and FEJ
scenes: [poster, boxes, room]
duration_s: {poster: 59.5, boxes: 59.5, room: 40}
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 2}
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
  backend.marginalize_min_parallax_deg: 20
sweep_mode: one_at_a_time
sweeps:
  backend.low_parallax_into_prior: [0, 1]
  backend.low_parallax_into_prior+backend.landmark_inverse_depth: [1]
  backend.low_parallax_into_prior+backend.landmark_inverse_depth+backend.fej: [1]
timeout_s: 1800
diverge_threshold_m: 5

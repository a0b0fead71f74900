# First-estimate Jacobians on whole sequences: both twins on poster and boxes,
# 59.5 s, 2 seeds, ideal tracks, default back-end except backend.fej (0 / 1) and
# backend.marginalize_obs_horizon_knots (0 / 20), all four combinations. Report:
# reports/backend/fej.md (yaw: reports/report/gauge_decomp.py on each run folder).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/fej_whole.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --out reports/results/fej/whole.md
name: fej_whole
description: whole 59.5 s poster and boxes, both twins, 2 seeds, fej 0 / 1 x horizon 0 / 20
scenes: [poster, boxes]
duration_s: 59.5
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
sweeps:
  backend.fej: [0, 1]
  backend.marginalize_obs_horizon_knots: [0, 20]
timeout_s: 1800
diverge_threshold_m: 5

# CT-IMU with today's CT defaults, pinned here: the adaptive WNOA Qc measured at
# a 0.01 s lag (qc_adaptive_lag_s), the interpolation covariance, shared by a landmark's
# observations in one interval. Whole poster sequence (59.5 s), 8 seeds, ideal tracks. The
# reference at the knot spacing's lag is ct_interp_shared_whole.yaml.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_interp_lag_whole.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/interp_lag_whole.md
name: ct_interp_lag_whole
description: CT-IMU defaults (adaptive Qc at a 0.01 s lag, interpolation covariance shared per landmark and interval), whole poster, 8 seeds, ideal tracks
scenes: [poster]
duration_s: 59.5
methods: [ct-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.qc_adaptive_lag_s: 0.01
  backend.ct_interp_shared: 1
  backend.qc_adaptive: 1
  backend.ct_interp_uncertainty: 1
timeout_s: 1800
diverge_threshold_m: 5

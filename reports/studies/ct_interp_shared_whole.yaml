# CT-IMU with the adaptive-Qc defaults, pinned here: the adaptive WNOA Qc, the
# interpolation covariance, shared by a landmark's observations in one interval
# (ct_interp_shared). Whole poster sequence (59.5 s), 8 seeds, ideal tracks. The reference
# without the sharing is ct_interp_uncertainty_whole.yaml.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_interp_shared_whole.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/interp_shared_whole.md
name: ct_interp_shared_whole
description: CT-IMU defaults (adaptive Qc, interpolation covariance shared per landmark and interval), whole poster, 8 seeds, ideal tracks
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
  backend.qc_adaptive_lag_s: 0  # pinned: the knot spacing as the adaptive Qc's lag, as measured
  backend.ct_interp_shared: 1
  backend.qc_adaptive: 1
  backend.ct_interp_uncertainty: 1
timeout_s: 1800
diverge_threshold_m: 5

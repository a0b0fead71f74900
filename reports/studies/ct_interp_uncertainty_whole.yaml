# CT-IMU with the adaptive WNOA Qc and the interpolation covariance (the defaults since
# 2026-12-22, pinned here) on the whole poster sequence (59.5 s), 8 seeds, ideal tracks. The
# reference without the interpolation covariance is ct_qc_adaptive_whole.yaml.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_interp_uncertainty_whole.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/interp_uncertainty_whole.md
name: ct_interp_uncertainty_whole
description: CT-IMU, adaptive Qc + interpolation covariance, whole poster, 8 seeds, ideal tracks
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
  # pinned: measured without the per-landmark sharing
  backend.ct_interp_shared: 0
  backend.qc_adaptive: 1
  backend.ct_interp_uncertainty: 1
timeout_s: 1800
diverge_threshold_m: 5

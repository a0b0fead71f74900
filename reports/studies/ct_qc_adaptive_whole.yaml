# ct_qc_adaptive.yaml (default grid, adaptive WNOA Qc alone) on the whole poster sequence,
# 8 seeds; the 0.025 s grid's result is ct_fine_grid_qc_whole.yaml.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_qc_adaptive_whole.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/qc_adaptive_default_grid_whole.md
name: ct_qc_adaptive_whole
description: CT-IMU, default grid, adaptive Qc, whole poster, 8 seeds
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
  # pinned to the CT-IMU settings of the measurement (fixed Qc, pixel noise only)
  backend.ct_interp_uncertainty: 0
  backend.qc_adaptive: 1
timeout_s: 1800
diverge_threshold_m: 5

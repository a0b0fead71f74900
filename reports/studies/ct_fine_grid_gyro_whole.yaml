# The 0.025 s grid of ct_fine_grid_whole.yaml plus each observation's rotation from the gyro
# (ct_gyro_rotation=1) on the whole poster sequence, 4 seeds: on the fine grid alone the tilt
# NEES grows from 30 s on (6.7 rad/s), where the WNOA interpolation still misses the rotation
# (reports/backend/ct_fine_grid.md). Initialiser pinned at 0.5 s / 2.5 s as there.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_fine_grid_gyro_whole.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/gyro_whole.md
name: ct_fine_grid_gyro_whole
description: CT-IMU, 0.025 s grid, window 60, solve every 8 knots, gyro rotation, whole poster, 4 seeds
scenes: [poster]
duration_s: 59.5
methods: [ct-imu]
seeds: {first: 1, count: 4}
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
  knot_dt_s: 0.025
  window_knots: 60
  backend.solve_every_knots: 8
  backend.ct_gyro_rotation: 1
  backend.init_window_s: 0.5
  backend.init_max_window_s: 2.5
timeout_s: 1800
diverge_threshold_m: 5

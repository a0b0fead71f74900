# The 0.025 s grid of ct_fine_grid_whole.yaml with the WNOA Qc taken from the IMU's twist
# (qc_adaptive=1), alone and with the gyro rate factor (ct_gyro_rate=1), on the whole poster
# sequence, 4 seeds, initialiser at its default 1 s / 5 s: on the fine grid alone the tilt NEES
# grows from the 6.7 rad/s block at 30 s on (reports/backend/ct_fine_grid.md).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_fine_grid_qc_whole.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/qc_whole.md
name: ct_fine_grid_qc_whole
description: CT-IMU, 0.025 s grid, window 60, solve every 8 knots, adaptive Qc (with and without the gyro rate factor), whole poster, 4 seeds
scenes: [poster]
duration_s: 59.5
methods: [ct-imu]
seeds: {first: 1, count: 4}
input: ideal
sweep_mode: one_at_a_time
sweeps:
  backend.qc_adaptive: [1]
  backend.qc_adaptive+backend.ct_gyro_rate: [1]
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured
  backend.qc_adaptive_lag_s: 0  # pinned: the knot spacing as the adaptive Qc's lag, as measured
  # pinned to the CT-IMU settings of the measurement (fixed Qc, pixel noise only)
  backend.ct_interp_uncertainty: 0
  knot_dt_s: 0.025
  window_knots: 60
  backend.solve_every_knots: 8
timeout_s: 1800
diverge_threshold_m: 5

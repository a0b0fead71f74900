# CT-IMU on the 0.025 s grid of ct_fine_grid.yaml with the initialiser's window kept at its
# default duration (1 s, grown to 5 s; ct_fine_grid.yaml ran with 0.5 s / 2.5 s, the default's
# 20 / 100 knots on this grid): on the fine grid 3 of 8 10 s poster runs lost vision at 2.4 s.
# The measurement gave the window in knots (init_knots=40 init_max_knots=200); today's keys are
# in seconds and these are their defaults. 10 s poster and boxes, 8 seeds.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_fine_grid_init.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/fine_grid_init.md
name: ct_fine_grid_init
description: CT-IMU, 0.025 s grid, window 60, solve every 8 knots, initialiser 40/200 knots, 10 s poster and boxes, 8 seeds
scenes: [poster, boxes]
duration_s: 10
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
  backend.qc_adaptive: 0
  backend.ct_interp_uncertainty: 0
  knot_dt_s: 0.025
  window_knots: 60
  backend.solve_every_knots: 8
  backend.init_window_s: 1
  backend.init_max_window_s: 5
timeout_s: 1200
diverge_threshold_m: 5

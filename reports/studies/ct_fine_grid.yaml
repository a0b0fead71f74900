# CT-IMU on a 0.025 s grid (window 60 knots = 1.5 s, solved every 8 knots = 0.2 s like the
# default cadence) against the converged solver, trust region 1e8 (realtime.md measured it
# with Ceres' default 1e4). 10 s, 4 scenes, 8 seeds: the consistency25 datasets of seeds 1-8,
# whose default-grid runs are the reference (consistency25 re-made on seeds 1-8).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_fine_grid.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/fine_grid.md
name: ct_fine_grid
description: CT-IMU, 0.025 s grid, window 60, solve every 8 knots, 4 scenes x 8 seeds, 10 s
scenes: [shapes, poster, boxes, room]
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
  # the initialiser's window of the measurement, 20 / 100 knots of 0.025 s (the defaults are
  # 1 s / 5 s, ct_fine_grid_init.yaml)
  backend.init_window_s: 0.5
  backend.init_max_window_s: 2.5
timeout_s: 1200
diverge_threshold_m: 5

# The 0.025 s grid with the adaptive WNOA Qc (ct_fine_grid_qc_whole.yaml's accurate and
# consistent whole-poster setting) on 10 s runs of poster, boxes and room, 8 seeds (the
# consistency25 datasets of seeds 1-8; references: ct_fine_grid_init.yaml's fine grid alone and
# reports/results/ct_fine_grid/default_grid_seeds1-8.md).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_fine_grid_qc.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --accuracy --align posyaw-first --out reports/results/ct_fine_grid/fine_grid_qc.md
name: ct_fine_grid_qc
description: CT-IMU, 0.025 s grid, window 60, solve every 8 knots, adaptive Qc, 10 s poster, boxes, room, 8 seeds
scenes: [poster, boxes, room]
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
  backend.ct_interp_uncertainty: 0
  knot_dt_s: 0.025
  window_knots: 60
  backend.solve_every_knots: 8
  backend.qc_adaptive: 1
timeout_s: 1200
diverge_threshold_m: 5

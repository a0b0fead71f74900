# CT-IMU on the 0.025 s grid of ct_fine_grid.yaml with the initialiser's window kept at its
# default duration (init_knots 40 = 1 s, init_max_knots 200 = 5 s, instead of 20 and 100
# knots = 0.5 and 2.5 s): on the fine grid 3 of 8 10 s poster runs lost vision at 2.4 s.
# 10 s poster and boxes, 8 seeds (issue 5).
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
  knot_dt_s: 0.025
  window_knots: 60
  backend.solve_every_knots: 8
  backend.init_knots: 40
  backend.init_max_knots: 200
timeout_s: 1200
diverge_threshold_m: 5

# CT-IMU on a 0.025 s grid (window 60 knots = 1.5 s, solved every 8 knots = 0.2 s like the
# default cadence), every other setting at its default. 10 s, 4 scenes, 8 seeds: the consistency25 datasets of seeds 1-8,
# whose default-grid runs are the reference (consistency25 re-made on seeds 1-8).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_fine_grid.yaml --out DIR --jobs 2
#   reports/regenerate.sh ct_fine_grid   (runs it, then the `report:` commands below)
name: ct_fine_grid
description: CT-IMU, 0.025 s grid, window 60, solve every 8 knots, 4 scenes x 8 seeds, 10 s
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  backend.knot_dt_s: 0.025
  backend.window_knots: 60
  backend.solve_every_knots: 8
timeout_s: 1200
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/ct_fine_grid/fine_grid.md"'

# CT-IMU on a 0.025 s grid (as ct_fine_grid.yaml) over whole sequences: poster and boxes
# (59.5 s), the room flight (40 s), 4 seeds (CT-IMU's whole-poster failure on the
# default grid). References: trust_region_whole / trust_region_room8 / whole_sequences.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/ct_fine_grid_whole.yaml --out DIR --jobs 2
#   reports/regenerate.sh ct_fine_grid_whole   (runs it, then the `report:` commands below)
name: ct_fine_grid_whole
description: CT-IMU, 0.025 s grid, window 60, solve every 8 knots, whole poster, boxes, room, 4 seeds
scenes: [poster, boxes, room]
duration_s: {poster: 59.5, boxes: 59.5, room: 40}
methods: [ct-imu]
seeds: {first: 1, count: 4}
input: ideal
set:
  backend.knot_dt_s: 0.025
  backend.window_knots: 60
  backend.solve_every_knots: 8
timeout_s: 1800
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/ct_fine_grid/whole.md"'

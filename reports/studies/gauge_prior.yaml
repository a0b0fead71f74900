# The first knot's gauge prior at 1e-3 (m, rad) against the 1e-5 default (
# reports/backend/gauge_prior.md): shapes and room, where 10 s runs have mm-level position
# errors, both twins, 8 seeds (consistency25's first 8). gauge_share.py on these runs gives
# the prior's share of each covariance and the NEES with it removed; consistency25's seeds 1-8
# (default) are the runs with the prior pinned.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/gauge_prior.yaml --out DIR --jobs 2
#   reports/regenerate.sh gauge_prior   (runs it, then the `report:` commands below)
#   /usr/bin/python3 reports/report/gauge_share.py "DIR/runs/shapes_gp-imu_s*"
name: gauge_prior
description: shapes and room, 10 s, both twins, 8 seeds, gauge prior 1e-3 instead of the default 1e-5
scenes: [shapes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
set:
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
timeout_s: 1200
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/gauge_prior/gauge_1e-3.md"'

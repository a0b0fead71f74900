# The default back-end (initial trust region 1e8, reports/backend/trust_region.md) on whole
# sequences over 8 seeds: GP-IMU on poster and boxes (59.5 s), ideal tracks; the room flight
# is trust_region_room8.yaml.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/trust_region_whole.yaml --out DIR --jobs 2
#   reports/regenerate.sh trust_region_whole   (runs it, then the `report:` commands below)
#   /usr/bin/python3 reports/report/gauge_decomp.py "DIR/runs/poster_gp-imu_s*" --times 10 30 59
name: trust_region_whole
description: whole poster and boxes, GP-IMU, 8 seeds, initial trust region 1e8
scenes: [poster, boxes]
duration_s: 59.5
methods: [gp-imu]
seeds: {first: 1, count: 8}
input: ideal
timeout_s: 1800
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --out "$RESULTS/trust_region/whole.md"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/trust_region/whole_posyaw_first.md"'

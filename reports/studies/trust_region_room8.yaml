# The default back-end (initial trust region 1e8, reports/backend/trust_region.md) on the room
# flight over 8 seeds: both twins, room, 40 s, ideal tracks.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/trust_region_room8.yaml --out DIR --jobs 2
#   reports/regenerate.sh trust_region_room8   (runs it, then the `report:` commands below)
#   /usr/bin/python3 reports/report/gauge_decomp.py "DIR/runs/room_<method>_s*" --times 10 20 39
name: trust_region_room8
description: the room flight (40 s), both twins, 8 seeds, initial trust region 1e8
scenes: [room]
duration_s: 40
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
timeout_s: 1800
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --out "$RESULTS/trust_region/room8.md"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/trust_region/room8_posyaw_first.md"'

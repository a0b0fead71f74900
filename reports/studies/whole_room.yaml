# The room flight (40 s of its 41.5 s, DAVIS346 346x260 fisheye, 300 landmarks), both twins, ideal
# tracks, DAVIS IMU noise, automatic initialisation, default back-end. 2 seeds.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/whole_room.yaml --out DIR --jobs 2
#   reports/regenerate.sh whole_room   (runs it, then the `report:` commands below)
name: whole_room
description: the room flight (40 s), DAVIS346 fisheye, both twins, ideal tracks
scenes: [room]
duration_s: 40
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 2}
input: ideal
timeout_s: 1800
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '"$GPEIO" report "$DIR" --out "$RESULTS/whole_room"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --out "$RESULTS/whole_room/consistency.md"'
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --accuracy --align posyaw-first --out "$RESULTS/whole_room/consistency_posyaw_first.md"'

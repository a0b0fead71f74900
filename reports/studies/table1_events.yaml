# End-to-end Table I: the whole pipeline from simulated events. Each run renders the
# scene (events, APS frames, IMU), then `gpeio run` runs the EKLT-style front-end on the events
# and frames in a thread beside the back-end (no ideal tracks). Whole sequences: shapes 10 s,
# poster and boxes 59.5 s, room 40 s of its 41.5 s flight. One seed (the poster dataset alone
# holds about 144 M events, 3.5 GB of text; two runs at a time need about 8 GB of disk).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/table1_events.yaml --out DIR --jobs 2
#   reports/regenerate.sh table1_events   (runs it, then the `report:` commands below)
# The ideal-track figures to compare with are reports/results/whole_sequences, whole_room and
# consistency25 (shapes). Every default (both twins; CT-IMU's adaptive Qc, interpolation
# covariance and 10 ms lag; the 1e-5 gauge prior).
name: table1_events
description: both twins from simulated events (front-end + back-end), whole sequences
scenes: [shapes, poster, boxes, room]
duration_s: {shapes: 10, poster: 59.5, boxes: 59.5, room: 40}
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 1}
input: events
timeout_s: 3600
diverge_threshold_m: 10
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '"$GPEIO" report "$DIR" --out "$RESULTS/table1_events"'

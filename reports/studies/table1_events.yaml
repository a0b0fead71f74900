# End-to-end Table I: the whole pipeline from simulated events. Each run renders the
# scene (events, APS frames, IMU) and streams it in-process into the EKLT-style front-end,
# which runs in a thread beside the back-end (no ideal tracks, no events.txt on disk). Whole
# sequences: shapes 10 s, poster and boxes 59.5 s, room 40 s of its 41.5 s flight; 8 seeds.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/table1_events.yaml --out DIR --jobs 2
#   reports/regenerate.sh table1_events   (runs it, then the `report:` commands below)
# Its ideal-track twin is table1_ideal.yaml (the same scenes, durations and seeds);
# table1.md sets the two side by side (reports/report/table1_compare.py, command in its header).
# Every default (both twins; CT-IMU's adaptive Qc, interpolation covariance and 10 ms lag; the
# 1e-5 gauge prior; the event tracker's observation model).
name: table1_events
description: both twins from simulated events (front-end + back-end), whole sequences, 8 seeds
scenes: [shapes, poster, boxes, room]
duration_s: {shapes: 10, poster: 59.5, boxes: 59.5, room: 40}
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: events
execution: in_process
timeout_s: 3600
diverge_threshold_m: 10
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --align posyaw-first --accuracy --out "$RESULTS/table1_events/consistency.md"'
  - 'cp "$DIR/results.csv" "$RESULTS/table1_events/results.csv"'
  - 'cp "$DIR/results.jsonl" "$RESULTS/table1_events/results.jsonl"'

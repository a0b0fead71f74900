# Table I from ideal tracks: the back-end alone on the simulator's ideal tracks (ground-truth
# projections + 0.5 px noise at asynchronous times), the same scenes, durations and seeds as
# table1_events.yaml, so that table1.md compares the whole pipeline from events with the
# back-end's own accuracy on the same motion and noise draws.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/table1_ideal.yaml --out DIR --jobs 2
#   reports/regenerate.sh table1_ideal   (runs it, then the `report:` commands below)
# Every default (both twins; the ideal tracks' observation model).
name: table1_ideal
description: both twins from ideal tracks, whole sequences, 8 seeds (table1_events' twin)
scenes: [shapes, poster, boxes, room]
duration_s: {shapes: 10, poster: 59.5, boxes: 59.5, room: 40}
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
timeout_s: 3600
diverge_threshold_m: 10
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --align posyaw-first --accuracy --out "$RESULTS/table1_ideal/consistency.md"'
  - 'cp "$DIR/results.csv" "$RESULTS/table1_ideal/results.csv"'
  - 'cp "$DIR/results.jsonl" "$RESULTS/table1_ideal/results.jsonl"'

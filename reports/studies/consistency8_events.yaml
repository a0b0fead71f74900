# The consistency study from events: both twins on the four consistency scenes, 8 seeds,
# 10 s, the whole pipeline (simulated events and frames -> the event front-end -> the
# back-end with the event tracker's observation model), every default. The ideal-track twin of
# this study is consistency25.yaml (the same scenes and durations; its seeds 1-8).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/consistency8_events.yaml --out DIR --jobs 2
#   reports/regenerate.sh consistency8_events   (runs it, then the `report:` commands below)
name: consistency8_events
description: both twins x 4 scenes x 8 seeds, 10 s, from events
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: events
execution: in_process
timeout_s: 1800
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --align posyaw-first --accuracy --out "$RESULTS/consistency8_events/consistency.md"'
  - 'cp "$DIR/results.csv" "$RESULTS/consistency8_events/results.csv"'

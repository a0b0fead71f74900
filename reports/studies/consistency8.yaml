# The ideal-track twin of consistency8_events.yaml: the same scenes, durations, seeds (1-8)
# and defaults, with the simulator's ideal tracks (ground-truth projections + 0.5 px noise at
# asynchronous times) in place of the event front-end, so that the two tables compare the
# front-end on the same seeds.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/consistency8.yaml --out DIR --jobs 2
#   reports/regenerate.sh consistency8   (runs it, then the `report:` commands below)
name: consistency8
description: both twins x 4 scenes x 8 seeds, 10 s, ideal tracks
scenes: [shapes, poster, boxes, room]
duration_s: 10
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 8}
input: ideal
timeout_s: 1200
diverge_threshold_m: 5
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --align posyaw-first --accuracy --out "$RESULTS/consistency8/consistency.md"'
  - 'cp "$DIR/results.csv" "$RESULTS/consistency8/results.csv"'

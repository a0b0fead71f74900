# The whole poster sequence from events: both twins, two seeds, the whole pipeline (simulated
# events and frames -> the event front-end -> the back-end with the event tracker's
# observation model), every default.
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/whole_poster_events.yaml --out DIR --jobs 2
#   reports/regenerate.sh whole_poster_events   (runs it, then the `report:` commands below)
name: whole_poster_events
description: both twins, whole poster (59.5 s), 2 seeds, from events
scenes: [poster]
duration_s: 59.5
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 2}
input: events
execution: in_process
timeout_s: 3600
diverge_threshold_m: 10
report:  # the commands that make the committed tables (DIR: the study folder; reports/studies/README.md)
  - '/usr/bin/python3 reports/report/mc_consistency.py --study "$DIR" --gpeio "$GPEIO" --align posyaw-first --accuracy --out "$RESULTS/whole_poster_events/consistency.md"'
  - 'cp "$DIR/results.csv" "$RESULTS/whole_poster_events/results.csv"'

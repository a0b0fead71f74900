# The consistency study from events: both twins on the four consistency scenes, 8 seeds,
# 10 s, the whole pipeline (simulated events and frames -> the event front-end -> the
# back-end with the event tracker's observation model), every default. The ideal-track twin of
# this study is consistency25.yaml (the same scenes and durations; its seeds 1-8).
#   GPEIO_SHARED_DATA=../shared/data gpeio montecarlo --study reports/studies/consistency8_events.yaml --out DIR --jobs 2
#   /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio --align posyaw-first --accuracy --out reports/results/consistency8_events/consistency.md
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

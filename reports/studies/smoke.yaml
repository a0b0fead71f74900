# Smoke study: 2 scenes x 2 methods x 5 seeds on ideal tracks, 2 s each (20 runs). Sparse
# tracks (40 landmarks, <= 40 Hz each) keep a run to seconds; drop the `set` block for the
# scenes' full track density (about a minute per run).
#   gpeio montecarlo --study reports/studies/smoke.yaml --out mc_smoke
#   gpeio report mc_smoke
name: smoke
description: two scenes, both twins, five seeds, ideal feature tracks
scenes: [shapes, boxes]
duration_s: 2
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 5}
input: ideal
set:
  tracks.num_landmarks: 40
  tracks.max_rate_hz: 40
timeout_s: 600
diverge_threshold_m: 5

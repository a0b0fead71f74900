# Event input (full rendering + the front-end inside `gpeio run`): contrast threshold,
# threshold mismatch and background-activity sweeps. Expensive: minutes per run.
name: events_contrast
description: event simulator parameters vs accuracy (front-end + back-end)
scenes: [shapes]
duration_s: 3
methods: [gp-imu]
seeds: [1, 2, 3]
input: events
sweep_mode: one_at_a_time
sweeps:
  events.C_pos+events.C_neg: [0.2, 0.3, 0.5]
  events.sigma_C: [0.0, 0.03, 0.1]
  events.leak_rate_hz: [0.1, 1.0, 5.0]
timeout_s: 3600

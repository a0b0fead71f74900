# One-at-a-time sweeps of the track pixel noise (simulator) and of the back-end's motion-prior
# scale and window length, each around the scene / back-end defaults.
name: tracks_and_backend
description: pixel noise, qc_scale and window length, one at a time
scenes: [shapes]
duration_s: 4
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 5}
input: ideal
sweep_mode: one_at_a_time
sweeps:
  tracks.pixel_sigma: [0.25, 0.5, 1.0, 2.0]
  backend.qc_scale: [0.1, 1, 10]
  backend.window_knots: [10, 20, 40]

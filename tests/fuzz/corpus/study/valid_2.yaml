name: one
scene_dir: scenes
scenes: [scenes/basic.yaml]
duration_s: {basic: 1}
methods: [gp-imu]
seeds: {first: 3, count: 2}
input: events
init: gt
sweep_mode: one_at_a_time
sweeps: {imu_noise_scale: [0.5, 1], tracks.pixel_sigma: [0.2, 0.4], backend.window_knots: [8]}
timeout_s: 60
diverge_threshold_m: 5

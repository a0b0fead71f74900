name: grid
description: two sweeps over the basic scene
scenes: [basic]
duration_s: 1
methods: [ct-imu, gp-imu]
seeds: [1, 2]
sweeps:
  events.C_pos+events.C_neg: [0.2, 0.3]
  qc_scale: [1, 10]
set: {imu_noise_scale: 2}

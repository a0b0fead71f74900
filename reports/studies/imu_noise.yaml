# IMU noise sweep: the scene's four Kalibr densities scaled by 0.5 .. 4 (ideal tracks).
name: imu_noise
description: position error vs IMU noise scale
scenes: [shapes]
duration_s: 4
methods: [ct-imu, gp-imu]
seeds: {first: 1, count: 5}
input: ideal
sweeps:
  imu_noise_scale: [0.5, 1, 2, 4]

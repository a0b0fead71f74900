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
set:
  # pinned: the 1e-3 gauge prior the committed results were measured with (reports/backend/gauge_prior.md)
  backend.init_sigma_position: 1e-3
  backend.init_sigma_yaw: 1e-3
  backend.static_sigma_accel: 0  # pinned: independent tilt and bias priors at a static start, as measured

# Room-scale indoor flight (MVSEC indoor_flying-like): 8 x 6 x 3 m furnished room, DAVIS346
# 346x260 with an equidistant (fisheye) lens model. The intrinsics are DAVIS346 values of the
# MVSEC kind (approximate, not an official calibration). The flight is a smooth spline
# through waypoints at 1.1-1.5 m height, looking roughly along the direction of travel. It
# starts hovering (the first waypoint every 0.25 s over 1.5 s, as a drone does before it sets off;
# with fewer hold waypoints the smoothing spline drifts through the hover at 0.01-0.05 m/s, which a
# static start cannot see: reports/frontend/track_set.md, section 11).
name: room
description: furnished room, DAVIS346 346x260, drone-like waypoint flight
seed: 1
duration_s: 20
camera:
  width: 346
  height: 260
  intrinsics: [226.38, 226.15, 173.65, 133.73]
  distortion_model: equidistant
  distortion: [-0.048, 0.011, -0.055, 0.021]
  T_b_c:   # DAVIS346: IMU on the sensor board, a few mm from the optical centre
    position: [0.0, 0.0, -0.005]
renderer:
  supersample: 1
  ambient: 0.85
  diffuse: 0.25
meshes:
  - mesh: assets/room.obj   # materials (procedural textures) from room.mtl
imu:
  rate_hz: 1000
  # DAVIS IMU (InvenSense MPU-6150) noise from its datasheet: accelerometer 400 ug/sqrt(Hz),
  # gyroscope 0.005 deg/s/sqrt(Hz). (Ultimate SLAM's davis_mpu6150.yaml uses 0.1 and 0.05, estimator
  # tuning values 25x and 575x above the sensor's; `gpeio simulate --set` can select them.)
  accelerometer_noise_density: 3.9e-3
  accelerometer_random_walk: 0.002
  gyroscope_noise_density: 8.7e-5
  gyroscope_random_walk: 4.0e-6
  initial_accel_bias: [0.02, -0.04, 0.03]
  initial_gyro_bias: [0.002, 0.001, -0.001]
events:
  C_pos: 0.3
  C_neg: 0.3
  sigma_C: 0.03
  leak_rate_hz: 0.1
  refractory_ns: 100000
sampling:
  # Render times from the predicted pixel flow only (<= 1 px per sample): the scene is lit
  # statically, so brightness changes come from motion alone, and the brightness-rate bound
  # is needlessly strict at sharp edges (it pins dt to min_dt_ns there).
  max_log_change: 0
  max_pixel_flow: 1.0
  min_dt_ns: 100000
  max_dt_ns: 10000000
frames:
  rate_hz: 30
  exposure_ns: 5000000
trajectory:
  type: spline
  frame: camera
  waypoints:
    - {t_s: 0, position: [-2.5, 0.0, 1.2],  look_at: [4.0, 0.0, 1.2]}
    - {t_s: 0.25, position: [-2.5, 0.0, 1.2],  look_at: [4.0, 0.0, 1.2]}
    - {t_s: 0.5, position: [-2.5, 0.0, 1.2],  look_at: [4.0, 0.0, 1.2]}
    - {t_s: 0.75, position: [-2.5, 0.0, 1.2],  look_at: [4.0, 0.0, 1.2]}
    - {t_s: 1.0, position: [-2.5, 0.0, 1.2],  look_at: [4.0, 0.0, 1.2]}
    - {t_s: 1.25, position: [-2.5, 0.0, 1.2],  look_at: [4.0, 0.0, 1.2]}
    - {t_s: 1.5, position: [-2.5, 0.0, 1.2],  look_at: [4.0, 0.0, 1.2]}
    - {t_s: 4.5,  position: [-0.5, 1.2, 1.4],  look_at: [4.0, 1.5, 1.2]}
    - {t_s: 7.5,  position: [1.8, 1.0, 1.5],   look_at: [2.0, -3.0, 1.0]}
    - {t_s: 10.5,  position: [2.0, -1.5, 1.3],  look_at: [-4.0, -2.0, 1.2]}
    - {t_s: 13.5, position: [-0.5, -1.8, 1.1], look_at: [-4.0, 0.0, 1.3]}
    - {t_s: 16.5, position: [-2.3, 0.2, 1.4],  look_at: [0.0, 3.0, 1.2]}
    - {t_s: 19.5, position: [-0.5, 1.5, 1.3],  look_at: [4.0, 0.0, 1.3]}
    - {t_s: 21.5, position: [0.5, 0.5, 1.2],   look_at: [4.0, -1.0, 1.2]}
    - {t_s: 24.5, position: [2.0, -1.2, 1.4],  look_at: [-4.0, -1.0, 1.2]}
    - {t_s: 27.5, position: [0.0, -1.8, 1.3],  look_at: [-1.0, 3.0, 1.2]}
    - {t_s: 30.5, position: [-2.2, -0.5, 1.2], look_at: [4.0, 1.0, 1.3]}
    - {t_s: 33.5, position: [-1.0, 1.4, 1.5],  look_at: [2.0, -3.0, 1.1]}
    - {t_s: 36.5, position: [1.5, 1.2, 1.3],   look_at: [-4.0, 0.5, 1.2]}
    - {t_s: 39.5, position: [0.5, -0.8, 1.2],  look_at: [4.0, 0.0, 1.3]}
    - {t_s: 41.5, position: [-0.5, -0.5, 1.3], look_at: [4.0, 1.0, 1.2]}
  fit: {order: 6, knot_dt_s: 0.2, smoothing: 0.01, max_gap_s: 10}
groundtruth:
  rate_hz: 200
tracks:
  num_landmarks: 300
  pixel_sigma: 0.5

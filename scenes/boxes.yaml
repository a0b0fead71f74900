# Textured boxes on a textured floor (ECD "boxes"-like): 3-D structure and occlusions.
# DAVIS240C 240x180 with the ECD calibration, circling the boxes at 2 m radius, 1.5 m high,
# looking at the centre of the floor.
name: boxes
description: textured boxes on a tiled floor, DAVIS240C, circle around the boxes
seed: 1
duration_s: 10
camera:
  width: 240
  height: 180
  intrinsics: [199.37143467278824, 199.7078674353677, 133.75438071590816, 113.99216995027632]
  distortion_model: radtan
  distortion: [-0.38289915571515265, 0.18933636521343228, -0.0010024743349031492, -0.0005637766302076818]
  T_b_c:
    position: [0.00674696422488, 0.0007279224709, 0.0342573613538]
    rotation: [-0.00466021, 0.00319084, 0.00610409, 0.99996542]
renderer:
  supersample: 1   # 2 costs ~7x per render on llvmpipe
  ambient: 0.8
  diffuse: 0.3
meshes:
  - mesh: assets/floor.obj   # 10 m x 10 m, z = 0; scaled to 30 m so the view never leaves it
    texture: procedural:floor:11
    scale: 3.0
  - mesh: assets/box.obj
    texture: procedural:box:21
    pose: {position: [0.0, 0.0, 0.3], rotation_rpy_deg: [0, 0, 15]}
    scale: 0.6
  - mesh: assets/box.obj
    texture: procedural:box:22
    pose: {position: [0.7, 0.4, 0.2], rotation_rpy_deg: [0, 0, -30]}
    scale: 0.4
  - mesh: assets/box.obj
    texture: procedural:box:23
    pose: {position: [-0.6, 0.5, 0.25], rotation_rpy_deg: [0, 0, 40]}
    scale: 0.5
  - mesh: assets/box.obj
    texture: procedural:box:24
    pose: {position: [-0.3, -0.7, 0.15], rotation_rpy_deg: [0, 0, 5]}
    scale: 0.3
  - mesh: assets/box.obj
    texture: procedural:box:25
    pose: {position: [0.5, -0.5, 0.45], rotation_rpy_deg: [0, 0, 60]}
    scale: 0.9
imu:
  rate_hz: 1000
  # DAVIS IMU (InvenSense MPU-6150) noise from its datasheet: accelerometer 400 ug/sqrt(Hz),
  # gyroscope 0.005 deg/s/sqrt(Hz). (Ultimate SLAM's davis_mpu6150.yaml uses 0.1 and 0.05, estimator
  # tuning values 25x and 575x above the sensor's; `gpeio simulate --set` can select them.)
  accelerometer_noise_density: 3.9e-3
  accelerometer_random_walk: 0.002
  gyroscope_noise_density: 8.7e-5
  gyroscope_random_walk: 4.0e-6
  initial_accel_bias: [0.03, 0.02, -0.05]
  initial_gyro_bias: [0.001, 0.001, -0.002]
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
  rate_hz: 20
  exposure_ns: 5000000
trajectory:
  type: circle
  frame: camera
  centre: [0.0, 0.0, 1.5]
  radius: 2.0
  look_at: [0.0, 0.0, 0.0]
  angular_speed: 0.5
  start_angle: 0.0
  ramp_s: 1.0
  duration_s: 60
groundtruth:
  rate_hz: 200
tracks:
  num_landmarks: 200
  pixel_sigma: 0.5

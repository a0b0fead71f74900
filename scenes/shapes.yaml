# Flat dark shapes on white (like the ECD "shapes" sequences), DAVIS240C 240x180 with the ECD
# calibration (DAVIS-IJRR17: intrinsics, radial-tangential distortion, T_B_C), shaken by hand
# in front of the poster: a 6-DoF sinusoidal shake 1 m in front of a 2 m x 2 m poster.
name: shapes
description: black shapes on white, DAVIS240C, 6-DoF hand shake 1 m in front of the poster
seed: 1
duration_s: 10
camera:
  width: 240
  height: 180
  intrinsics: [199.37143467278824, 199.7078674353677, 133.75438071590816, 113.99216995027632]
  distortion_model: radtan
  distortion: [-0.38289915571515265, 0.18933636521343228, -0.0010024743349031492, -0.0005637766302076818]
  T_b_c:   # camera in body (IMU), DAVIS-IJRR17 T_B_C
    position: [0.00674696422488, 0.0007279224709, 0.0342573613538]
    rotation: [-0.00466021, 0.00319084, 0.00610409, 0.99996542]
renderer:
  # backend: osmesa (default) = the GL path (the renderer the event thresholds were calibrated
  # with and the committed studies used); cpu_planar (or auto) renders this single planar mesh
  # on the CPU, 1.5-1.7x less CPU over the poster replay (simulator/README.md 2a)
  supersample: 1   # 2 costs ~7x per render on llvmpipe
meshes:
  # plane.obj is the unit square z = 0 (normal +z); this pose turns it to face -x at x = 1 m
  - mesh: assets/plane.obj
    texture: procedural:shapes:1
    pose: {position: [1.0, 0.0, 1.0], rotation: [0.5, -0.5, -0.5, 0.5]}
    scale: 2.0
imu:   # DAVIS MPU-6150 (ECD, Kalibr units)
  rate_hz: 1000
  # DAVIS IMU (InvenSense MPU-6150) noise from its datasheet: accelerometer 400 ug/sqrt(Hz),
  # gyroscope 0.005 deg/s/sqrt(Hz). (Ultimate SLAM's davis_mpu6150.yaml uses 0.1 and 0.05, estimator
  # tuning values 25x and 575x above the sensor's; `gpeio simulate --set` can select them.)
  accelerometer_noise_density: 3.9e-3
  accelerometer_random_walk: 0.002
  gyroscope_noise_density: 8.7e-5
  gyroscope_random_walk: 4.0e-6
  initial_accel_bias: [0.05, -0.03, 0.08]
  initial_gyro_bias: [0.002, -0.003, 0.001]
events:
  # Calibrated on the real ECD slices (reports/simulator/README.md, make_report.py):
  # * refractory_ns 1.35 ms: in all 8 real slices no pixel fires twice within 1.34-1.71 ms
  #   (minimum same-pixel interval; 1st percentile 1.6-2.0 ms), i.e. the DAVIS240C of the ECD
  #   ran with a refractory period of about 1.35 ms. It caps a fast edge at one or two events
  #   per pixel, as in the real slices (1.3 events per active pixel in the 5 ms poster_rotation
  #   slice; 0.1 ms gave 2.6 and twice the real rate).
  # * C_pos 0.33 > C_neg 0.25: the DAVIS ON and OFF comparators have separate biases; every real
  #   slice has fewer ON than OFF events (ON fraction 0.41-0.45). Over a window in which the
  #   log intensity returns to where it started, N_on C_pos ~ N_off C_neg, so the ratio sets
  #   the polarity balance; the level (in the 0.1-0.5 range DAVIS simulators use: ESIM's
  #   examples 0.1-0.5, v2e 0.2) matches the real poster rates at the same seconds of the
  #   recording (with the 1.35 ms refractory period the rate is only weakly sensitive to it).
  # * cutoff_hz 2000: photoreceptor bandwidth at full brightness, lower in the dark (v2e's
  #   intensity-dependent first-order low-pass): falling edges into dark regions are slowed and
  #   fire more OFF events around the refractory period than rising ones, which with C_pos /
  #   C_neg gives the real ON fraction on the high-contrast shapes too.
  # * sigma_C 0.03 fixed-pattern mismatch and 0.1 Hz leak (v2e's presets).
  C_pos: 0.33
  C_neg: 0.25
  sigma_C: 0.03
  leak_rate_hz: 0.1
  refractory_ns: 1350000
  cutoff_hz: 2000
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
  type: shake
  frame: camera
  centre: {position: [0.0, 0.0, 1.0], look_at: [1.0, 0.0, 1.0]}
  peak_rate: [1.5, 1.5, 2.0]
  rot_freq_hz: [0.7, 1.1, 0.9]
  peak_accel: [1.0, 1.5, 1.5]
  lin_freq_hz: [0.8, 1.3, 1.0]
  ramp_s: 0.5
  duration_s: 10
groundtruth:
  rate_hz: 200
tracks:
  num_landmarks: 150
  pixel_sigma: 0.5

# shake in front of a textured plane; overrides as "#set" lines
#set events.C_pos=0.2
#set meshes.0.scale=3
name: shake
seed: 7
camera:
  width: 240
  height: 180
  intrinsics: [199.4, 199.7, 133.8, 114.0]
  distortion_model: radtan
  distortion: [-0.38, 0.19, -0.001, -0.0006]
  T_b_c: {position: [0.007, 0.0007, 0.034], rotation: [-0.0047, 0.0032, 0.0061, 0.99997]}
meshes:
  - mesh: assets/plane.obj
    texture: procedural:shapes:1
    pose: {position: [1.0, 0.0, 1.0], rotation: [0.5, -0.5, -0.5, 0.5]}
    scale: 2.0
imu: {rate_hz: 1000, accelerometer_noise_density: 3.9e-3, initial_gyro_bias: [0.002, -0.003, 0.001]}
events: {C_pos: 0.33, C_neg: 0.25, refractory_ns: 1350000}
frames: {rate_hz: 20, exposure_ns: 5000000}
trajectory:
  type: shake
  centre: {position: [0, 0, 1], look_at: [1, 0, 1]}
  peak_rate: [1.5, 1.5, 2.0]
  rot_freq_hz: [0.7, 1.1, 0.9]
  duration_s: 2
groundtruth: {rate_hz: 200}
tracks: {num_landmarks: 50, pixel_sigma: 0.5}

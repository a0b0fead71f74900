# A NOMINAL DAVIS346 camera (346x260), not a calibration: an ideal pinhole with f = 300 px at
# the image centre and no distortion, the model shared/data/real/README.md gives for the real
# davis346_lab fixture pair (which carries no calibration). Used by the front-end report on
# that recording (reports/frontend/real_davis346.md) and its test; no T_cam_imu (the
# recording's own, identity, stays), so it must not be used to run the estimator.
cam0:
  camera_model: pinhole
  intrinsics: [300.0, 300.0, 172.5, 129.5]
  distortion_model: none
  distortion_coeffs: []
  resolution: [346, 260]

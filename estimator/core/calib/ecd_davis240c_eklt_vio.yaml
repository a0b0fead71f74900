# DAVIS240C of the Event Camera Dataset as EKLT-VIO (Mahlknecht et al., "Exploring Event
# Camera-based Odometry for Planetary Robots", RA-L 2022) runs it, Kalibr camchain-imucam.
#
# Source: jpl-x/x_evaluate @ d83ab5735d5bdb21ddbeace51139b3a2364842c3, params_rpg_davis.yaml
# (the base parameters of its ECD ("rpg_davis") runs; read by jpl-x/x_events @ fe2facf,
# include/x/vio/parameter_loader.h). These numbers are measurements restated here as data.
# - intrinsics: cam1_fx/fy/cx/cy are normalised by the image size; multiplied back by 240 x 180
#   they are the ECD's own calib.txt (199.092366 198.828820 132.192071 110.712660), not
#   Ultimate SLAM's (ecd_davis240c.yaml).
# - distortion_coeffs: cam1_dist_params (radial-tangential k1 k2 p1 p2; its k3 is 0), unchanged.
# - T_cam_imu: NOT x's own. x's cam1_p_ic equals Ultimate SLAM's T_B_C translation (6.7, 0.7,
#   34.3 mm) to 1e-13 (the numbers were taken from that calibration, not measured again), but
#   its cam1_q_ic = [0.999965419952174, 0.004660206319180, -0.003190841088148,
#   -0.006104089619662] ([w x y z]) is the CONJUGATE of the Hamilton quaternion of T_B_C's
#   rotation (0.999965419952, -0.004660206319, 0.003190841088, 0.006104089620; to 1e-13), so
#   R(q_ic) is T_B_C's rotation transposed, 1.91 degrees from it. Which one is right:
#   * Ultimate SLAM reads DAVIS-IJRR17.yaml with ze (zurich-eye/ze_oss,
#     ze_cameras/src/camera_yaml_serialization.cpp): T_B_C takes camera points to the body,
#     p_B = R p_C + t, the rotation used as the matrix stands (T_C_B = T_B_C^-1); that is the
#     reading its published ECD results were made with.
#   * x uses q_ic and p_ic as one transform of the same meaning: camera orientation q * q_ic,
#     camera position p + R(q) p_ic (x_events src/x/ekf/state.cpp; Eigen, Hamilton). With p_ic
#     = T_B_C's translation, its q_ic must be T_B_C's rotation's quaternion; it is that
#     quaternion conjugated (a JPL / Hamilton or q_ic / q_ci slip in the conversion).
#   * A transform with T_B_C's translation and T_C_B's rotation is neither T_B_C nor T_C_B:
#     EKLT-VIO's is the inconsistent one. The ECD's own documentation gives no camera-IMU
#     transform (calib.txt is the intrinsics only), so Ultimate SLAM's file is the source.
#   So T_cam_imu here is Ultimate SLAM's (ecd_davis240c.yaml's, the inverse of its T_B_C);
#   tests/io/test_io_calib_files.cpp pins it and the conjugate relation above.
# - timeshift_cam_imu: cam1_time_offset (x adds it to the image stamp to get IMU time, as
#   Kalibr's t_imu = t_cam + timeshift_cam_imu), "from Kalibr run on checkerboard sequence".
# IMU noise: ecd_davis240c_eklt_vio_imu.yaml beside this file.
cam0:
  T_cam_imu:
  - [0.999905117246, 0.0121780171243, -0.00643835413146, -0.00653462768264]
  - [-0.0122374970355, 0.999882045134, -0.00928113597812, -0.000327323425226]
  - [0.00632456886338, 0.00935904469797, 0.99993620202, -0.0343046601021]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  intrinsics: [199.09236648, 198.82882044, 132.19207128, 110.71265994]
  distortion_model: radtan
  distortion_coeffs: [-0.3684363117977873, 0.1509472435566583, -0.0002961305343848646, -0.000759431726241032]
  resolution: [240, 180]
  timeshift_cam_imu: 0.0027626144716691903
  rostopic: /dvs/image_raw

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
# - T_cam_imu: the inverse of x's T_imu_cam = [R(cam1_q_ic), cam1_p_ic] (q_ic = [w x y z],
#   Eigen/Hamilton, the camera's orientation in the IMU frame: x_events src/x/ekf/state.cpp,
#   computeCameraOrientation = q * q_ic; p_ic the camera's position in the IMU frame).
#   p_ic equals Ultimate SLAM's T_B_C translation (6.7, 0.7, 34.3 mm) to 1e-13, but R(q_ic)
#   equals the TRANSPOSE of Ultimate SLAM's T_B_C rotation (to 4e-13), 1.91 degrees from it:
#   EKLT-VIO's rotation is Ultimate SLAM's inverted. Kept as EKLT-VIO used it.
# - timeshift_cam_imu: cam1_time_offset (x adds it to the image stamp to get IMU time, as
#   Kalibr's t_imu = t_cam + timeshift_cam_imu), "from Kalibr run on checkerboard sequence".
# IMU noise: ecd_davis240c_eklt_vio_imu.yaml beside this file.
cam0:
  T_cam_imu:
  - [0.999905117246, -0.0122374970355, 0.00632456886338, -0.00695407914621]
  - [0.0121780171243, 0.999882045134, 0.00935904469797, -0.00113061743091]
  - [-0.00643835413146, -0.00928113597812, 0.99993620202, -0.0342049805109]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  intrinsics: [199.09236648, 198.82882044, 132.19207128, 110.71265994]
  distortion_model: radtan
  distortion_coeffs: [-0.3684363117977873, 0.1509472435566583, -0.0002961305343848646, -0.000759431726241032]
  resolution: [240, 180]
  timeshift_cam_imu: 0.0027626144716691903
  rostopic: /dvs/image_raw

# DAVIS240C of the Event Camera Dataset (Mueggler et al., "The Event-Camera Dataset and
# Simulator", IJRR 2017), cam0 = the DVS / APS pixel array (one sensor), Kalibr camchain-imucam.
#
# Source: uzh-rpg/rpg_ultimate_slam_open @ cf674f5, calibration/DAVIS-IJRR17.yaml (the rpg
# "ncamera" layout; camera "dvs"), the calibration Ultimate SLAM (Rosinol Vidal et al., RA-L
# 2018) runs the ECD with. The repository is GPL-3.0; these numbers are measurements restated
# here as data, not code.
# - intrinsics, distortion_coeffs: the source's intrinsics.data and distortion.parameters.data
#   (radial-tangential k1 k2 p1 p2), unchanged.
# - T_cam_imu: the inverse of the source's T_B_C (camera -> IMU body), 12 significant digits
#   as the source gives them; T_B_C's translation is (6.7, 0.7, 34.3) mm.
# The ECD's own calib.txt (every sequence's, from rpg.ifi.uzh.ch/davis_data.html) is a
# different intrinsic calibration of the same camera, without T_cam_imu:
#   fx fy cx cy k1 k2 p1 p2 k3 = 199.092366542 198.82882047 132.192071378 110.712660011
#   -0.368436311798 0.150947243557 -0.000296130534385 -0.000759431726241 0.0
# IMU noise: ecd_davis240c_imu.yaml beside this file.
cam0:
  T_cam_imu:
  - [0.999905117246, 0.0121780171243, -0.00643835413146, -0.00653462768264]
  - [-0.0122374970355, 0.999882045134, -0.00928113597812, -0.000327323425226]
  - [0.00632456886338, 0.00935904469797, 0.99993620202, -0.0343046601021]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  intrinsics: [199.37143467278824, 199.7078674353677, 133.75438071590816, 113.99216995027632]
  distortion_model: radtan
  distortion_coeffs: [-0.38289915571515265, 0.18933636521343228, -0.0010024743349031492, -0.0005637766302076818]
  resolution: [240, 180]
  timeshift_cam_imu: 0.0
  rostopic: /dvs/image_raw

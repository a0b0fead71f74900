# Left DAVIS346 of MVSEC's indoor_flying sequences (Zhu et al., "The Multivehicle Stereo Event
# Camera Dataset", RA-L 2018), Kalibr camchain: cam0 of camchain-imucam-indoor_flying.yaml in
# indoor_flying_calib.zip (visiondata.cis.upenn.edu/mvsec). Licence: the MVSEC dataset's terms
# as its website states them; these numbers are measurements restated here as data.
#
# intrinsics, distortion_coeffs (equidistant k1..k4) and resolution as that file gives them;
# the same numbers appear verbatim in several public MVSEC readers (for instance the
# undistortion scripts of event-based optical-flow and stereo projects), which is where they
# were checked.
# T_cam_imu is NOT given here: no public copy of the file's cam0 T_cam_imu (nor of an MVSEC
# IMU noise model) was found to check it against, and a guessed transform would bias every
# run. Searched (public code, documentation, web pages and issue threads): the queries
# "camchain-imucam indoor_flying", "mvsec T_cam_imu", "indoor_flying_calib", "MVSEC
# indoor_flying camchain-imucam T_cam_imu", "mvsec indoor_flying body_T_cam0 config event VIO";
# the exact strings "camchain-imucam-indoor_flying", "226.38018519795807, 226.15002947047415",
# "-0.048031442223833355, 0.011330957517194437", "davis/left/imu"; the repositories
# daniilidis-group/mvsec (its site's calibration_format page defines T_cam_imu, IMU frame ->
# camera frame, and gives no numbers), TimoStoff/mvsec_eval (no calibration file),
# j-lumbres/imu-trajectory-mvsec (reads the zip's yaml, copies none of it), and repository
# names containing "mvsec", "esvo", "evio". Every other hit either loads
# camchain-imucam-indoor_flying.yaml from the downloaded zip at run time or restates only
# these intrinsics / distortion / the rectified projection (fx 199.6530123165822); asked for
# the IMU noise, the MVSEC maintainers point to the MPU-6150 data sheet (daniilidis-group/mvsec
# thread "questions about the noise of IMU data and image data"). MVSEC's change log (2018-04-20) says the indoor_flying IMU-camera extrinsics were
# corrected after release (the hexacopter's driver rotated the IMU axes), so copy T_cam_imu
# from the current indoor_flying_calib.zip into this file (a 4x4 list of rows, IMU -> camera)
# before running the estimator on MVSEC.
cam0:
  camera_model: pinhole
  intrinsics: [226.38018519795807, 226.15002947047415, 173.6470807871759, 133.73271487507847]
  distortion_model: equidistant
  distortion_coeffs: [-0.048031442223833355, 0.011330957517194437, -0.055378166304281135, 0.021500973881459395]
  resolution: [346, 260]
  rostopic: /davis/left/image_raw

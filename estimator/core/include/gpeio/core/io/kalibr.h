// Kalibr-style YAML calibration files (namespace gpeio::io).
//
// Camera chain, two layouts are read:
//   * Kalibr camchain / camchain-imucam: top-level `cam0:`, `cam1:` ... each with
//     camera_model (pinhole), intrinsics [fu fv pu pv], distortion_model (radtan |
//     equidistant | none), distortion_coeffs (radtan 4 or 5 with k3, equidistant 4),
//     resolution [w h], T_cam_imu (4x4, IMU -> camera, i.e. T_c_b) or T_B_C / T_b_c
//     (camera -> body), timeshift_cam_imu (t_imu = t_cam + shift).
//   * the rpg/ze "ncamera" layout of DAVIS-IJRR17.yaml: `cameras:` list of
//     {camera: {image_width, image_height, type: pinhole, intrinsics: {data: [fx fy cx cy]},
//     distortion: {type: radial-tangential | equidistant | none, parameters: {data: [...]}}},
//     T_B_C: {rows: 4, cols: 4, data: [16 values]}}.
//   Matrices may be a list of 4 rows or a {rows, cols, data} map. Rotations must be
//   orthonormal to 1e-4 (then re-orthonormalised) and the last row must be 0 0 0 1.
// IMU: accelerometer_noise_density, accelerometer_random_walk, gyroscope_noise_density,
//   gyroscope_random_walk, update_rate, at the top level or under `imu0:`.
// OpenCV's "%YAML:1.0" first line is tolerated. Errors throw ParseError naming the file and
// the line of the offending node (or of the parent map for a missing key).
#pragma once

#include <string>

#include "gpeio/core/camera.h"
#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/text.h"
#include "gpeio/core/types.h"

namespace gpeio::io {

/// Camera `cam_index` (cam0 = 0) of a camchain file. If require_extrinsics is false and the
/// camera has no T_cam_imu / T_B_C, T_b_c is identity.
CameraImuCalib readKalibrCamchain(const std::string& path, int cam_index = 0,
                                  bool require_extrinsics = true);
CameraImuCalib parseKalibrCamchain(const std::string& yaml_text, const std::string& name,
                                   int cam_index = 0, bool require_extrinsics = true);
/// Number of cameras in the file (either layout).
int countKalibrCameras(const std::string& path);

/// Writes a single-camera Kalibr camchain-imucam (cam0 with T_cam_imu = T_b_c^-1).
void writeKalibrCamchain(const std::string& path, const CameraImuCalib& calib,
                         bool overwrite = false);
std::string formatKalibrCamchain(const CameraImuCalib& calib);

ImuNoise readKalibrImu(const std::string& path);
ImuNoise parseKalibrImu(const std::string& yaml_text, const std::string& name);
void writeKalibrImu(const std::string& path, const ImuNoise& noise, bool overwrite = false);
std::string formatKalibrImu(const ImuNoise& noise);

/// Whether `path` names a Kalibr yaml (extension .yaml or .yml, any case); a calibration file
/// of any other name is read as an ECD calib.txt.
bool isKalibrYaml(const std::string& path);

/// Replaces `calib` (a dataset's, from `dataset`) by the files (CalibrationFiles,
/// dataset_source.h). files.camchain a Kalibr yaml (isKalibrYaml): the camera model and time
/// shift from its cam0, T_b_c too when it has T_cam_imu / T_B_C, the IMU noise when it holds
/// the noise keys (at the top level or under imu0) and files.imu is empty. files.camchain an
/// ECD calib.txt: the camera model alone (the dataset's size when it has one). T_b_c, time
/// shift and noise a file does not give stay the dataset's. files.imu: the IMU noise. Bad
/// files throw ParseError naming the file, line and key. Returns one line per part
/// ("camera: ...", "T_b_c: ...", "IMU noise: ...") saying where it came from.
std::string applyCalibrationFiles(DatasetCalibration& calib, const std::string& dataset,
                                  const CalibrationFiles& files);

}  // namespace gpeio::io

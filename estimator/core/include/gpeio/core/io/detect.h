// Guessing what a path holds (used by `gpeio inspect`), namespace gpeio::io.
// Rules, in order: a file starting with the AEDAT4 magic ("#!AER-DAT4.0"), the ROS1 bag
// magic ("#ROSBAG V2.0") or the HDF5 signature ("\x89HDF\r\n\x1a\n", read as MVSEC) is
// that recording, whatever its name; a directory with events.txt is an ECD folder; one with mav0/ (or that
// is mav0, holding imu0/ or state_groundtruth_estimate0/) is EuRoC. For files the name
// decides first (events.txt, imu.txt, groundtruth.txt, images.txt, calib.txt,
// groundtruth_full.txt, landmarks.txt, imu0/data.csv, state_groundtruth_estimate0/data.csv,
// sensor.yaml), then the content: the tracks header, YAML keys (cam0/cameras -> camchain,
// accelerometer_noise_density -> Kalibr IMU), or the separator and column count of the
// first data line (4 -> events, 7 -> ECD IMU, 8 -> TUM, ',' 7 -> EuRoC IMU, ',' 8 -> ESIM
// CSV trajectory, ',' 17 -> EuRoC ground truth, 20 -> groundtruth_full).
#pragma once

#include <string>

namespace gpeio::io {

enum class FileFormat {
  Unknown,
  EcdFolder,
  EurocFolder,
  EcdEvents,
  EcdImu,
  EcdGroundTruth,
  EcdImages,
  EcdCalib,
  GroundTruthFull,
  Landmarks,
  TumTrajectory,
  CsvTrajectory,
  EurocImuCsv,
  EurocGroundTruthCsv,
  EurocSensorYaml,
  Tracks,
  KalibrCamchain,
  KalibrImu,
  Aedat4,
  Rosbag,
  MvsecHdf5,
};

const char* formatName(FileFormat f);

/// Throws std::runtime_error "<path>: does not exist" for a missing path; Unknown if no rule fits.
FileFormat detectFormat(const std::string& path);

}  // namespace gpeio::io

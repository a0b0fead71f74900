// How `gpeio run` and `gpeio track` open a recording: the --calib and --topic options and
// io::openDataset with the front-end's image decoder. Include only where gpeio::frontend is.
#pragma once

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/frontend/image_io.h"
#include "run_setup.h"

namespace gpeio::tools {

struct DatasetCliOptions {
  io::CalibrationFiles calib;       ///< --calib / --imu-calib over the recording's calibration
  std::vector<std::string> topics;  ///< --topic STREAM=TOPIC, in the order given
};

inline void addDatasetOptions(CLI::App* cmd, DatasetCliOptions& o) {
  cmd->add_option("--calib", o.calib.camchain,
                  "Camera calibration over the recording's: a Kalibr camchain(-imucam) yaml "
                  "(cam0's model, and T_cam_imu when it has one; estimator/core/calib/) or an ECD "
                  "calib.txt (the model only); what the file does not give, T_b_c included, stays "
                  "the recording's (needed when the recording has no camera: AEDAT4, MVSEC, bags "
                  "without CameraInfo)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--imu-calib", o.calib.imu,
                  "Kalibr IMU yaml (noise densities, update_rate) overriding the recording's")
      ->check(CLI::ExistingFile);
  cmd->add_option("--topic", o.topics,
                  "STREAM=TOPIC: the bag topic or AEDAT4 stream (id or name) to read a stream from "
                  "when there are several (STREAM: events, imu, frames, camera_info, groundtruth; "
                  "repeatable)");
}

/// Opens the recording with --calib / --imu-calib applied (saying on stderr where each part of
/// the calibration comes from); nullptr (after a message naming --calib) when it has no camera.
inline std::unique_ptr<io::DatasetSource> openCameraDataset(const std::string& command,
                                                            const std::string& path,
                                                            const DatasetCliOptions& o) {
  if (!o.calib.imu.empty() && !io::isKalibrYaml(o.calib.imu))
    throw std::runtime_error(o.calib.imu + ": --imu-calib takes a Kalibr IMU yaml (.yaml / .yml)");
  io::DatasetOpenOptions open;
  open.decode_image = frontend::readIntensityImage;
  open.calibration = o.calib;  // the one rule of applyCalibrationFiles, in openDataset
  std::string sources;
  open.calibration_sources = &sources;
  for (const std::string& t : o.topics) io::addTopicChoice(open, t);
  std::unique_ptr<io::DatasetSource> source = io::openDataset(path, open);
  if (!o.calib.camchain.empty() || !o.calib.imu.empty())
    std::cerr << "gpeio " << command << ": calibration\n" << indentLines(sources, "  ");
  if (source->calibration().has_camera) return source;
  std::cerr << "gpeio " << command << ": " << path
            << ": the recording gives no camera calibration (ECD: camera.yaml or calib.txt; bag: "
               "a sensor_msgs/CameraInfo topic); give one with --calib FILE\n";
  return nullptr;
}

}  // namespace gpeio::tools

// How `gpeio run` and `gpeio track` open a recording: the --calib and --topic options and
// io::openDataset with the front-end's image decoder. Include only where gpeio::frontend is.
#pragma once

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/frontend/image_io.h"

namespace gpeio::tools {

struct DatasetCliOptions {
  std::string calib;                ///< --calib: calibration file replacing the recording's
  std::vector<std::string> topics;  ///< --topic STREAM=TOPIC, in the order given
};

inline void addDatasetOptions(CLI::App* cmd, DatasetCliOptions& o) {
  cmd->add_option("--calib", o.calib,
                  "Camera calibration replacing the recording's: Kalibr camchain yaml or ECD "
                  "calib.txt (needed when the recording has none: AEDAT4, MVSEC, bags without "
                  "CameraInfo)");
  cmd->add_option("--topic", o.topics,
                  "STREAM=TOPIC: the bag topic or AEDAT4 stream (id or name) to read a stream from "
                  "when there are several (STREAM: events, imu, frames, camera_info, groundtruth; "
                  "repeatable)");
}

/// Opens the recording; nullptr (after a message naming --calib) when it has no camera.
inline std::unique_ptr<io::DatasetSource> openCameraDataset(const std::string& command,
                                                            const std::string& path,
                                                            const DatasetCliOptions& o) {
  io::DatasetOpenOptions open;
  open.decode_image = frontend::readIntensityImage;
  open.calibration_file = o.calib;
  for (const std::string& t : o.topics) io::addTopicChoice(open, t);
  std::unique_ptr<io::DatasetSource> source = io::openDataset(path, open);
  if (source->calibration().has_camera) return source;
  std::cerr << "gpeio " << command << ": " << path
            << ": the recording gives no camera calibration (ECD: camera.yaml or calib.txt; bag: "
               "a sensor_msgs/CameraInfo topic); give one with --calib FILE\n";
  return nullptr;
}

}  // namespace gpeio::tools

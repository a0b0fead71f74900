// What a back-end run reads from a recording before it starts (namespace gpeio::pipeline):
// the dataset source (events and frames stay in it and are streamed), its calibration, the
// IMU and the ground truth, and the back-end configuration they imply.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gpeio/backend/backend_config.h"
#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/types.h"

namespace gpeio::pipeline {

struct RunDataset {
  std::shared_ptr<const io::DatasetSource> source;  ///< the recording (events, frames)
  io::DatasetCalibration calib;       ///< has_camera is true (loadRunDataset checks)
  std::vector<ImuSample> imu;         ///< at least 100 samples
  io::ImuRepairs imu_repairs;         ///< what reading an ECD imu.txt repaired (none elsewhere)
  std::optional<NavState> first_gt;   ///< ground-truth state for --init gt (full states)
  std::vector<StampedPose> groundtruth;
};

/// Opens `path` with io::openDataset (frames decoded by the front-end's image reader) and
/// loads it; throws std::runtime_error naming the missing or bad file.
RunDataset loadRunDataset(const std::string& path);
/// The same for an already opened source (e.g. one built in memory).
RunDataset loadRunDataset(std::shared_ptr<const io::DatasetSource> source);

/// Ground-truth state at (or just after) t_ns from full-state rows.
std::optional<NavState> groundTruthStateAt(const std::vector<io::GroundTruthState>& rows,
                                           Timestamp t_ns);

/// The back-end configuration for a dataset: the method ("ct-imu" or "gp-imu"), the
/// dataset's camera calibration and IMU noise (the caller applies its overrides after).
backend::BackendConfig backendConfigFor(const RunDataset& data, const std::string& method);

/// The camera the front-end tracks with: the calibration's model, its size taken from the
/// first frame when the calibration does not give it (calib.txt). Throws naming the frames'
/// location when there are none.
CameraModel frontendCamera(const RunDataset& data, const CameraModel& calibrated);

}  // namespace gpeio::pipeline

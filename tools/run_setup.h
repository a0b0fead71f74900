// Helpers of `gpeio run`: reading a dataset folder into the back-end's inputs and applying
// `--set key=value` overrides to the back-end configuration. Kept apart from cmd_run.cpp so
// the Monte-Carlo harness and the demo can reuse them.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gpeio/core/io/ecd.h"
#include "gpeio/core/types.h"

#if GPEIO_HAVE_BACKEND
#include "gpeio/backend/backend_config.h"
#endif

namespace gpeio::tools {

/// What `gpeio run` needs from a dataset folder (ECD layout plus the simulator's extras).
struct RunDataset {
  io::EcdFolder folder;
  CameraImuCalib calib;
  bool calib_has_extrinsics = false;  ///< false: calib.txt only, T_b_c = identity
  ImuNoise noise;
  bool noise_from_file = false;       ///< imu.yaml found
  std::vector<ImuSample> imu;
  std::optional<NavState> first_gt;   ///< ground-truth state for --init gt (groundtruth_full)
  std::vector<StampedPose> groundtruth;
};

/// Loads the folder; throws std::runtime_error naming the missing or bad file.
RunDataset loadRunDataset(const std::string& dir);

/// Ground-truth state at (or just after) t_ns from groundtruth_full.txt rows.
std::optional<NavState> groundTruthStateAt(const std::vector<io::GroundTruthState>& rows,
                                           Timestamp t_ns);

#if GPEIO_HAVE_BACKEND
/// Keys accepted by applyOverride, with a one-line description each (for --help).
const std::map<std::string, std::string>& overrideKeys();
/// Applies "key=value"; throws std::invalid_argument naming the key on an unknown key or a
/// value that does not parse. The config is validated afterwards by the estimator.
void applyOverride(backend::BackendConfig& cfg, const std::string& assignment);
#endif

}  // namespace gpeio::tools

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
#include <functional>

#include "gpeio/backend/backend_config.h"
#include "gpeio/backend/estimator.h"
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

/// The back-end configuration `gpeio run` uses for a dataset: the method, the dataset's
/// camera calibration and IMU noise, then the `--set` overrides in order.
backend::BackendConfig backendConfigFor(const RunDataset& data, const std::string& method,
                                        const std::vector<std::string>& sets);

/// The feeding loop of `gpeio run` (and of bench-backend, so both run the same cadence): each
/// IMU sample up to t_stop is added, then `feed_up_to(t)` adds the observations up to its
/// time; about every 10 ms of data est.update() runs and `after_update(t)` is called.
/// `stop()` is checked before each sample. Returns false if it stopped the loop. The caller
/// calls est.finish() and the last update.
bool driveEstimator(backend::Estimator& est, const std::vector<ImuSample>& imu, Timestamp t_stop,
                    const std::function<bool()>& stop,
                    const std::function<void(Timestamp)>& feed_up_to,
                    const std::function<void(Timestamp)>& after_update);
#endif

}  // namespace gpeio::tools

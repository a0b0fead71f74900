// `--set key=value` overrides of the back-end configuration, shared by `gpeio run` and
// `gpeio bench-backend` (the dataset loading and the drive loop are in gpeio::pipeline).
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "gpeio/core/io/kalibr.h"

#if GPEIO_HAVE_BACKEND
#include "gpeio/backend/backend_config.h"
#endif

namespace gpeio::tools {

/// Adds --calib FILE (Kalibr camchain(-imucam), cam0) and --imu-calib FILE (Kalibr IMU noise)
/// to a command that needs a camera or T_b_c; they override the dataset's calibration.
void addCalibrationOptions(CLI::App& cmd, io::CalibrationFiles& files);
/// Every line of `text` prefixed by `prefix`.
std::string indentLines(const std::string& text, const std::string& prefix);

#if GPEIO_HAVE_BACKEND
/// Keys accepted by applyOverride, each with its doc, default and range (for --help).
const std::map<std::string, std::string>& overrideKeys();
/// Applies "key=value" (backend::applySetting); throws std::invalid_argument naming the key on
/// an unknown, renamed or removed key or a value that does not parse. The config is validated
/// afterwards by the estimator.
void applyOverride(backend::BackendConfig& cfg, const std::string& assignment);
/// Applies a named profile (backend::applyProfile; "" = none) before the overrides.
void applyProfile(backend::BackendConfig& cfg, const std::string& name);
#endif

}  // namespace gpeio::tools

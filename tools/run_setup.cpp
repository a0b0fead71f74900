// See run_setup.h.
#include "run_setup.h"

#include <stdexcept>

#if GPEIO_HAVE_BACKEND
#include "gpeio/backend/backend_settings.h"
#endif

namespace gpeio::tools {

void addCalibrationOptions(CLI::App& cmd, io::CalibrationFiles& files) {
  cmd.add_option("--calib", files.camchain,
                 "Kalibr camchain(-imucam) yaml: cam0's camera model (pinhole; radtan or "
                 "equidistant) and T_cam_imu override the dataset's (calibration files: "
                 "estimator/core/calib/)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--imu-calib", files.imu,
                 "Kalibr IMU yaml (noise densities, update_rate) overriding the dataset's")
      ->check(CLI::ExistingFile);
}

std::string indentLines(const std::string& text, const std::string& prefix) {
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::size_t stop = end == std::string::npos ? text.size() : end;
    out += prefix + text.substr(start, stop - start) + "\n";
    start = stop + 1;
  }
  return out;
}

#if GPEIO_HAVE_BACKEND
const std::map<std::string, std::string>& overrideKeys() {
  static const std::map<std::string, std::string> keys = [] {
    std::map<std::string, std::string> m;
    for (const backend::Setting& s : backend::backendSettings()) m[s.key] = backend::settingHelp(s);
    return m;
  }();
  return keys;
}

void applyOverride(backend::BackendConfig& cfg, const std::string& assignment) {
  try {
    backend::applySetting(cfg, assignment);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--set: ") + e.what());
  }
}

void applyProfile(backend::BackendConfig& cfg, const std::string& name) {
  if (name.empty()) return;
  try {
    backend::applyProfile(cfg, name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--profile: ") + e.what());
  }
}
#endif

}  // namespace gpeio::tools

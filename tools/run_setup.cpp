// See run_setup.h.
#include "run_setup.h"

#include <stdexcept>

#if GPEIO_HAVE_BACKEND
#include "gpeio/backend/backend_settings.h"
#endif

namespace gpeio::tools {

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

// The front-end's settings: every field of TrackerConfig (with its nested detector, solver,
// frame-check, alignment and re-identification options) and of FeatureManagerConfig, with its
// default read from a default-constructed struct, its unit and its meaning. The settings table
// of estimator/frontend/README.md is frontendSettingsMarkdown() (`gpeio settings --frontend`);
// a test checks that it equals the README's and that it has one row per field of the structs.
#pragma once

#include <string>
#include <vector>

namespace gpeio::frontend {

struct FrontendSetting {
  std::string config;  ///< "TrackerConfig" or "FeatureManagerConfig"
  std::string name;    ///< member path inside it, e.g. "verify.align.max_iterations"
  std::string value;   ///< the default
  std::string unit;    ///< "" when dimensionless
  std::string doc;
};

std::vector<FrontendSetting> frontendSettings();
/// One Markdown table per config struct, each under a bold line naming it.
std::string frontendSettingsMarkdown();

}  // namespace gpeio::frontend

// The settings table of BackendConfig: one row per user setting (key, member, one-line doc
// with unit, parser, range check). `gpeio run --set`, its help, the study files' backend.<key>
// parameters, BackendConfig::validate()'s range checks and the settings reference of
// tools/README.md are all produced from it; and the named profiles (--profile).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "gpeio/backend/backend_config.h"

namespace gpeio::backend {

/// One setting of BackendConfig.
struct Setting {
  std::string key;     ///< the --set key (in study files backend.<key>)
  std::string member;  ///< the BackendConfig member it sets (named by validation errors)
  std::string doc;     ///< one line: meaning and unit
  std::string type;    ///< what the parser accepts: number, integer, 0|1, a|b|..., factor
  /// The value of cfg as its --set text (a factor, which multiplies the current value: 1).
  std::function<std::string(const BackendConfig&)> get;
  /// Parses value and assigns it; throws std::invalid_argument naming the key and the value.
  std::function<void(BackendConfig&, const std::string&)> set;
  /// Throws std::invalid_argument naming the member, the value and the allowed range when
  /// cfg's value is out of it (empty: any parsed value is allowed).
  std::function<void(const BackendConfig&)> check;
  std::string allowed;  ///< the allowed values as text, for the docs ("" for none)
  bool study_shortcut = false;  ///< a study file may also write it without backend.
};

/// Every setting, in the order of the docs.
const std::vector<Setting>& backendSettings();
/// The setting of key, or nullptr.
const Setting* findSetting(const std::string& key);
/// Applies "key=value". Throws std::invalid_argument naming the key: unknown (with the known
/// keys), renamed or removed (naming the key to use, or where the option went), or a value
/// that does not parse. Ranges are checked by BackendConfig::validate().
void applySetting(BackendConfig& cfg, const std::string& assignment);
/// "doc (unit); default D; allowed A" for the --set help of key (throws for an unknown key).
std::string settingHelp(const Setting& s);
/// The settings reference: a Markdown table of every key with its doc, type, default and
/// allowed values (tools/README.md, "Back-end settings").
std::string settingsMarkdown();

/// Named profiles, applied before the --set overrides.
std::vector<std::string> profileNames();
/// What profile `name` sets, as key=value assignments of the settings table or member=value
/// for a member without a key (documentation and tests).
std::vector<std::string> profileAssignments(const std::string& name);
/// Applies profile `name`; throws std::invalid_argument naming it and the known profiles.
void applyProfile(BackendConfig& cfg, const std::string& name);

}  // namespace gpeio::backend

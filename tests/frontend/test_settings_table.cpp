// The front-end's settings table (gpeio/frontend/settings_table.h): one row per field of the
// config structs, defaults read from the structs, and the README's copy kept equal to it.
#include <array>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpeio/frontend/event_tracker.h"
#include "gpeio/frontend/settings_table.h"
#include "test_support.h"

namespace gpeio::frontend {
namespace {

TEST(FrontendSettings, TheTableHasOneRowPerFieldOfTheTrackerAndManagerConfigs) {
  const std::string dir = "estimator/frontend/include/gpeio/frontend/";
  // {header, struct, the table's config, member prefix}
  const std::vector<std::array<std::string, 4>> structs = {
      {"event_tracker.h", "TrackerConfig", "TrackerConfig", ""},
      {"patch_cost.h", "PatchSolverOptions", "TrackerConfig", "solver_options."},
      {"patch_linear.h", "LinearSolverOptions", "TrackerConfig", "linear_options."},
      {"detector.h", "DetectorConfig", "TrackerConfig", "detector."},
      {"event_tracker.h", "FrameVerifyConfig", "TrackerConfig", "verify."},
      {"frame_align.h", "FrameAlignOptions", "TrackerConfig", "verify.align."},
      {"event_tracker.h", "ReidConfig", "TrackerConfig", "reid."},
      {"feature_manager.h", "FeatureManagerConfig", "FeatureManagerConfig", ""}};
  std::set<std::string> expected, rows;
  for (const auto& [header, name, config, prefix] : structs)
    for (const auto& field : test::structFields(dir + header, name)) {
      bool nested = false;  // a sub-struct: its fields are the rows
      for (const auto& s : structs) nested |= s[2] == config && s[3] == prefix + field.first + ".";
      if (!nested) expected.insert(config + " " + prefix + field.first);
    }
  for (const FrontendSetting& s : frontendSettings()) {
    EXPECT_TRUE(rows.insert(s.config + " " + s.name).second) << s.name << ": two rows";
    EXPECT_FALSE(s.value.empty()) << s.name;
    EXPECT_FALSE(s.doc.empty()) << s.name;
  }
  EXPECT_EQ(rows, expected) << "a field without a row, or a row without a field";
  EXPECT_GT(rows.size(), 70u);
}

TEST(FrontendSettings, TheDefaultsAreTheStructsDefaults) {
  const TrackerConfig t;
  bool seen_patch = false, seen_solver = false, seen_keep = false;
  for (const FrontendSetting& s : frontendSettings()) {
    if (s.name == "patch_size") seen_patch = s.value == std::to_string(t.patch_size);
    if (s.name == "solver") seen_solver = s.value == "linearized";
    if (s.name == "reid.keep_s") seen_keep = s.value == "2" && s.unit == "s";
  }
  EXPECT_TRUE(seen_patch && seen_solver && seen_keep);
}

TEST(FrontendSettings, TheFrontendReadmeTableIsTheGeneratedOne) {
  const auto section = test::markedSection("estimator/frontend/README.md", "front-end settings");
  ASSERT_TRUE(section) << "estimator/frontend/README.md: no front-end settings markers";
  EXPECT_EQ(*section, frontendSettingsMarkdown())
      << "replace the section between the markers with `gpeio settings --frontend`";
}

}  // namespace
}  // namespace gpeio::frontend

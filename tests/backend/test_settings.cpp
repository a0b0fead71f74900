// The settings table of BackendConfig (backend_settings.h): every key round-trips through its
// parser and its reader, an unknown, renamed or removed key and an out-of-range value are
// refused by name, the tools/README.md reference is the generated table, and the paper profile
// sets exactly its settings.
#include <array>
#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include "gpeio/backend/backend_settings.h"
#include "test_support.h"
#include <gtest/gtest.h>

namespace gpeio::backend {
namespace {

/// The message of the std::invalid_argument `f` throws ("" when it throws none).
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// The defaults with a camera (the default config has none, which validate() refuses).
BackendConfig withCamera(BackendConfig c = {}) {
  c.calib.camera.fx = c.calib.camera.fy = 200;
  c.calib.camera.cx = 120;
  c.calib.camera.cy = 90;
  return c;
}

/// A value of s other than its default that its range allows (as --set text).
std::string otherValue(const Setting& s) {
  const BackendConfig d;
  const std::string def = s.get(d);
  if (s.type == "0|1") return def == "1" ? "0" : "1";
  if (s.type.find('|') != std::string::npos) {
    std::istringstream names(s.type);
    for (std::string n; std::getline(names, n, '|');)
      if (n != def) return n;
  }
  const double x = std::stod(def);
  for (double v : {2 * x, x / 2, x + 1, x - 1, 0.5, 1.0, 2.0}) {
    if (s.type == "integer" && v != std::floor(v)) continue;
    std::ostringstream os;
    os.precision(17);
    os << v;
    BackendConfig c;
    s.set(c, os.str());
    if (s.get(c) != def && errorOf([&] { s.check(c); }).empty()) return os.str();
  }
  ADD_FAILURE() << s.key << ": no other value in range";
  return def;
}

TEST(BackendSettings, EveryKeyRoundTrips) {
  std::set<std::string> keys;
  for (const Setting& s : backendSettings()) {
    EXPECT_TRUE(keys.insert(s.key).second) << "duplicate key " << s.key;
    EXPECT_FALSE(s.doc.empty()) << s.key;
    EXPECT_EQ(findSetting(s.key), &s);
    if (s.type == "factor") continue;  // FactorsMultiplyWhatTheyScale
    const std::string v = otherValue(s);
    BackendConfig a;
    applySetting(a, s.key + "=" + v);
    const std::string read = s.get(a);
    EXPECT_NE(read, s.get(BackendConfig{})) << s.key << " did not change";
    // The text it reads back sets the same value again.
    BackendConfig b;
    applySetting(b, s.key + "=" + read);
    EXPECT_EQ(s.get(b), read) << s.key;
    if (s.type == "number" || s.type == "integer") EXPECT_EQ(std::stod(read), std::stod(v)) << s.key;
    else EXPECT_EQ(read, v) << s.key;
    // Only its own key changed.
    for (const Setting& o : backendSettings()) {
      if (o.key != s.key && o.member != s.member) {
        EXPECT_EQ(o.get(a), o.get(BackendConfig{})) << s.key << " changed " << o.key;
      }
    }
  }
}

TEST(BackendSettings, FactorsMultiplyWhatTheyScale) {
  BackendConfig c;
  const BackendConfig d;
  applySetting(c, "qc_scale=2");
  EXPECT_EQ(c.inertial.wnoa.Qc, 2 * d.inertial.wnoa.Qc);
  applySetting(c, "qc_rotation_scale=4");
  EXPECT_EQ(c.inertial.wnoa.Qc(0, 0), 2 * d.inertial.wnoa.Qc(0, 0));
  EXPECT_EQ(c.inertial.wnoa.Qc(3, 3), 8 * d.inertial.wnoa.Qc(3, 3));
  applySetting(c, "assumed_imu_noise_scale=3");
  const ImuNoise &n = c.inertial.preintegration.noise, &n0 = d.inertial.preintegration.noise;
  EXPECT_EQ(n.accel_noise_density, 3 * n0.accel_noise_density);
  EXPECT_EQ(n.accel_random_walk, 3 * n0.accel_random_walk);
  EXPECT_EQ(n.gyro_noise_density, 3 * n0.gyro_noise_density);
  EXPECT_EQ(n.gyro_random_walk, 3 * n0.gyro_random_walk);
  EXPECT_EQ(n.rate_hz, n0.rate_hz);
  EXPECT_NE(errorOf([&] { applySetting(c, "qc_scale=0"); }).find("qc_scale"), std::string::npos);
}

TEST(BackendSettings, RejectsAnUnknownKeyByName) {
  BackendConfig c;
  const std::string e = errorOf([&] { applySetting(c, "no_such_key=1"); });
  EXPECT_NE(e.find("unknown key 'no_such_key'"), std::string::npos) << e;
  EXPECT_NE(e.find("window_knots"), std::string::npos) << "lists the known keys: " << e;
  EXPECT_NE(errorOf([&] { applySetting(c, "window_knots"); }).find("key=value"), std::string::npos);
}

TEST(BackendSettings, RejectsRenamedAndRemovedKeysNamingTheReplacement) {
  BackendConfig c;
  EXPECT_NE(errorOf([&] { applySetting(c, "pixel_sigma=1"); }).find("renamed assumed_pixel_sigma"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { applySetting(c, "imu_noise_scale=2"); }).find("renamed assumed_imu_noise_scale"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { applySetting(c, "qc_adaptive=0"); }).find("--profile paper"), std::string::npos);
  for (const char* k : {"fej", "marginalize_obs_horizon_knots", "marginalize_min_parallax_deg",
                        "low_parallax_into_prior", "landmark_inverse_depth", "ct_gyro_rotation",
                        "ct_gyro_rate", "absolute_cost_tolerance", "max_iterations_after_gating"}) {
    const std::string e = errorOf([&] { applySetting(c, std::string(k) + "=1"); });
    EXPECT_NE(e.find(std::string("setting ") + k + ": removed"), std::string::npos) << e;
    EXPECT_NE(e.find("what_did_not_work.md"), std::string::npos) << e;
  }
}

TEST(BackendSettings, RejectsValuesThatDoNotParseByName) {
  BackendConfig c;
  for (const char* a : {"window_knots=4.5", "window_knots=abc", "huber_px=nan", "huber_px=inf",
                        "whiten_distortion=2", "linear_solver=dense_qr", "window_knots=1e10"}) {
    const std::string e = errorOf([&] { applySetting(c, a); });
    const std::string key = std::string(a).substr(0, std::string(a).find('='));
    EXPECT_NE(e.find("setting " + key + ":"), std::string::npos) << a << ": " << e;
  }
}

TEST(BackendSettings, RejectsAnOutOfRangeValueByName) {
  // -2 is below every setting's range (warm_restart's starts at -1).
  for (const Setting& s : backendSettings()) {
    if (!s.check) continue;
    BackendConfig c;
    const std::string e = errorOf([&] {
      applySetting(c, s.key + "=-2");
      c.validate();
    });
    EXPECT_NE(e.find(s.member + " = -"), std::string::npos) << s.key << ": " << e;
    EXPECT_NE(e.find("is out of range (allowed: "), std::string::npos) << s.key << ": " << e;
    EXPECT_NE(e.find("setting " + s.key), std::string::npos) << s.key << ": " << e;
  }
  EXPECT_NO_THROW(withCamera().validate());
}

TEST(BackendSettings, ToolsReadmeReferenceIsTheGeneratedTable) {
  const auto section = test::markedSection("tools/README.md", "settings table");
  ASSERT_TRUE(section) << "tools/README.md: no settings table markers";
  EXPECT_EQ(*section, settingsMarkdown())
      << "replace the section between the markers with `gpeio settings --markdown`";
}

TEST(BackendSettings, EverySettingIsDocumentedOnceInTheTable) {
  std::set<std::string> members;
  for (const Setting& s : backendSettings()) members.insert(s.member);
  const std::vector<std::array<std::string, 3>> structs = {
      {"estimator/backend/include/gpeio/backend/backend_config.h", "BackendConfig", ""},
      {"estimator/backend/include/gpeio/backend/backend_config.h", "CtImuConfig", "ct_imu."},
      {"estimator/backend/include/gpeio/backend/backend_config.h", "GpImuConfig", "gp_imu."},
      {"estimator/backend/include/gpeio/backend/triangulation.h", "TriangulationConfig", "triangulation."},
      {"estimator/inertial/include/gpeio/inertial/inertial_config.h", "AdaptiveQcConfig",
       "inertial.wnoa.adaptive."}};
  int keyed = 0;
  for (const auto& [path, name, prefix] : structs)
    for (const auto& [field, documented] : test::structFields(path, name)) {
      const bool in_table = members.count(prefix + field) > 0;
      keyed += in_table ? 1 : 0;
      // A setting's doc is its table row; a field without a key needs its own one line.
      EXPECT_NE(in_table, documented) << prefix << field << (in_table ? ": documented beside the table" : ": no doc");
    }
  EXPECT_GT(keyed, 50);
}

TEST(BackendProfiles, PaperSetsExactlyTheFixedQcPixelNoiseAndCeresTrustRegion) {
  const std::vector<std::string> expected = {"inertial.wnoa.adaptive.enabled=0",
                                             "ct_interp_uncertainty=0",
                                             "gp_imu.preint_pose_uncertainty=0",
                                             "initial_trust_region_radius=1e4"};
  EXPECT_EQ(profileAssignments("paper"), expected);
  BackendConfig c;
  const BackendConfig d;
  applyProfile(c, "paper");
  EXPECT_FALSE(c.inertial.wnoa.adaptive.enabled);
  EXPECT_EQ(c.ct_imu.interp_uncertainty, 0.0);
  EXPECT_FALSE(c.gp_imu.preint_pose_uncertainty);
  EXPECT_EQ(c.initial_trust_region_radius, 1e4);
  for (const Setting& s : backendSettings()) {
    if (s.key != "ct_interp_uncertainty" && s.key != "initial_trust_region_radius") {
      EXPECT_EQ(s.get(c), s.get(d)) << s.key;
    }
  }
  EXPECT_EQ(c.inertial.wnoa.Qc, d.inertial.wnoa.Qc);
  EXPECT_EQ(c.inertial.wnoa.adaptive.window_s, d.inertial.wnoa.adaptive.window_s);
  EXPECT_NO_THROW(withCamera(c).validate());
  // --set after the profile overrides it.
  applySetting(c, "initial_trust_region_radius=1e8");
  EXPECT_EQ(c.initial_trust_region_radius, 1e8);
}

TEST(BackendProfiles, RejectsAnUnknownProfileByName) {
  BackendConfig c;
  const std::string e = errorOf([&] { applyProfile(c, "papers"); });
  EXPECT_NE(e.find("unknown profile 'papers'"), std::string::npos) << e;
  EXPECT_NE(e.find("paper"), std::string::npos) << e;
}

}  // namespace
}  // namespace gpeio::backend

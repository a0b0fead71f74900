// Scene files: every shipped scene loads, strict errors name the file and the key, the
// effective-config dump loads back to the same configuration.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "gpeio/sim/scene.h"
#include "test_support.h"

namespace gpeio::sim {
namespace {

std::string scenePath(const std::string& name) {
  return gpeio::test::sourceDir() + "/scenes/" + name + ".yaml";
}

SceneLoadOptions sharedOptions() {
  SceneLoadOptions o;
  if (auto d = gpeio::test::sharedDataDir()) o.shared_data_dir = *d;
  return o;
}

std::string writeScene(const std::string& dir, const std::string& body) {
  const std::string path = dir + "/scene.yaml";
  std::ofstream(path) << body;
  return path;
}

const char* kMinimal = R"(camera:
  width: 64
  height: 48
  intrinsics: [50, 50, 31.5, 23.5]
meshes:
  - mesh: MESH
    texture: procedural:checker:1
trajectory:
  type: shake
  duration_s: 1
)";

std::string minimalScene(const std::string& dir, const std::string& extra = "",
                         const std::string& replace_from = "", const std::string& replace_to = "") {
  std::string s = kMinimal;
  s.replace(s.find("MESH"), 4, gpeio::test::sourceDir() + "/scenes/assets/plane.obj");
  if (!replace_from.empty()) s.replace(s.find(replace_from), replace_from.size(), replace_to);
  return writeScene(dir, s + extra);
}

void expectLoadError(const std::string& path, const std::vector<std::string>& parts) {
  try {
    loadScene(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg;
  }
}

TEST(Scene, ShippedScenesLoad) {
  for (const char* name : {"shapes", "boxes", "room"}) {
    const SceneConfig s = loadScene(scenePath(name));
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.meshes.empty());
    EXPECT_GT(s.duration_s, 0);
    const auto traj = makeTrajectory(s);
    EXPECT_EQ(traj->startTime(), 0);
    EXPECT_GE(traj->endTime(), fromSeconds(s.duration_s));
  }
  const SceneConfig shapes = loadScene(scenePath("shapes"));
  EXPECT_EQ(shapes.calib.camera.width, 240);
  EXPECT_EQ(shapes.calib.camera.distortion, Distortion::RadTan);
  EXPECT_NEAR(shapes.calib.T_b_c.translation().z(), 0.0342573613538, 1e-12);
  const SceneConfig room = loadScene(scenePath("room"));
  EXPECT_EQ(room.calib.camera.width, 346);
  EXPECT_EQ(room.calib.camera.distortion, Distortion::Equidistant);
}

// The room flight starts with a hover; a static start (init_window_s) takes its first second
// as still, so the fitted spline must not drift there (with three hold waypoints it moved at
// 0.01-0.05 m/s, inside the static tests, and every room run started with that velocity error).
TEST(Scene, RoomHoverIsStillDuringTheStaticStartWindow) {
  const auto traj = makeTrajectory(loadScene(scenePath("room")));
  for (Timestamp t = 0; t <= fromSeconds(1.0); t += fromSeconds(0.01)) {
    const TrajectorySample s = traj->sample(t);
    EXPECT_LT(s.v_w.norm(), 0.005) << "t = " << toSeconds(t) << " s";
    EXPECT_LT(s.omega_b.norm(), 0.001) << "t = " << toSeconds(t) << " s";
  }
}

TEST(Scene, PosterReplaysTheSharedTrajectory) {
  GPEIO_REQUIRE_SHARED_DATA();
  const SceneConfig s = loadScene(scenePath("poster"), sharedOptions());
  EXPECT_EQ(s.trajectory.type, TrajectoryConfig::Type::Replay);
  const auto traj = makeTrajectory(s);
  EXPECT_GT(toSeconds(traj->endTime()), 59.0);
  // The camera looks at the poster (plane x = 5.33) the whole time.
  for (Timestamp t = 0; t < traj->endTime(); t += kSToNs) {
    const SE3d T_w_c = traj->sample(t).T_w_b * s.calib.T_b_c;
    const Vec3 z = T_w_c.so3() * Vec3::UnitZ();
    EXPECT_GT(z.x(), 0.8);
    EXPECT_LT(T_w_c.translation().x(), 5.0);
  }
}

TEST(Scene, SharedDataVariableUnsetIsAClearError) {
  const std::string dir = gpeio::test::makeTempDir("scene_env");
  const std::string path = minimalScene(
      dir, "", "  type: shake\n  duration_s: 1\n",
      "  type: replay\n  file: ${GPEIO_SHARED_DATA}/ecd/trajectories/poster_6dof.csv\n");
  const char* old = std::getenv("GPEIO_SHARED_DATA");
  const std::string saved = old ? old : "";
  unsetenv("GPEIO_SHARED_DATA");
  expectLoadError(path, {"scene.yaml", "trajectory.file", "GPEIO_SHARED_DATA", "not set"});
  setenv("GPEIO_SHARED_DATA", (dir + "/nowhere").c_str(), 1);
  expectLoadError(path, {"trajectory.file", "not found"});
  if (old) setenv("GPEIO_SHARED_DATA", saved.c_str(), 1);
  else unsetenv("GPEIO_SHARED_DATA");
}

TEST(Scene, StrictErrorsNameFileLineAndKey) {
  const std::string dir = gpeio::test::makeTempDir("scene_err");
  EXPECT_NO_THROW(loadScene(minimalScene(dir)));
  expectLoadError(minimalScene(dir, "colour: red\n"), {"scene.yaml:", "key 'colour'", "unknown key"});
  expectLoadError(minimalScene(dir, "events:\n  C_pos: 0.5\n  C_poz: 0.5\n"),
                  {"key 'events.C_poz'", "unknown key"});
  expectLoadError(minimalScene(dir, "events:\n  C_pos: -1\n"), {"key 'events.C_pos'", "out of range"});
  expectLoadError(minimalScene(dir, "imu:\n  rate_hz: abc\n"), {"key 'imu.rate_hz'", "expected a number"});
  expectLoadError(minimalScene(dir, "", "width: 64", "width: 0"), {"key 'camera.width'", "out of range"});
  // A finite but absurd number made the shake motion write NaN into imu.txt.
  expectLoadError(minimalScene(dir, "  peak_rate: [1e308, 1, 1]\n"),
                  {"scene.yaml:", "key 'trajectory.peak_rate'", "1e+308 is out of range"});
  expectLoadError(minimalScene(dir, "  peak_rate: [5000, 1, 1]\n"),
                  {"key 'trajectory.peak_rate'", "5000 is out of range [-1000, 1000]"});
  expectLoadError(minimalScene(dir, "  lin_freq_hz: [1e-9, 1, 1]\n"),
                  {"key 'trajectory.lin_freq_hz'", "out of range [0.001, 1000]"});
  expectLoadError(minimalScene(dir, "  centre:\n    position: [0, 0, 2e9]\n"),
                  {"key 'trajectory.centre.position'", "2e+09 is out of range"});
  expectLoadError(minimalScene(dir, "", "assets/plane.obj", "assets/nope.obj"),
                  {"scene.yaml:6", "key 'meshes[0].mesh'", "nope.obj", "not found"});
  expectLoadError(minimalScene(dir, "", "procedural:checker:1", "missing_texture.png"),
                  {"key 'meshes[0].texture'", "missing_texture.png", "not found"});
  expectLoadError(minimalScene(dir, "", "procedural:checker:1", "procedural:marble:1"),
                  {"key 'meshes[0].texture'", "procedural"});
  expectLoadError(minimalScene(dir, "", "type: shake", "type: zigzag"),
                  {"key 'trajectory.type'", "zigzag"});
  expectLoadError(minimalScene(dir, "", "  duration_s: 1\n", "\n"),
                  {"key 'trajectory.duration_s'", "missing"});
  expectLoadError(writeScene(dir, "meshes: []\n"), {"key 'camera'", "missing"});
  expectLoadError(writeScene(dir, "camera: [1, 2\n"), {"scene.yaml:", "YAML"});
}

TEST(Scene, SeedsAreDerivedPerComponent) {
  SceneConfig s = loadScene(scenePath("shapes"));
  applySeed(&s, 7);
  const auto a = s;
  EXPECT_NE(a.imu.seed, a.events.seed);
  EXPECT_NE(a.events.seed, a.tracks.seed);
  applySeed(&s, 8);
  EXPECT_NE(a.imu.seed, s.imu.seed);
  applySeed(&s, 7);
  EXPECT_EQ(a.imu.seed, s.imu.seed);
}

TEST(Scene, EffectiveDumpLoadsBackIdentically) {
  const std::string dir = gpeio::test::makeTempDir("scene_dump");
  for (const char* name : {"shapes", "boxes", "room"}) {
    const SceneConfig a = loadScene(scenePath(name));
    const std::string path = dir + "/" + name + "_effective.yaml";
    std::ofstream(path) << sceneToYaml(a);
    const SceneConfig b = loadScene(path);
    EXPECT_EQ(sceneToYaml(b), sceneToYaml(a)) << name;
    EXPECT_EQ(b.imu.seed, a.imu.seed);
    // Same trajectory
    const auto ta = makeTrajectory(a), tb = makeTrajectory(b);
    const Timestamp t = fromSeconds(a.duration_s / 2);
    EXPECT_LT((ta->sample(t).T_w_b.translation() - tb->sample(t).T_w_b.translation()).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace gpeio::sim

// The simulation pipeline (library) and `gpeio simulate` (tool): outputs, determinism,
// refusal to overwrite.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "gpeio/sim/simulator.h"
#include "test_support.h"

namespace gpeio::sim {
namespace {

namespace fs = std::filesystem;

std::string scenePath(const std::string& name) {
  return gpeio::test::sourceDir() + "/scenes/" + name + ".yaml";
}

class CollectSink final : public SimulationSink {
 public:
  void onEvents(const std::vector<Event>& e) override { events.insert(events.end(), e.begin(), e.end()); }
  void onFrame(const ApsFrame& f) override { frames.push_back(f); }
  void onProgress(const SimulationProgress& p) override { last = p; ++progress_calls; }
  std::vector<Event> events;
  std::vector<ApsFrame> frames;
  SimulationProgress last;
  int progress_calls = 0;
};

TEST(Pipeline, NoRenderProducesImuGroundTruthAndTracks) {
  Simulator sim(loadScene(scenePath("shapes")));
  SimulationOptions opt;
  opt.duration_ns = kSToNs;
  opt.render = false;
  const SimulationOutput a = sim.run(opt);
  EXPECT_EQ(a.imu.size(), 1001u);
  EXPECT_EQ(a.groundtruth.size(), 201u);
  EXPECT_EQ(a.landmarks.size(), 150u);
  EXPECT_GT(a.tracks.size(), 1000u);
  EXPECT_EQ(a.num_events, 0u);
  const SimulationOutput b = sim.run(opt);
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (size_t i = 0; i < a.tracks.size(); ++i) {
    EXPECT_EQ(a.tracks[i].t_ns, b.tracks[i].t_ns);
    EXPECT_EQ(a.tracks[i].pixel, b.tracks[i].pixel);
  }
  for (size_t i = 0; i < a.imu.size(); ++i) EXPECT_EQ(a.imu[i].accel, b.imu[i].accel);
  opt.duration_ns = 100 * kSToNs;
  EXPECT_THROW(sim.run(opt), std::invalid_argument);  // longer than the trajectory
}

TEST(Pipeline, RenderedRunMakesSortedDeterministicEventsAndFrames) {
  SceneConfig scene = loadScene(scenePath("shapes"));
  scene.tracks.num_landmarks = 10;
  Simulator sim(scene);
  SimulationOptions opt;
  opt.duration_ns = 300'000'000;
  CollectSink a, b;
  const SimulationOutput ra = sim.run(opt, &a);
  sim.run(opt, &b);
  ASSERT_GT(a.events.size(), 1000u);
  EXPECT_EQ(ra.num_events, a.events.size());
  EXPECT_GT(ra.num_renders, 30u);  // adaptive sampling at well above the frame rate
  EXPECT_EQ(a.frames.size(), 6u);  // 20 Hz over 0.3 s: frames at 0, 50, ..., 250 ms
  EXPECT_GE(a.progress_calls, 1);
  EXPECT_EQ(a.last.t_ns, opt.duration_ns);
  int on = 0;
  for (size_t i = 0; i < a.events.size(); ++i) {
    const Event& e = a.events[i];
    if (i) {
      EXPECT_GE(e.t_ns, a.events[i - 1].t_ns);
    }
    EXPECT_GT(e.t_ns, 0);
    EXPECT_LE(e.t_ns, opt.duration_ns);
    EXPECT_LT(e.x, 240);
    EXPECT_LT(e.y, 180);
    on += e.polarity > 0;
  }
  EXPECT_GT(on, 0);
  EXPECT_LT(on, static_cast<int>(a.events.size()));
  ASSERT_EQ(a.events.size(), b.events.size());
  for (size_t i = 0; i < a.events.size(); ++i) {
    ASSERT_EQ(a.events[i].t_ns, b.events[i].t_ns);
    ASSERT_EQ(a.events[i].x, b.events[i].x);
    ASSERT_EQ(a.events[i].polarity, b.events[i].polarity);
  }
  EXPECT_EQ(a.frames[3].image.data, b.frames[3].image.data);
}

/// Runs `scene` for `duration_ns` with the given render-ahead depth and footprint mask.
SimulationOutput runVariant(SceneConfig scene, Timestamp duration_ns, int render_ahead,
                            bool footprint_mask, CollectSink* sink) {
  scene.renderer.footprint_mask = footprint_mask;
  Simulator sim(scene);
  SimulationOptions opt;
  opt.duration_ns = duration_ns;
  opt.render_ahead = render_ahead;
  return sim.run(opt, sink);
}

void expectSameStreams(const CollectSink& a, const CollectSink& b) {
  ASSERT_EQ(a.events.size(), b.events.size());
  for (size_t i = 0; i < a.events.size(); ++i) {
    ASSERT_EQ(a.events[i].t_ns, b.events[i].t_ns) << "event " << i;
    ASSERT_EQ(a.events[i].x, b.events[i].x) << "event " << i;
    ASSERT_EQ(a.events[i].y, b.events[i].y) << "event " << i;
    ASSERT_EQ(a.events[i].polarity, b.events[i].polarity) << "event " << i;
  }
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_EQ(a.frames[i].t_ns, b.frames[i].t_ns);
    EXPECT_EQ(a.frames[i].image.data, b.frames[i].image.data) << "frame " << i;
  }
}

// The fast paths (render thread ahead of the events, stencilled pinhole footprint) against
// the plain reference (one thread, every virtual pixel shaded): identical streams.
TEST(Pipeline, RenderAheadAndFootprintMaskGiveTheReferenceEventsAndFrames) {
  SceneConfig scene = loadScene(scenePath("shapes"));  // radtan lens: a real footprint
  scene.tracks.num_landmarks = 10;
  CollectSink ref, fast, ahead1;
  const SimulationOutput r = runVariant(scene, 300'000'000, 0, false, &ref);
  const SimulationOutput f = runVariant(scene, 300'000'000, 4, true, &fast);
  runVariant(scene, 300'000'000, 1, true, &ahead1);
  ASSERT_GT(ref.events.size(), 1000u);
  EXPECT_FALSE(r.timings.render_ahead);
  EXPECT_TRUE(f.timings.render_ahead);
  EXPECT_EQ(r.num_renders, f.num_renders);
  EXPECT_EQ(r.num_frames, f.num_frames);
  EXPECT_NE(f.renderer_info.find("footprint mask"), std::string::npos) << f.renderer_info;
  expectSameStreams(ref, fast);
  expectSameStreams(ref, ahead1);
}

// 3-D meshes with the depth test (room: fisheye, the pinhole is 1.8x its footprint).
TEST(Pipeline, RoomFootprintMaskGivesTheReferenceEventsAndFrames) {
  SceneConfig scene = loadScene(scenePath("room"));
  scene.tracks.num_landmarks = 10;
  scene.frames.rate_hz = 100;  // more frames in the short run
  CollectSink ref, fast;
  runVariant(scene, 50'000'000, 0, false, &ref);
  runVariant(scene, 50'000'000, 4, true, &fast);
  ASSERT_GT(ref.frames.size(), 3u);
  expectSameStreams(ref, fast);
}

// With sampling.max_log_change > 0 the next sample time needs the last event pass: one thread.
TEST(Pipeline, RenderAheadIsNotUsedWhenSamplingNeedsTheEventPass) {
  SceneConfig scene = loadScene(scenePath("shapes"));
  scene.sampling.max_log_change = 0.5;
  CollectSink a, b;
  const SimulationOutput r = runVariant(scene, 50'000'000, 4, true, &a);
  runVariant(scene, 50'000'000, 0, true, &b);
  EXPECT_FALSE(r.timings.render_ahead);
  expectSameStreams(a, b);
}

TEST(Pipeline, RenderAheadRejectsANegativeDepth) {
  Simulator sim(loadScene(scenePath("shapes")));
  SimulationOptions opt;
  opt.duration_ns = 10'000'000;
  opt.render_ahead = -1;
  try {
    sim.run(opt);
    FAIL() << "a negative render_ahead was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("render_ahead"), std::string::npos) << e.what();
  }
}

// A sink that throws stops the run (the render thread is joined, the error reaches the caller).
TEST(Pipeline, RenderAheadPassesASinkErrorToTheCaller) {
  class ThrowingSink final : public SimulationSink {
   public:
    void onEvents(const std::vector<Event>&) override { throw std::runtime_error("disk full"); }
  } sink;
  Simulator sim(loadScene(scenePath("shapes")));
  SimulationOptions opt;
  opt.duration_ns = 300'000'000;
  EXPECT_THROW(sim.run(opt, &sink), std::runtime_error);
}

#ifdef GPEIO_CLI
std::string readAll(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

int simulate(const std::string& args) {
  const std::string cmd = std::string(GPEIO_CLI) + " simulate " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(SimulateTool, SameSeedGivesByteIdenticalFolders) {
  const std::string dir = gpeio::test::makeTempDir("simulate_tool");
  const std::string base = "--scene " + scenePath("shapes") + " --duration 0.25 ";
  ASSERT_EQ(simulate(base + "--seed 5 --out " + dir + "/a"), 0);
  ASSERT_EQ(simulate(base + "--seed 5 --out " + dir + "/b"), 0);
  ASSERT_EQ(simulate(base + "--seed 6 --out " + dir + "/c"), 0);
  EXPECT_FALSE(fs::exists(dir + "/a.partial"));
  const char* files[] = {"events.txt", "imu.txt", "groundtruth.txt", "groundtruth_full.txt",
                         "images.txt", "calib.txt", "camera.yaml", "imu.yaml", "landmarks.txt",
                         "tracks_ideal.txt", "scene_effective.yaml", "images/frame_00000000.png"};
  for (const char* f : files) {
    ASSERT_TRUE(fs::exists(fs::path(dir) / "a" / f)) << f;
    EXPECT_EQ(readAll(fs::path(dir) / "a" / f), readAll(fs::path(dir) / "b" / f)) << f;
  }
  EXPECT_GT(fs::file_size(fs::path(dir) / "a" / "events.txt"), 10000u);
  EXPECT_NE(readAll(fs::path(dir) / "a" / "events.txt"), readAll(fs::path(dir) / "c" / "events.txt"));
  EXPECT_NE(readAll(fs::path(dir) / "a" / "imu.txt"), readAll(fs::path(dir) / "c" / "imu.txt"));
  // Never overwrites without --force; with --force it replaces the folder.
  const std::string before = readAll(fs::path(dir) / "a" / "imu.txt");
  EXPECT_EQ(simulate(base + "--seed 6 --out " + dir + "/a"), 2);
  EXPECT_EQ(readAll(fs::path(dir) / "a" / "imu.txt"), before);
  EXPECT_EQ(simulate(base + "--seed 6 --no-render --force --out " + dir + "/a"), 0);
  EXPECT_EQ(readAll(fs::path(dir) / "a" / "imu.txt"), readAll(fs::path(dir) / "c" / "imu.txt"));
  EXPECT_EQ(fs::file_size(fs::path(dir) / "a" / "events.txt"), 0u);  // --no-render: no events
  // A bad scene is an error with a non-zero exit code and no output folder.
  EXPECT_NE(simulate("--scene " + dir + "/missing.yaml --out " + dir + "/d"), 0);
  EXPECT_FALSE(fs::exists(dir + "/d"));
}
#endif

}  // namespace
}  // namespace gpeio::sim

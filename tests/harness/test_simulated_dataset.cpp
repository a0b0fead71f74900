// gpeio::harness simulated datasets: the events and frames read in memory are those the text
// folder of `gpeio simulate` holds, also through a tiny event queue; the folder gets no
// events.txt or images; the events are read once; a bad override names its key.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/harness/simulated_dataset.h"
#include "gpeio/sim/simulator.h"
#include "test_support.h"

namespace gpeio::harness {
namespace {

namespace fs = std::filesystem;

struct Collect final : sim::SimulationSink {
  std::vector<Event> events;
  std::vector<sim::ApsFrame> frames;
  void onEvents(const std::vector<Event>& ev) override { events.insert(events.end(), ev.begin(), ev.end()); }
  void onFrame(const sim::ApsFrame& f) override { frames.push_back(f); }
};

SimulatedDatasetConfig shapes(double duration_s) {
  SimulatedDatasetConfig c;
  c.scene_path = test::sourceDir() + "/scenes/shapes.yaml";
  c.duration_s = duration_s;
  c.seed = 3;
  return c;
}

/// The simulator's own output for the same scene, seed and duration.
Collect reference(const SimulatedDatasetConfig& c) {
  sim::SceneConfig scene = sim::loadScene(c.scene_path);
  sim::applySeed(&scene, static_cast<std::uint64_t>(c.seed));
  sim::SimulationOptions o;
  o.duration_ns = fromSeconds(c.duration_s);
  Collect sink;
  sim::Simulator(scene).run(o, &sink);
  return sink;
}

std::vector<Event> readAll(const io::DatasetSource& src, std::size_t batch) {
  io::EventStreamOptions eo;
  eo.batch_size = batch;
  auto stream = src.openEvents(eo);
  std::vector<Event> all, b;
  while (stream->next(b)) {
    EXPECT_LE(b.size(), batch);
    all.insert(all.end(), b.begin(), b.end());
  }
  return all;
}

void expectSameEvents(const std::vector<Event>& a, const std::vector<Event>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].t_ns, b[k].t_ns) << "event " << k;
    ASSERT_EQ(a[k].x, b[k].x) << "event " << k;
    ASSERT_EQ(a[k].y, b[k].y) << "event " << k;
    ASSERT_EQ(a[k].polarity, b[k].polarity) << "event " << k;
  }
}

TEST(SimulatedDataset, StreamsTheSimulatorsEventsAndFramesAsTheTextFolderHoldsThem) {
  const SimulatedDatasetConfig c = shapes(0.4);
  const Collect want = reference(c);
  ASSERT_GT(want.events.size(), 1000u);
  ASSERT_GE(want.frames.size(), 2u);
  const fs::path dir = fs::path(test::makeTempDir("simds")) / "dataset";
  const auto src = simulateDataset(c, dir.string());
  EXPECT_TRUE(fs::exists(dir / "imu.txt"));
  EXPECT_TRUE(fs::exists(dir / "groundtruth_full.txt"));
  EXPECT_FALSE(fs::exists(dir / "events.txt")) << "events stay in memory";
  EXPECT_FALSE(fs::exists(dir / "images")) << "frames stay in memory";
  EXPECT_TRUE(src->has(io::DatasetStream::Events));
  const std::vector<io::FrameRef> frames = src->frames();
  ASSERT_EQ(frames.size(), want.frames.size());
  // frames as a PNG file gives them: 8-bit, then scaled by 1/255
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].t_ns, want.frames[k].t_ns);
    const ImageF img = src->loadFrame(frames[k]);
    const std::vector<std::uint8_t> px = sim::quantizeTo8Bit(want.frames[k].image);
    ASSERT_EQ(img.data.size(), px.size());
    for (std::size_t i = 0; i < px.size(); i += 97)
      ASSERT_FLOAT_EQ(img.data[i], float(px[i] * (1.0 / 255.0))) << "frame " << k << " pixel " << i;
  }
  expectSameEvents(readAll(*src, 10000), want.events);
  EXPECT_THROW(src->openEvents({}), std::logic_error) << "the live events can be read once";
  EXPECT_GT(src->imu().size(), 100u);
  EXPECT_TRUE(src->calibration().has_camera);
}

TEST(SimulatedDataset, DeliversEveryEventThroughATinyQueue) {
  SimulatedDatasetConfig c = shapes(0.3);
  c.max_queued_events = 7;  // the simulator waits for the reader after every few events
  const Collect want = reference(c);
  const fs::path dir = fs::path(test::makeTempDir("simds_tiny")) / "dataset";
  const auto src = simulateDataset(c, dir.string());
  expectSameEvents(readAll(*src, 1000), want.events);
}

TEST(SimulatedDataset, StopsTheSimulatorWhenTheSourceIsDroppedUnread) {
  const fs::path dir = fs::path(test::makeTempDir("simds_drop")) / "dataset";
  SimulatedDatasetConfig c = shapes(5);
  c.max_queued_events = 100;
  auto src = simulateDataset(c, dir.string());
  io::EventStreamOptions eo;
  eo.batch_size = 10;
  std::vector<Event> b;
  ASSERT_TRUE(src->openEvents(eo)->next(b));
  src.reset();  // joins the simulator thread (which waits on the full queue) without hanging
  SUCCEED();
}

TEST(SimulatedDataset, RefusesABadOverrideAndAnExistingFolderByName) {
  SimulatedDatasetConfig c = shapes(0.2);
  c.sets = {"events.C_poss=0.2"};
  const fs::path dir = fs::path(test::makeTempDir("simds_bad")) / "dataset";
  try {
    simulateDataset(c, dir.string());
    FAIL() << "an unknown scene key was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("events.C_poss"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir));
  fs::create_directories(dir);
  c.sets.clear();
  EXPECT_THROW(simulateDataset(c, dir.string()), std::runtime_error);
}

}  // namespace
}  // namespace gpeio::harness

// Recording faults (gpeio/sim/faults.h): each fault does what it says inside its window and
// changes nothing outside it, compared with the fault-free output of the same scene and seed;
// the scene loader validates the faults: list by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "gpeio/sim/simulator.h"
#include "test_support.h"

namespace gpeio::sim {
namespace {

constexpr Timestamp kMs = 1'000'000;

const char* kScene = R"(camera:
  width: 64
  height: 48
  intrinsics: [50, 50, 31.5, 23.5]
meshes:
  - mesh: MESH
    texture: procedural:checker:1
    pose: {position: [0, 0, 1.5]}
    scale: 2
trajectory:
  type: shake
  duration_s: 1
tracks:
  num_landmarks: 20
)";

std::string writeScene(const std::string& tag, const std::string& extra) {
  const std::string dir = gpeio::test::makeTempDir(tag);
  std::string s = kScene;
  s.replace(s.find("MESH"), 4, gpeio::test::sourceDir() + "/scenes/assets/plane.obj");
  const std::string path = dir + "/scene.yaml";
  std::ofstream(path) << s << extra;
  return path;
}

class CollectSink final : public SimulationSink {
 public:
  void onEvents(const std::vector<Event>& e) override { events.insert(events.end(), e.begin(), e.end()); }
  void onFrame(const ApsFrame& f) override { frames.push_back(f); }
  std::vector<Event> events;
  std::vector<ApsFrame> frames;
};

struct Recording {
  SimulationOutput out;
  std::vector<Event> events;
  std::vector<ApsFrame> frames;
};

/// The short scene with the given faults: list (YAML), rendered or not.
Recording record(const std::string& faults_yaml, bool render) {
  const SceneConfig scene =
      loadScene(writeScene("faults", faults_yaml.empty() ? "" : "faults:\n" + faults_yaml));
  Simulator sim(scene);
  SimulationOptions opt;
  opt.render = render;
  CollectSink sink;
  Recording r;
  r.out = sim.run(opt, &sink);
  r.events = std::move(sink.events);
  r.frames = std::move(sink.frames);
  return r;
}

const Recording& cleanRendered() {
  static const Recording r = record("", true);
  return r;
}
const Recording& cleanImu() {
  static const Recording r = record("", false);
  return r;
}

bool sameSample(const ImuSample& a, const ImuSample& b) {
  return a.t_ns == b.t_ns && a.accel == b.accel && a.gyro == b.gyro;
}
bool sameEvent(const Event& a, const Event& b) {
  return a.t_ns == b.t_ns && a.x == b.x && a.y == b.y && a.polarity == b.polarity;
}

template <class T, class Pred>
std::vector<T> keep(const std::vector<T>& v, Pred p) {
  std::vector<T> out;
  for (const T& x : v)
    if (p(x)) out.push_back(x);
  return out;
}

template <class T>
bool outside(const T& s, Timestamp a, Timestamp b) {
  return s.t_ns < a || s.t_ns >= b;
}

/// The samples of a and b outside [from, to) (true clock for a, recorded for b) are identical.
void expectImuSameOutside(const std::vector<ImuSample>& clean, const std::vector<ImuSample>& got,
                          Timestamp from, Timestamp to) {
  const auto c = keep(clean, [&](const ImuSample& s) { return outside(s, from, to); });
  const auto g = keep(got, [&](const ImuSample& s) { return outside(s, from, to); });
  ASSERT_EQ(c.size(), g.size());
  for (size_t i = 0; i < c.size(); ++i) ASSERT_TRUE(sameSample(c[i], g[i])) << "sample " << i;
}

TEST(ImuFaults, DropoutRemovesEverySampleOfItsWindowAndNothingElse) {
  const Recording& clean = cleanImu();
  const Recording r = record("  - {type: imu_dropout, start_s: 0.3, duration_s: 0.2}\n", false);
  for (const ImuSample& s : r.out.imu) EXPECT_TRUE(outside(s, 300 * kMs, 500 * kMs)) << s.t_ns;
  EXPECT_EQ(clean.out.imu.size() - r.out.imu.size(), 200u);  // 1 kHz x 0.2 s
  expectImuSameOutside(clean.out.imu, r.out.imu, 300 * kMs, 500 * kMs);
}

TEST(ImuFaults, DuplicateWritesSamplesTwiceWithTheSameStampInsideTheWindowOnly) {
  const Recording& clean = cleanImu();
  const Recording r = record(
      "  - {type: imu_duplicate, start_s: 0.3, duration_s: 0.1, probability: 0.5}\n", false);
  size_t dups = 0;
  for (size_t i = 1; i < r.out.imu.size(); ++i) {
    if (r.out.imu[i].t_ns != r.out.imu[i - 1].t_ns) continue;
    ++dups;
    EXPECT_TRUE(sameSample(r.out.imu[i], r.out.imu[i - 1]));
    EXPECT_FALSE(outside(r.out.imu[i], 300 * kMs, 400 * kMs)) << r.out.imu[i].t_ns;
  }
  EXPECT_EQ(r.out.imu.size(), clean.out.imu.size() + dups);
  EXPECT_GT(dups, 30u);  // about half of 100 samples
  EXPECT_LT(dups, 70u);
  // Removing the repeats gives the fault-free stream.
  std::vector<ImuSample> undup;
  for (const ImuSample& s : r.out.imu)
    if (undup.empty() || undup.back().t_ns != s.t_ns) undup.push_back(s);
  expectImuSameOutside(clean.out.imu, undup, 0, 0);
}

TEST(ImuFaults, OutOfOrderSwapsNeighbourPairsInsideTheWindowOnly) {
  const Recording& clean = cleanImu();
  const Recording r = record("  - {type: imu_out_of_order, start_s: 0.3, duration_s: 0.1}\n", false);
  ASSERT_EQ(r.out.imu.size(), clean.out.imu.size());
  size_t swaps = 0;
  for (size_t i = 1; i < r.out.imu.size(); ++i) {
    if (r.out.imu[i].t_ns >= r.out.imu[i - 1].t_ns) continue;
    ++swaps;
    EXPECT_FALSE(outside(r.out.imu[i], 300 * kMs, 400 * kMs));
    EXPECT_TRUE(sameSample(r.out.imu[i], clean.out.imu[i - 1]));
    EXPECT_TRUE(sameSample(r.out.imu[i - 1], clean.out.imu[i]));
  }
  EXPECT_EQ(swaps, 50u);  // probability 1: all 50 pairs of the 100 samples
  expectImuSameOutside(clean.out.imu, r.out.imu, 300 * kMs, 400 * kMs);
}

TEST(ImuFaults, NanImuWritesNanSamplesInsideTheWindowOnly) {
  const Recording& clean = cleanImu();
  const Recording r = record("  - {type: nan_imu, start_s: 0.3, duration_s: 0.01}\n", false);
  ASSERT_EQ(r.out.imu.size(), clean.out.imu.size());
  size_t nans = 0;
  for (size_t i = 0; i < r.out.imu.size(); ++i) {
    const bool nan = !r.out.imu[i].accel.allFinite() || !r.out.imu[i].gyro.allFinite();
    nans += nan;
    EXPECT_EQ(nan, !outside(r.out.imu[i], 300 * kMs, 310 * kMs)) << i;
    EXPECT_EQ(r.out.imu[i].t_ns, clean.out.imu[i].t_ns);
  }
  EXPECT_EQ(nans, 10u);
  expectImuSameOutside(clean.out.imu, r.out.imu, 300 * kMs, 310 * kMs);
}

TEST(ImuFaults, TheSameSeedGivesTheSameFaultsAndAnAppendedFaultDoesNotChangeThem) {
  const std::string dup = "  - {type: imu_duplicate, start_s: 0.3, duration_s: 0.1, probability: 0.5}\n";
  const Recording a = record(dup, false);
  const Recording b = record(dup + "  - {type: nan_imu, start_s: 0.7, duration_s: 0.01}\n", false);
  const auto before = [](const ImuSample& s) { return s.t_ns < 600 * kMs; };
  const auto ka = keep(a.out.imu, before), kb = keep(b.out.imu, before);
  ASSERT_EQ(ka.size(), kb.size());
  for (size_t i = 0; i < ka.size(); ++i) ASSERT_TRUE(sameSample(ka[i], kb[i]));
}

TEST(RecordedFaults, GroundTruthKeepsTrueTimeUnderEveryFault) {
  const Recording& clean = cleanImu();
  const Recording r = record(
      "  - {type: imu_dropout, start_s: 0.2, duration_s: 0.1}\n"
      "  - {type: time_jump, start_s: 0.5, jump_s: 2}\n"
      "  - {type: blackout, start_s: 0.6, duration_s: 0.2}\n",
      false);
  ASSERT_EQ(r.out.groundtruth.size(), clean.out.groundtruth.size());
  for (size_t i = 0; i < r.out.groundtruth.size(); ++i) {
    EXPECT_EQ(r.out.groundtruth[i].t_ns, clean.out.groundtruth[i].t_ns);
    EXPECT_EQ(r.out.groundtruth[i].T_w_b.translation(), clean.out.groundtruth[i].T_w_b.translation());
  }
  EXPECT_EQ(r.out.imu_biases.size(), clean.out.imu_biases.size());
}

TEST(RecordedFaults, TimeJumpMovesEveryStreamsStampsFromItsStartOn) {
  const Recording& clean = cleanRendered();
  const Recording r = record("  - {type: time_jump, start_s: 0.4, jump_s: 0.5}\n", true);
  const Timestamp T = 400 * kMs, D = 500 * kMs;
  const auto shifted = [&](Timestamp t) { return t >= T ? t + D : t; };
  ASSERT_EQ(r.out.imu.size(), clean.out.imu.size());
  for (size_t i = 0; i < r.out.imu.size(); ++i) {
    ASSERT_EQ(r.out.imu[i].t_ns, shifted(clean.out.imu[i].t_ns));
    ASSERT_EQ(r.out.imu[i].accel, clean.out.imu[i].accel);
  }
  ASSERT_EQ(r.out.tracks.size(), clean.out.tracks.size());
  for (size_t i = 0; i < r.out.tracks.size(); ++i)
    ASSERT_EQ(r.out.tracks[i].t_ns, shifted(clean.out.tracks[i].t_ns));
  ASSERT_EQ(r.events.size(), clean.events.size());
  ASSERT_GT(r.events.size(), 1000u);
  for (size_t i = 0; i < r.events.size(); ++i) {
    Event e = clean.events[i];
    e.t_ns = shifted(e.t_ns);
    ASSERT_TRUE(sameEvent(r.events[i], e)) << i;
  }
  ASSERT_EQ(r.frames.size(), clean.frames.size());
  for (size_t i = 0; i < r.frames.size(); ++i) {
    EXPECT_EQ(r.frames[i].t_ns, shifted(clean.frames[i].t_ns));
    EXPECT_EQ(r.frames[i].image.data, clean.frames[i].image.data);
  }
  // The jump is reported on both clocks.
  SceneConfig s;
  s.faults = {FaultConfig{}};
  s.faults[0].type = FaultType::TimeJump;
  s.faults[0].start_ns = T;
  s.faults[0].jump_ns = D;
  EXPECT_EQ(recordedTime(s.faults, T - 1), T - 1);
  EXPECT_EQ(recordedTime(s.faults, T), T + D);
  EXPECT_NE(faultsTable(s.faults).find("time_jump 0.4 0.4 0.9 jump_s=0.5"), std::string::npos)
      << faultsTable(s.faults);
}

TEST(RecordedFaults, EventBurstAddsEventsAtItsRateInsideTheWindowOnly) {
  const Recording& clean = cleanRendered();
  const Recording r =
      record("  - {type: event_burst, start_s: 0.3, duration_s: 0.2, rate_hz: 200000}\n", true);
  for (size_t i = 1; i < r.events.size(); ++i) ASSERT_LE(r.events[i - 1].t_ns, r.events[i].t_ns);
  const auto out = [](const Event& e) { return outside(e, 300 * kMs, 500 * kMs); };
  const auto c = keep(clean.events, out), g = keep(r.events, out);
  ASSERT_EQ(c.size(), g.size());
  for (size_t i = 0; i < c.size(); ++i) ASSERT_TRUE(sameEvent(c[i], g[i])) << i;
  // 200 k/s over 0.2 s: 40000 extra events, Poisson (sd 200).
  const double extra = double(r.events.size()) - double(clean.events.size());
  EXPECT_NEAR(extra, 40000, 1000);
  size_t on = 0;
  for (const Event& e : r.events) {
    ASSERT_LT(e.x, 64);
    ASSERT_LT(e.y, 48);
    on += e.polarity > 0;
  }
  EXPECT_GT(on, 0u);
  ASSERT_EQ(r.frames.size(), clean.frames.size());
  EXPECT_EQ(r.out.imu.size(), clean.out.imu.size());
}

TEST(RecordedFaults, BlackoutRemovesEventsAndTracksAndBlacksFramesInsideTheWindowOnly) {
  const Recording& clean = cleanRendered();
  const Recording r = record("  - {type: blackout, start_s: 0.3, duration_s: 0.3}\n", true);
  const Timestamp a = 300 * kMs, b = 600 * kMs;
  const auto out = [&](const auto& s) { return outside(s, a, b); };
  const auto c = keep(clean.events, [&](const Event& e) { return out(e); });
  ASSERT_EQ(c.size(), r.events.size());
  for (size_t i = 0; i < c.size(); ++i) ASSERT_TRUE(sameEvent(c[i], r.events[i]));
  ASSERT_LT(r.events.size(), clean.events.size());
  const auto ct = keep(clean.out.tracks, [&](const FeatureObservation& o) { return out(o); });
  ASSERT_EQ(ct.size(), r.out.tracks.size());
  ASSERT_LT(ct.size(), clean.out.tracks.size());
  ASSERT_EQ(r.frames.size(), clean.frames.size());
  int black = 0;
  for (size_t i = 0; i < r.frames.size(); ++i) {
    if (out(r.frames[i])) {
      EXPECT_EQ(r.frames[i].image.data, clean.frames[i].image.data) << i;
    } else {
      ++black;
      EXPECT_EQ(*std::max_element(r.frames[i].image.data.begin(), r.frames[i].image.data.end()), 0.f);
    }
  }
  EXPECT_EQ(black, 6);  // 20 Hz frames at 0.30, 0.35, ..., 0.55 s
  EXPECT_EQ(r.out.imu.size(), clean.out.imu.size());
}

TEST(RecordedFaults, FrozenFramesRepeatTheLastImageBeforeTheWindowOnlyInsideIt) {
  const Recording& clean = cleanRendered();
  const Recording r = record("  - {type: frozen_frames, start_s: 0.3, duration_s: 0.3}\n", true);
  ASSERT_EQ(r.frames.size(), clean.frames.size());
  const size_t first = 6;  // the frame at 0.3 s; the one before it is at 0.25 s
  ASSERT_EQ(clean.frames[first].t_ns, 300 * kMs);
  ASSERT_NE(clean.frames[first].image.data, clean.frames[first - 1].image.data);
  for (size_t i = 0; i < r.frames.size(); ++i) {
    EXPECT_EQ(r.frames[i].t_ns, clean.frames[i].t_ns);
    const bool frozen = !outside(r.frames[i], 300 * kMs, 600 * kMs);
    EXPECT_EQ(r.frames[i].image.data,
              frozen ? clean.frames[first - 1].image.data : clean.frames[i].image.data)
        << i;
  }
  ASSERT_EQ(r.events.size(), clean.events.size());
  for (size_t i = 0; i < r.events.size(); ++i) ASSERT_TRUE(sameEvent(r.events[i], clean.events[i]));
}

void expectSceneError(const std::string& faults_yaml, const std::vector<std::string>& parts) {
  try {
    loadScene(writeScene("faults_err", "faults:\n" + faults_yaml));
    FAIL() << "expected an error for " << faults_yaml;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg;
  }
}

TEST(FaultsKey, RejectsBadFaultsByName) {
  expectSceneError("  - {type: imu_droput, start_s: 1, duration_s: 0.1}\n",
                   {"scene.yaml:", "key 'faults[0].type'", "imu_droput", "imu_dropout"});
  expectSceneError("  - {type: imu_dropout, start_s: 0.1, duration_s: 3}\n",
                   {"key 'faults[0].duration_s'", "out of range"});
  expectSceneError("  - {type: imu_dropout, start_s: 0.1, duration_s: 0.01}\n",
                   {"key 'faults[0].duration_s'", "out of range"});
  expectSceneError("  - {type: imu_dropout, duration_s: 0.1}\n", {"key 'faults[0].start_s'", "missing"});
  expectSceneError("  - {type: time_jump, start_s: 0.5, jump_s: 1, duration_s: 1}\n",
                   {"key 'faults[0].duration_s'", "unknown key"});
  expectSceneError("  - {type: time_jump, start_s: 0.5, jump_s: -1}\n", {"key 'faults[0].jump_s'"});
  expectSceneError("  - {type: event_burst, start_s: 0.5, duration_s: 0.1}\n",
                   {"key 'faults[0].rate_hz'", "missing"});
  expectSceneError("  - {type: blackout, start_s: 0.5, duration_s: 0.1, probability: 0.5}\n",
                   {"key 'faults[0].probability'", "unknown key"});
  expectSceneError("  - {type: nan_imu, start_s: 0.5, duration_s: 0.1, probability: 2}\n",
                   {"key 'faults[0].probability'", "out of range"});
  expectSceneError("  {type: nan_imu}\n", {"key 'faults'", "list"});
}

TEST(FaultsKey, RejectsAWindowOutsideTheSimulatedTime) {
  const SceneConfig scene = loadScene(
      writeScene("faults_range", "faults:\n  - {type: blackout, start_s: 0.8, duration_s: 0.5}\n"));
  Simulator sim(scene);
  SimulationOptions opt;
  opt.render = false;
  try {
    sim.run(opt);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("faults[0]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("blackout"), std::string::npos) << msg;
    EXPECT_NE(msg.find("1.3"), std::string::npos) << msg;
  }
}

TEST(FaultsKey, EffectiveSceneLoadsBackWithTheSameFaultsAndSeeds) {
  const std::string path = writeScene(
      "faults_dump",
      "faults:\n"
      "  - {type: imu_duplicate, start_s: 0.3, duration_s: 0.1, probability: 0.25}\n"
      "  - {type: time_jump, start_s: 0.5, jump_s: 0.125}\n"
      "  - {type: event_burst, start_s: 0.1, duration_s: 0.5, rate_hz: 6000000}\n");
  const SceneConfig a = loadScene(path);
  ASSERT_EQ(a.faults.size(), 3u);
  EXPECT_NE(a.faults[0].seed, a.faults[2].seed);
  const std::string dumped = path + ".effective.yaml";
  std::ofstream(dumped) << sceneToYaml(a);
  const SceneConfig b = loadScene(dumped);
  EXPECT_EQ(sceneToYaml(b), sceneToYaml(a));
  ASSERT_EQ(b.faults.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(b.faults[i].type, a.faults[i].type);
    EXPECT_EQ(b.faults[i].start_ns, a.faults[i].start_ns);
    EXPECT_EQ(b.faults[i].duration_ns, a.faults[i].duration_ns);
    EXPECT_EQ(b.faults[i].probability, a.faults[i].probability);
    EXPECT_EQ(b.faults[i].jump_ns, a.faults[i].jump_ns);
    EXPECT_EQ(b.faults[i].rate_hz, a.faults[i].rate_hz);
    EXPECT_EQ(b.faults[i].seed, a.faults[i].seed);
  }
}

}  // namespace
}  // namespace gpeio::sim

// The live pipeline (gpeio::pipeline) on a short simulated dataset, from the ideal tracks
// and from the events through the front-end thread: estimates come at the knot cadence, in
// order and finite; the event run does not depend on the tracker's thread count; a stop
// flag ends a run within an update and a batch; front-end and input errors are reported by
// name.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>

#include "gpeio/pipeline/pipeline.h"
#include "pipeline_fixture.h"
#include "test_support.h"

namespace gpeio::pipeline {
namespace {

struct PipelineOutput {
  std::vector<backend::Estimate> estimates;
  PipelineResult result;
  Timestamp knot_dt_ns = 0;
};

PipelineOutput runOn(const RunDataset& data, const std::string& method, PipelineOptions o,
                     const std::atomic<bool>* stop = nullptr, const ProgressFn& progress = {}) {
  PipelineOutput r;
  const backend::BackendConfig cfg = backendConfigFor(data, method);
  r.knot_dt_ns = cfg.knot_dt_ns;
  backend::Estimator est(cfg);
  r.result = runPipeline(
      data, est, o, stop,
      [&](std::vector<backend::Estimate>&& e) {
        r.estimates.insert(r.estimates.end(), e.begin(), e.end());
      },
      progress);
  return r;
}

bool finite(const backend::Estimate& e) {
  const NavState& s = e.state;
  return s.T_w_b.translation().allFinite() && s.T_w_b.so3().quat().coeffs().allFinite() &&
         s.v_w.allFinite() && s.b_a.allFinite() && s.b_g.allFinite() &&
         (!e.has_covariance || e.pose_cov.allFinite());
}

// One estimate per grid knot, in time order, finite, over most of the data.
void expectKnotCadence(const PipelineOutput& r, const RunDataset& data, const std::string& what) {
  ASSERT_GT(r.estimates.size(), 30u) << what;
  for (std::size_t i = 0; i < r.estimates.size(); ++i) {
    EXPECT_TRUE(finite(r.estimates[i])) << what << ": estimate " << i;
    if (i > 0) {
      ASSERT_EQ(r.estimates[i].state.t_ns - r.estimates[i - 1].state.t_ns, r.knot_dt_ns)
          << what << ": estimate " << i;
    }
  }
  const Timestamp covered = r.estimates.back().state.t_ns - r.estimates.front().state.t_ns;
  EXPECT_GT(covered, (data.imu.back().t_ns - data.imu.front().t_ns) * 8 / 10) << what;
}

// IMU samples up to t_until at which the drive loop updates.
std::size_t cadenceSamples(const std::vector<ImuSample>& imu,
                           Timestamp t_until = std::numeric_limits<Timestamp>::max()) {
  std::size_t n = 0;
  for (const ImuSample& s : imu) n += s.t_ns <= t_until && s.t_ns % 10'000'000 < 1'000'000;
  return n;
}

class PipelineRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::simulatedBoxes();
    ASSERT_FALSE(dir_.empty());
    data_ = loadRunDataset(dir_);
  }
  std::string dir_;
  RunDataset data_;
};

TEST_F(PipelineRun, FromIdealTracksEstimatesComeAtTheKnotCadenceInOrderAndFinite) {
  for (const std::string method : {"gp-imu", "ct-imu"}) {
    PipelineOptions o;
    o.tracks_file = dir_ + "/tracks_ideal.txt";
    const PipelineOutput r = runOn(data_, method, o);
    EXPECT_FALSE(r.result.used_frontend);
    EXPECT_FALSE(r.result.drive.interrupted);
    EXPECT_EQ(r.result.drive.updates, cadenceSamples(data_.imu)) << method;  // every 10 ms
    EXPECT_GT(r.result.drive.observations, 5000u) << method;
    expectKnotCadence(r, data_, method);
  }
}

TEST_F(PipelineRun, FromEventsEstimatesComeAtTheKnotCadenceInOrderAndFinite) {
  const PipelineOutput r = runOn(data_, "gp-imu", PipelineOptions{});
  EXPECT_TRUE(r.result.used_frontend);
  EXPECT_FALSE(r.result.drive.interrupted);
  EXPECT_EQ(r.result.drive.updates, cadenceSamples(data_.imu));
  EXPECT_GT(r.result.frontend.events, 300000u);
  EXPECT_GT(r.result.frontend.frames, 10u);
  EXPECT_GT(r.result.drive.observations, 1000u);
  // The back-end takes the front-end's observations up to the last IMU sample, no others.
  EXPECT_LE(r.result.drive.observations, r.result.frontend.observations);
  expectKnotCadence(r, data_, "events");
}

TEST_F(PipelineRun, EventRunIsIdenticalForAnyTrackerThreadCountAndQueueBound) {
  // The back-end waits for the front-end's time bound, so thread timing cannot change what
  // it is fed: two tracker threads and a queue of one batch give the same estimates.
  PipelineOptions o;
  o.t_stop_ns = data_.imu.front().t_ns + fromSeconds(2.0);
  const PipelineOutput a = runOn(data_, "gp-imu", o);
  o.frontend.tracker.num_threads = 2;
  o.queue_bound = 1;
  const PipelineOutput b = runOn(data_, "gp-imu", o);
  ASSERT_GT(a.estimates.size(), 10u);
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  EXPECT_EQ(a.result.drive.observations, b.result.drive.observations);
  for (std::size_t i = 0; i < a.estimates.size(); ++i) {
    EXPECT_EQ(a.estimates[i].state.t_ns, b.estimates[i].state.t_ns);
    EXPECT_EQ(a.estimates[i].state.T_w_b.translation(), b.estimates[i].state.T_w_b.translation());
    EXPECT_EQ(a.estimates[i].state.v_w, b.estimates[i].state.v_w);
    EXPECT_EQ(a.estimates[i].pose_cov, b.estimates[i].pose_cov);
  }
}

void expectSameEstimates(const PipelineOutput& a, const PipelineOutput& b, const std::string& what) {
  ASSERT_GT(a.estimates.size(), 10u) << what;
  ASSERT_EQ(a.estimates.size(), b.estimates.size()) << what;
  EXPECT_EQ(a.result.frontend.observations, b.result.frontend.observations) << what;
  EXPECT_EQ(a.result.drive.observations, b.result.drive.observations) << what;
  for (std::size_t i = 0; i < a.estimates.size(); ++i) {
    ASSERT_EQ(a.estimates[i].state.t_ns, b.estimates[i].state.t_ns) << what << ": estimate " << i;
    ASSERT_EQ(a.estimates[i].state.T_w_b.translation(), b.estimates[i].state.T_w_b.translation())
        << what << ": estimate " << i;
    ASSERT_EQ(a.estimates[i].pose_cov, b.estimates[i].pose_cov) << what << ": estimate " << i;
  }
}

TEST_F(PipelineRun, EventRunIsIdenticalForAnyReaderBatchSize) {
  // The feature manager runs at fixed positions of the event stream and at the frames, not
  // where the reader's batches end: batches of 10000, 65536, 3001 and 97 events give the same
  // observations and estimates, with and without events decimated by the backlog budget.
  PipelineOptions o;
  o.t_stop_ns = data_.imu.front().t_ns + fromSeconds(2.0);
  for (const double rate_hz : {0.0, 6e4}) {
    o.backlog.rate_hz = rate_hz;
    o.backlog.max_lag_s = 0.05;
    o.event_batch = 10000;
    const PipelineOutput a = runOn(data_, "gp-imu", o);
    if (rate_hz > 0) {
      EXPECT_GT(a.result.frontend.backlog.events_decimated, 0u);
    }
    for (const std::size_t batch : {65536, 3001, 97}) {
      o.event_batch = batch;
      expectSameEstimates(a, runOn(data_, "gp-imu", o),
                          "batch " + std::to_string(batch) + ", budget " + std::to_string(rate_hz));
    }
  }
}

/// Extra noise events: rate_hz over [t0_ns, t0_ns + duration_ns), uniform pixels (fixed seed).
struct EventBurst {
  Timestamp t0_ns = 0, duration_ns = 0;
  double rate_hz = 0;
  std::vector<Event> events(int width, int height) const {
    std::vector<Event> out;
    std::mt19937_64 rng(7);
    const auto n = static_cast<std::size_t>(rate_hz * toSeconds(duration_ns));
    for (std::size_t i = 0; i < n; ++i)
      out.push_back(Event{t0_ns + static_cast<Timestamp>(double(i) / rate_hz * 1e9),
                          static_cast<std::uint16_t>(rng() % width), static_cast<std::uint16_t>(rng() % height),
                          static_cast<std::int8_t>(rng() % 2 ? 1 : -1)});
    return out;
  }
};

// The simulated recording with one defect: its events fail after some batches, it has no
// frames, or an event burst is merged into its events (a source plugging in beside the ECD
// one; the rest is forwarded to it). Counts the events its streams returned.
class AlteredSource final : public io::DatasetSource {
 public:
  AlteredSource(std::shared_ptr<const io::DatasetSource> inner, int fail_after_batches,
                bool hide_frames, const EventBurst& burst = {})
      : inner_(std::move(inner)), fail_after_(fail_after_batches), hide_frames_(hide_frames),
        burst_(burst) {}
  std::string format() const override { return "test source"; }
  const std::string& path() const override { return inner_->path(); }
  bool has(io::DatasetStream s) const override {
    return !(hide_frames_ && s == io::DatasetStream::Frames) && inner_->has(s);
  }
  std::string where(io::DatasetStream s) const override { return inner_->where(s); }
  std::unique_ptr<io::EventStream> openEvents(const io::EventStreamOptions& o) const override {
    struct Failing final : io::EventStream {
      std::unique_ptr<io::EventStream> in;
      int left = -1;
      std::atomic<std::uint64_t>* pulled = nullptr;
      std::vector<Event> burst;
      std::size_t burst_next = 0;
      bool next(std::vector<Event>& b) override {
        if (left-- == 0) throw std::runtime_error("test recording: events broken here");
        const bool more = in->next(b);
        // The burst's events up to this batch's last stamp (all of them at the end), merged.
        const std::size_t mid = b.size();
        while (burst_next < burst.size() && (!more || (mid > 0 && burst[burst_next].t_ns <= b[mid - 1].t_ns)))
          b.push_back(burst[burst_next++]);
        std::inplace_merge(b.begin(), b.begin() + mid, b.end(),
                           [](const Event& x, const Event& y) { return x.t_ns < y.t_ns; });
        *pulled += b.size();
        return !b.empty();
      }
    };
    auto f = std::make_unique<Failing>();
    f->in = inner_->openEvents(o);
    f->left = fail_after_;
    f->pulled = &pulled_;
    f->burst = burst_.events(o.width, o.height);
    return f;
  }
  std::vector<ImuSample> imu() const override { return inner_->imu(); }
  std::vector<io::FrameRef> frames() const override {
    return hide_frames_ ? std::vector<io::FrameRef>{} : inner_->frames();
  }
  ImageF loadFrame(const io::FrameRef& f) const override { return inner_->loadFrame(f); }
  std::vector<StampedPose> groundTruthPoses() const override { return inner_->groundTruthPoses(); }
  std::vector<io::GroundTruthState> groundTruthStates() const override {
    return inner_->groundTruthStates();
  }
  std::vector<io::Landmark> landmarks() const override { return inner_->landmarks(); }
  io::DatasetCalibration calibration() const override { return inner_->calibration(); }
  std::uint64_t pulled() const { return pulled_.load(); }

 private:
  std::shared_ptr<const io::DatasetSource> inner_;
  int fail_after_;
  bool hide_frames_;
  EventBurst burst_;
  mutable std::atomic<std::uint64_t> pulled_{0};
};

TEST_F(PipelineRun, EventBurstBeyondTheBudgetIsDecimatedCountedAndBoundedInLag) {
  // 3 M noise events/s for 0.3 s from 1.0 s, against a budget of 1 M events/s and 0.05 s of
  // lag: events are decimated inside the burst only, every event is either fed or counted,
  // and the modelled lag never passes its limit.
  const Timestamp t0 = data_.imu.front().t_ns + fromSeconds(1.0);
  const EventBurst burst{t0, fromSeconds(0.3), 3e6};
  const RunDataset data = loadRunDataset(std::make_shared<AlteredSource>(data_.source, -1, false, burst));
  PipelineOptions o;
  o.t_stop_ns = data_.imu.front().t_ns + fromSeconds(2.0);
  o.backlog.rate_hz = 1e6;
  o.backlog.max_lag_s = 0.05;
  const PipelineOutput r = runOn(data, "gp-imu", o);
  o.backlog.rate_hz = 0;  // no limit: every event reaches the tracker
  const PipelineOutput all = runOn(data, "gp-imu", o);
  const FrontendBacklogStats& b = r.result.frontend.backlog;
  std::cout << "decimated " << b.events_decimated << " of " << all.result.frontend.events
            << " events between " << toSeconds(b.first_ns - t0) << " and " << toSeconds(b.last_ns - t0)
            << " s into the burst; max lag " << b.max_lag_s << " s\n";
  EXPECT_TRUE(b.engaged);
  EXPECT_FALSE(all.result.frontend.backlog.engaged);
  EXPECT_EQ(all.result.frontend.backlog.events_decimated, 0u);
  EXPECT_EQ(r.result.frontend.events + b.events_decimated, all.result.frontend.events);
  // The burst alone brings 2 M events/s beyond the budget: 0.6 M in 0.3 s, less the 0.05 s
  // of lag allowed (and the scene's own events, which add to the excess).
  EXPECT_GT(b.events_decimated, 400000u);
  EXPECT_GE(b.first_ns, t0);
  EXPECT_LE(b.last_ns, t0 + fromSeconds(0.3));
  EXPECT_LE(b.max_lag_s, 0.05);
  EXPECT_GT(b.max_lag_s, 0.049);
  ASSERT_FALSE(r.estimates.empty());
  for (const auto& e : r.estimates) EXPECT_TRUE(finite(e));
}

TEST_F(PipelineRun, BacklogPolicyThatNeverEngagesLeavesTheRunIdentical) {
  // The default budget is far above this scene's event rate: the run equals one without a
  // budget, bit for bit, and reports the largest lag it modelled.
  PipelineOptions o;
  o.t_stop_ns = data_.imu.front().t_ns + fromSeconds(1.5);
  const PipelineOutput a = runOn(data_, "gp-imu", o);
  o.backlog.rate_hz = 0;
  const PipelineOutput b = runOn(data_, "gp-imu", o);
  const FrontendBacklogStats& s = a.result.frontend.backlog;
  EXPECT_FALSE(s.engaged);
  EXPECT_EQ(s.events_decimated, 0u);
  EXPECT_GT(s.max_lag_s, 0.0);
  EXPECT_LT(s.max_lag_s, FrontendBacklogConfig{}.max_lag_s);
  EXPECT_EQ(a.result.frontend.events, b.result.frontend.events);
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  for (std::size_t i = 0; i < a.estimates.size(); ++i) {
    EXPECT_EQ(a.estimates[i].state.T_w_b.translation(), b.estimates[i].state.T_w_b.translation());
    EXPECT_EQ(a.estimates[i].pose_cov, b.estimates[i].pose_cov);
  }
}

TEST_F(PipelineRun, StopFlagEndsAnEventRunWithinAnUpdateAndABatch) {
  // Stop is requested after the update at 0.5 s of data: the back-end loop ends at its next
  // IMU sample, and the front-end and reader threads pull at most the batch in flight
  // (counted in updates and events, not wall time). A queue of one observation keeps the
  // front-end near the back-end, so it is mid-stream when the request comes.
  const auto counted = std::make_shared<AlteredSource>(data_.source, -1, false);
  const RunDataset data = loadRunDataset(counted);
  const Timestamp t_request = data_.imu.front().t_ns + fromSeconds(0.5);
  std::atomic<bool> stop{false};
  Timestamp t_requested = 0;
  std::uint64_t pulled_at_request = 0;
  PipelineOptions o;
  o.queue_bound = 1;
  const PipelineOutput r = runOn(data, "gp-imu", o, &stop, [&](Timestamp t, std::size_t) {
    if (!stop.load() && t >= t_request) {
      t_requested = t;
      pulled_at_request = counted->pulled();
      stop.store(true);
    }
  });
  ASSERT_TRUE(stop.load());
  std::cout << "stop requested at " << toSeconds(t_requested) << " s after " << pulled_at_request
            << " events; " << counted->pulled() << " events pulled, front-end at "
            << toSeconds(r.result.frontend.t_last_ns) << " s of "
            << toSeconds(data_.imu.back().t_ns) << " s\n";
  EXPECT_TRUE(r.result.drive.interrupted);
  EXPECT_EQ(r.result.drive.updates, cadenceSamples(data_.imu, t_requested));
  EXPECT_LE(counted->pulled(), pulled_at_request + 2 * o.event_batch);
  EXPECT_LT(r.result.frontend.t_last_ns, data_.imu.back().t_ns - fromSeconds(0.5));
  for (const auto& e : r.estimates) EXPECT_TRUE(finite(e));
}

TEST_F(PipelineRun, AGapOfEveryObservationIsReportedAsAVisionOutage) {
  // The ideal tracks without their observations in [1.0, 1.8) s: one outage, from the last
  // sample with observations before the gap to the first after it (IMU samples are 1 ms
  // apart, the tracks' observations denser than that); the full tracks give none.
  const Timestamp t0 = data_.imu.front().t_ns;
  const Timestamp cut_from = t0 + fromSeconds(1.0), cut_to = t0 + fromSeconds(1.8);
  const std::string cut = ::testing::TempDir() + "tracks_with_a_gap.txt";
  {
    std::ifstream in(dir_ + "/tracks_ideal.txt");
    std::ofstream out(cut);
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line[0] != '#') {
        const Timestamp t = std::stoll(line);
        if (t >= cut_from && t < cut_to) continue;
      }
      out << line << '\n';
    }
  }
  PipelineOptions o;
  o.tracks_file = cut;
  const PipelineOutput r = runOn(data_, "gp-imu", o);
  ASSERT_EQ(r.result.vision_outages.size(), 1u);
  const VisionOutage& v = r.result.vision_outages[0];
  EXPECT_FALSE(v.to_end);
  EXPECT_LE(v.from_ns, cut_from);  // the sample that added the last observation before the gap
  EXPECT_GT(v.from_ns, cut_from - fromSeconds(0.05));
  EXPECT_GE(v.to_ns, cut_to);
  EXPECT_LT(v.to_ns, cut_to + fromSeconds(0.05));
  EXPECT_FALSE(v.imu_static);  // the boxes circle moves throughout
  o.tracks_file = dir_ + "/tracks_ideal.txt";
  EXPECT_TRUE(runOn(data_, "gp-imu", o).result.vision_outages.empty());
  // A gap of the IMU itself (the estimator's failure to report) is not a vision outage: the
  // observations of the gap arrive with the first sample after it.
  RunDataset imu_gap = data_;
  imu_gap.imu.erase(std::remove_if(imu_gap.imu.begin(), imu_gap.imu.end(),
                                   [&](const ImuSample& m) { return m.t_ns >= cut_from && m.t_ns < cut_to; }),
                    imu_gap.imu.end());
  EXPECT_TRUE(runOn(imu_gap, "gp-imu", o).result.vision_outages.empty());
  // Observations that stop for good: an outage to the end of the run.
  o.tracks_file = cut;
  o.vision_outage_s = 0.5;
  o.t_stop_ns = cut_to - fromSeconds(0.1);
  const PipelineOutput early = runOn(data_, "gp-imu", o);
  ASSERT_EQ(early.result.vision_outages.size(), 1u);
  EXPECT_TRUE(early.result.vision_outages[0].to_end);
  // The same gap with the IMU at rest in it (gravity and zero rate, the DAVIS noise's size):
  // an outage at rest, as an event camera at rest sees no events.
  o.t_stop_ns = std::numeric_limits<Timestamp>::max();
  RunDataset still = data_;
  std::mt19937 rng(7);
  std::normal_distribution<double> gyro_noise(0.0, 0.003), accel_noise(0.0, 0.05);
  for (ImuSample& m : still.imu) {
    if (m.t_ns < cut_from || m.t_ns >= cut_to + fromSeconds(0.05)) continue;  // the gap and its end
    m.gyro = Vec3(gyro_noise(rng), gyro_noise(rng), gyro_noise(rng));
    m.accel = Vec3(accel_noise(rng), accel_noise(rng), 9.81 + accel_noise(rng));
  }
  const PipelineOutput at_rest = runOn(still, "gp-imu", o);
  ASSERT_FALSE(at_rest.result.vision_outages.empty());
  EXPECT_GE(at_rest.result.vision_outages[0].to_ns, cut_to);
  EXPECT_TRUE(at_rest.result.vision_outages[0].imu_static);
  std::remove(cut.c_str());
}

TEST_F(PipelineRun, StopFlagSetBeforeTheStartFeedsNothing) {
  std::atomic<bool> stop{true};
  PipelineOptions o;
  o.tracks_file = dir_ + "/tracks_ideal.txt";
  const PipelineOutput r = runOn(data_, "ct-imu", o, &stop);
  EXPECT_TRUE(r.result.drive.interrupted);
  EXPECT_EQ(r.result.drive.updates, 0u);
  EXPECT_EQ(r.result.drive.observations, 0u);
  EXPECT_TRUE(r.estimates.empty());
}

TEST_F(PipelineRun, MissingTrackFileIsNamed) {
  PipelineOptions o;
  o.tracks_file = dir_ + "/no_such_tracks.txt";
  try {
    runOn(data_, "gp-imu", o);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(o.tracks_file + ": no such track file"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(PipelineRun, InvalidOptionsAreRefusedByName) {
  PipelineOptions o;
  o.queue_bound = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  try {
    runOn(data_, "gp-imu", o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("queue_bound"), std::string::npos) << e.what();
  }
  o = PipelineOptions{};
  o.event_batch = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = PipelineOptions{};
  o.read_ahead = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = PipelineOptions{};
  o.slice_events = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  for (double bad : {0.0, -1.0, double(NAN), double(INFINITY)}) {
    o = PipelineOptions{};
    o.vision_outage_s = bad;
    try {
      o.validate();
      ADD_FAILURE() << "accepted vision_outage_s " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("vision_outage_s"), std::string::npos) << e.what();
    }
  }
  const std::pair<double, double> bad_backlog[] = {{-1, 0.25}, {NAN, 0.25}, {INFINITY, 0.25},
                                                   {4e6, 0}, {4e6, -0.1}, {4e6, NAN}};
  for (const auto& [rate, lag] : bad_backlog) {
    o = PipelineOptions{};
    o.backlog.rate_hz = rate;
    o.backlog.max_lag_s = lag;
    try {
      o.validate();
      ADD_FAILURE() << "accepted rate " << rate << ", lag " << lag;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(lag > 0 ? "backlog.rate_hz" : "backlog.max_lag_s"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST_F(PipelineRun, FrontendErrorEndsTheRunAndIsRethrownWithItsMessage) {
  const RunDataset failing =
      loadRunDataset(std::make_shared<AlteredSource>(data_.source, 20, false));
  try {
    runOn(failing, "gp-imu", PipelineOptions{});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "front-end: test recording: events broken here");
  }
}

TEST_F(PipelineRun, FrontendWithoutFramesIsRefusedNamingTheFramesFile) {
  const RunDataset data = loadRunDataset(std::make_shared<AlteredSource>(data_.source, -1, true));
  try {
    runOn(data, "gp-imu", PipelineOptions{});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir_ + "/images.txt: missing"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gpeio::pipeline

// frontend::Pipeline on a synthetic moving texture (in-test generator): only gated tracks are
// pushed, the output time bound holds for every later observation (so a writer can sort with
// bounded memory), output is deterministic and independent of the tracker's thread count,
// and bad input is refused.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "gpeio/frontend/pipeline.h"
#include "gpeio/frontend/synthetic_events.h"

namespace gpeio::frontend {
namespace {

struct PipelineRun {
  std::vector<FeatureObservation> obs;
  std::vector<Timestamp> bound_before;  ///< outputTimeBound() just before obs[i] was returned
  PipelineStats stats;
  std::vector<TrackRecord> ended;  ///< record_tracks only
};

PipelineRun runPipeline(int threads, bool record_tracks = false) {
  EventGenConfig gc;
  gc.width = 160;
  gc.height = 120;
  gc.contrast = 0.2;
  gc.dt_ns = 500'000;
  SyntheticTexture::Config tc;
  tc.num_blobs = 2000;
  tc.sigma_min = 1.0;
  tc.sigma_max = 3.0;
  SyntheticTexture tex(tc);
  PlanarMotion motion;
  motion.velocity_px_s = Eigen::Vector2d(50, 30);
  SyntheticEventGenerator gen(gc, movingTexture(tex, motion));
  CameraModel cam;
  cam.width = gc.width;
  cam.height = gc.height;
  cam.fx = cam.fy = 150;
  cam.cx = 80;
  cam.cy = 60;
  PipelineConfig pc;
  pc.tracker.contrast_hint = 0.2;
  pc.tracker.num_threads = threads;
  pc.event_slice = 3000;
  pc.record_tracks = record_tracks;
  Pipeline fe(cam, pc);
  PipelineRun r;
  gen.reset(0);
  std::vector<Event> ev;
  Timestamp bound = fe.outputTimeBound();
  auto take = [&] {
    for (const auto& o : fe.takeObservations()) {
      r.obs.push_back(o);
      r.bound_before.push_back(bound);
    }
    bound = fe.outputTimeBound();
    for (const auto& t : fe.takeEndedTracks()) r.ended.push_back(t);
  };
  for (Timestamp tf = 0; tf < 500'000'000; tf += 50'000'000) {
    fe.addFrame(tf, gen.render(tf));
    take();
    ev.clear();
    gen.advance(tf + 50'000'000, &ev);
    for (size_t i = 0; i < ev.size(); i += 7000) {
      fe.addEvents(ev.data() + i, std::min<size_t>(7000, ev.size() - i));
      take();
    }
  }
  fe.finish();
  take();
  EXPECT_EQ(fe.outputTimeBound(), std::numeric_limits<Timestamp>::max());
  r.stats = fe.stats();
  return r;
}

TEST(Pipeline, PushesGatedTracksWithValidTimeBound) {
  const PipelineRun r = runPipeline(1);
  ASSERT_GT(r.obs.size(), 500u);
  EXPECT_EQ(r.stats.observations_out, r.obs.size());
  EXPECT_GT(r.stats.tracker_updates, r.stats.observations_out);  // some were held back / gated
  std::map<std::int64_t, std::vector<FeatureObservation>> tracks;
  for (size_t i = 0; i < r.obs.size(); ++i) {
    const auto& o = r.obs[i];
    // Everything returned after a call had t_ns >= the bound reported at that call.
    ASSERT_GE(o.t_ns, r.bound_before[i]) << "observation " << i;
    auto& t = tracks[o.feature_id];
    if (!t.empty()) {
      ASSERT_GT(o.t_ns, t.back().t_ns);
    }
    t.push_back(o);
    EXPECT_TRUE(o.normalized.allFinite());
  }
  EXPECT_GT(tracks.size(), 20u);
  EXPECT_GT(r.stats.tracks_born, tracks.size() - 1);
  // Gate: each pushed track moved >= 8 px before its observations are pushed, and has >= 4.
  for (const auto& [id, t] : tracks) {
    ASSERT_GE(t.size(), 4u) << id;
    double maxd = 0;
    for (const auto& o : t) maxd = std::max(maxd, (o.pixel - t.front().pixel).norm());
    EXPECT_GE(maxd, 8.0 - 1e-9) << id;
  }
}

TEST(Pipeline, RecordsEveryTrackOnceWithItsEndWithoutChangingTheOutput) {
  const PipelineRun plain = runPipeline(1), rec = runPipeline(1, true);
  EXPECT_TRUE(plain.ended.empty());
  ASSERT_EQ(plain.obs.size(), rec.obs.size());
  for (size_t i = 0; i < plain.obs.size(); ++i) {
    ASSERT_EQ(plain.obs[i].feature_id, rec.obs[i].feature_id) << i;
    ASSERT_EQ(plain.obs[i].pixel, rec.obs[i].pixel) << i;
  }
  std::map<std::int64_t, std::vector<Timestamp>> pushed;
  for (const auto& o : rec.obs) pushed[o.feature_id].push_back(o.t_ns);
  std::set<std::int64_t> seen;
  std::uint64_t updates = 0;
  int stream_end = 0;
  for (const auto& t : rec.ended) {
    ASSERT_TRUE(seen.insert(t.feature_id).second) << "track " << t.feature_id << " recorded twice";
    updates += t.updates;
    EXPECT_LE(t.first_t_ns, t.last_t_ns);
    EXPECT_EQ(t.released, pushed.count(t.feature_id) == 1) << t.feature_id;
    if (t.released) {
      EXPECT_GE(pushed[t.feature_id].front(), t.first_t_ns);
      EXPECT_LE(pushed[t.feature_id].back(), t.last_t_ns);
    }
    stream_end += t.end == TrackEnd::StreamEnd;
  }
  EXPECT_EQ(updates, rec.stats.tracker_updates);  // every track with an update is recorded
  EXPECT_GT(stream_end, 0);                        // finish() closes the live ones
  EXPECT_LT(stream_end, int(rec.ended.size()));    // and others ended earlier (left the image)
}

TEST(Pipeline, DeterministicAndIndependentOfThreads) {
  const PipelineRun a = runPipeline(1), b = runPipeline(2);
  ASSERT_EQ(a.obs.size(), b.obs.size());
  for (size_t i = 0; i < a.obs.size(); ++i) {
    ASSERT_EQ(a.obs[i].feature_id, b.obs[i].feature_id) << i;
    ASSERT_EQ(a.obs[i].t_ns, b.obs[i].t_ns) << i;
    ASSERT_EQ(a.obs[i].pixel, b.obs[i].pixel) << i;
  }
}

TEST(Pipeline, RejectsBadInput) {
  CameraModel cam;
  EXPECT_THROW(Pipeline(cam, PipelineConfig{}), std::invalid_argument);
  cam.width = 100;
  cam.height = 80;
  cam.fx = cam.fy = 100;
  cam.cx = 50;
  cam.cy = 40;
  Pipeline fe(cam, PipelineConfig{});
  EXPECT_THROW(fe.addFrame(0, ImageF(90, 80, 0.5f)), std::invalid_argument);
  std::vector<Event> ev(2);
  ev[0].t_ns = 10;
  ev[1].t_ns = 5;
  EXPECT_THROW(fe.addEvents(ev), std::invalid_argument);
  fe.finish();
  EXPECT_THROW(fe.addEvents(ev), std::logic_error);
}

}  // namespace
}  // namespace gpeio::frontend

// Frame verification (frame_align.h and FrameVerifyConfig of the event tracker): the affine
// alignment recovers a known warp and brightness change, scores a foreign patch low; the
// tracker corrects its features to the frame, drops features whose event track disagrees
// with the frame, and drops features whose template no longer matches the frame; every check
// can be recorded (FrameVerifyConfig::record_checks).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "gpeio/frontend/event_tracker.h"
#include "gpeio/frontend/frame_align.h"
#include "gpeio/frontend/synthetic_events.h"

namespace gpeio::frontend {
namespace {

constexpr int kW = 160, kH = 120, kHalf = 12;

SyntheticTexture texture(std::uint64_t seed) {
  SyntheticTexture::Config tc;
  tc.num_blobs = 2000;
  tc.sigma_min = 1.0;
  tc.sigma_max = 3.0;
  tc.seed = seed;
  return SyntheticTexture(tc);
}

// Frame whose pixel x shows texture point X = c + M^-1 (x - c - d): the patch at c is moved by
// d and deformed by M (template offset -> frame offset); intensity times gain.
ImageF warpedFrame(const SyntheticTexture& tex, const Eigen::Vector2d& c, const Eigen::Matrix2d& M,
                   const Eigen::Vector2d& d, double gain = 1.0) {
  ImageF img(kW, kH);
  const Eigen::Matrix2d Mi = M.inverse();
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const Eigen::Vector2d X = c + Mi * (Eigen::Vector2d(x, y) - c - d);
      img.at(x, y) = float(gain * tex.sample(X.x() + 0.3, X.y() + 0.7));
    }
  return img;
}

Eigen::Matrix2d similarity(double s, double a) {
  Eigen::Matrix2d M;
  M << s * std::cos(a), -s * std::sin(a), s * std::sin(a), s * std::cos(a);
  return M;
}

/// The unwarped texture as the anchor frame, and the template of the patch centred on c.
auto anchorAt(const SyntheticTexture& tex, const Eigen::Vector2d& c, FrameAlignTemplate* t) {
  auto anchor = makeLogGradient(warpedFrame(tex, c, Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero()),
                                1e-2, 0);
  buildFrameAlignTemplate(*anchor, c, kHalf, t);
  return anchor;
}

TEST(FrameAlign, RecoversKnownAffineWarpAndGain) {
  const auto tex = texture(3);
  const Eigen::Vector2d c(80, 60);
  FrameAlignTemplate t;
  const auto anchor = anchorAt(tex, c, &t);
  ASSERT_TRUE(t.valid);
  Eigen::Matrix2d M = similarity(1.07, 0.08);
  M(0, 1) += 0.03;  // a little shear
  const Eigen::Vector2d d(1.3, -0.8);
  const auto frame = makeLogGradient(warpedFrame(tex, c, M, d, 0.8), 1e-2, 1);
  FrameAlignOptions opt;
  opt.max_iterations = 30;
  // Start 1 px and the whole deformation away from the answer.
  const FrameAlignResult r =
      alignToFrame(t, *frame, c + Eigen::Vector2d(0.3, 0.2), Eigen::Matrix2d::Identity(), opt);
  ASSERT_TRUE(r.valid);
  EXPECT_LT((r.c - (c + d)).norm(), 0.05) << r.c.transpose();
  EXPECT_LT((r.A - M).norm(), 0.02) << r.A;
  EXPECT_GT(r.ncc, 0.99);
  EXPECT_GT(r.ncc_min_quadrant, 0.98);
  EXPECT_NEAR(r.bias, std::log(0.8), 0.1);  // log(0.8 I + eps) - log(I + eps) ~ log 0.8
  EXPECT_NEAR(affineDeformation(r.A), affineDeformation(M), 0.02);
  EXPECT_GT(affineDeformation(M), 0.05);
  EXPECT_NEAR(affineDeformation(similarity(1.0, 0.7)), 0.0, 1e-12);
}

TEST(FrameAlign, AlignsAPatchClippedByTheFrameBorderOnItsPartInside) {
  const auto tex = texture(3);
  const Eigen::Vector2d c(80, 60);
  FrameAlignTemplate t;
  const auto anchor = anchorAt(tex, c, &t);
  ASSERT_TRUE(t.valid);
  // The patch moved so that its centre is 4 px from the left border: 17 of 25 columns inside.
  const Eigen::Vector2d d(-76.0 + 0.4, 0.3);
  const auto frame = makeLogGradient(warpedFrame(tex, c, Eigen::Matrix2d::Identity(), d), 1e-2, 1);
  const Eigen::Vector2d start = c + d + Eigen::Vector2d(0.5, -0.4);
  FrameAlignOptions opt;
  const FrameAlignResult whole = alignToFrame(t, *frame, start, Eigen::Matrix2d::Identity(), opt);
  EXPECT_FALSE(whole.valid);
  EXPECT_TRUE(whole.out_of_image);
  opt.min_inside_fraction = 0.5;
  const FrameAlignResult part = alignToFrame(t, *frame, start, Eigen::Matrix2d::Identity(), opt);
  ASSERT_TRUE(part.valid);
  EXPECT_LT((part.c - (c + d)).norm(), 0.1) << part.c.transpose();
  EXPECT_GT(part.ncc, 0.99);
  opt.min_inside_fraction = 0.8;  // 17 / 25 of the patch is not enough
  EXPECT_TRUE(alignToFrame(t, *frame, start, Eigen::Matrix2d::Identity(), opt).out_of_image);
}

TEST(FrameAlign, CornerTestOfTheWarpedPatchAgreesWithTheTestOfEveryPoint) {
  // alignToFrame skips its per-point inside test when detail::warpedPatchInside holds: it
  // must hold only if every grid point passes that test (the plain reference here), and for a
  // patch clearly inside. Random positions around the border, random rotation, scale, shear.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-20, kW + 20), ang(-3.2, 3.2), sc(0.8, 1.25),
      sh(-0.2, 0.2), near(-2e-6, 2e-6);
  int inside = 0, outside = 0, clear = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Matrix2d A = similarity(sc(rng), ang(rng));
    A(0, 1) += sh(rng);
    Eigen::Vector2d c(pos(rng), pos(rng) * kH / kW);
    if (trial % 4 == 0) {  // a corner within 2e-6 px of the limit x = 0
      c.x() -= c.x() + A(0, 0) * -kHalf + A(0, 1) * -kHalf + near(rng);
    }
    bool every = true;
    for (int j = 0; j <= 2 * kHalf && every; ++j)
      for (int i = 0; i <= 2 * kHalf; ++i) {
        const double x = i - kHalf, y = j - kHalf;
        const double px = c.x() + A(0, 0) * x + A(0, 1) * y, py = c.y() + A(1, 0) * x + A(1, 1) * y;
        if (!(px >= 0 && py >= 0 && px <= kW - 1.001 && py <= kH - 1.001)) {
          every = false;
          break;
        }
      }
    const bool fast = detail::warpedPatchInside(c, A, kHalf, kW, kH);
    if (fast) {
      EXPECT_TRUE(every) << "trial " << trial;
    }
    (fast ? inside : outside) += 1;
    // 1e-3 px inside every limit at all four corners: the fast test must accept it.
    if (every && detail::warpedPatchInside(c, A, kHalf + 1, kW, kH)) {
      EXPECT_TRUE(fast) << "trial " << trial;
      ++clear;
    }
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
  EXPECT_GT(clear, 500);
}

TEST(FrameAlign, ForeignPatchScoresLowAndBorderIsReported) {
  const auto tex = texture(3), other = texture(99);
  const Eigen::Vector2d c(80, 60);
  FrameAlignTemplate t;
  const auto anchor = anchorAt(tex, c, &t);
  ASSERT_TRUE(t.valid);
  const auto foreign = makeLogGradient(warpedFrame(other, c, Eigen::Matrix2d::Identity(),
                                                   Eigen::Vector2d::Zero()), 1e-2, 1);
  const FrameAlignResult r = alignToFrame(t, *foreign, c, Eigen::Matrix2d::Identity(), {});
  EXPECT_TRUE(!r.valid || r.ncc < 0.6) << r.ncc;
  EXPECT_FALSE(r.out_of_image);
  const FrameAlignResult b =
      alignToFrame(t, *anchor, Eigen::Vector2d(5, 60), Eigen::Matrix2d::Identity(), {});
  EXPECT_FALSE(b.valid);
  EXPECT_TRUE(b.out_of_image);
  FrameAlignTemplate flat;
  const auto grey = makeLogGradient(ImageF(kW, kH, 0.5f), 1e-2, 0);
  buildFrameAlignTemplate(*grey, c, kHalf, &flat);
  EXPECT_FALSE(flat.valid);
}

TEST(FrameAlign, QuadrantShiftFlagsTwoMotionsInsideThePatch) {
  const auto tex = texture(3);
  const Eigen::Vector2d c(80, 60);
  FrameAlignTemplate t;
  const auto anchor = anchorAt(tex, c, &t);
  ASSERT_TRUE(t.valid);
  // Rigid shift: every quadrant agrees with the whole patch.
  const auto rigid = makeLogGradient(
      warpedFrame(tex, c, Eigen::Matrix2d::Identity(), Eigen::Vector2d(0.7, 0.4)), 1e-2, 1);
  const FrameAlignResult a = alignToFrame(t, *rigid, c, Eigen::Matrix2d::Identity(), {});
  ASSERT_TRUE(a.valid);
  EXPECT_LT(a.max_quadrant_shift, 0.05);
  // Left of x = c.x the scene is shifted by 3 px, right of it not (a foreground edge over
  // a background): no single warp fits, one side pulls away.
  const ImageF left = warpedFrame(tex, c, Eigen::Matrix2d::Identity(), Eigen::Vector2d(3.0, 0));
  ImageF two = warpedFrame(tex, c, Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < int(c.x()); ++x) two.at(x, y) = left.at(x, y);
  const FrameAlignResult b =
      alignToFrame(t, *makeLogGradient(two, 1e-2, 2), c, Eigen::Matrix2d::Identity(), {});
  ASSERT_TRUE(b.valid);
  EXPECT_GT(b.max_quadrant_shift, 0.3) << "ncc " << b.ncc;
  EXPECT_GT(b.max_quadrant_shift, 5 * a.max_quadrant_shift);
}

// Tracker on a translating texture; frame k+1 is replaced by `frame_fn(t)`.
struct TrackRun {
  std::vector<FeatureState> before, after;
  std::vector<LostFeature> lost;
  TrackerStats stats;
  PlanarMotion motion;
};

TrackRun runTracker(const std::function<ImageF(const SyntheticEventGenerator&, Timestamp)>& last_frame,
               bool verify = true, std::vector<FrameCheck>* checks = nullptr) {
  const auto tex = texture(5);
  TrackRun out;
  out.motion.velocity_px_s = Eigen::Vector2d(60, 35);
  EventGenConfig gc;
  gc.width = kW;
  gc.height = kH;
  gc.contrast = 0.2;
  gc.dt_ns = 500'000;
  SyntheticEventGenerator gen(gc, movingTexture(tex, out.motion));
  TrackerConfig cfg;
  cfg.contrast_hint = 0.2;
  cfg.min_corners = 0;  // detection on the first frame only
  cfg.verify.enabled = verify;
  cfg.verify.record_checks = checks != nullptr;
  EventTracker tracker(kW, kH, cfg);
  gen.reset(0);
  std::vector<Event> ev;
  const Timestamp dt = 50'000'000;
  for (int k = 0; k < 4; ++k) {
    const Timestamp tf = k * dt;
    if (k == 3) out.before = tracker.features();
    tracker.addFrame(tf, k == 3 ? last_frame(gen, tf) : gen.render(tf));
    if (k == 3) break;
    ev.clear();
    gen.advance(tf + dt, &ev);
    tracker.addEvents(ev);
    tracker.takeUpdates();
    tracker.takeLost();
  }
  out.after = tracker.features();
  out.lost = tracker.takeLost();
  out.stats = tracker.stats();
  if (checks) *checks = tracker.frameChecks();
  return out;
}

double meanErrorAt(const TrackRun& r, const std::vector<FeatureState>& fs, Timestamp t) {
  double s = 0;
  for (const auto& f : fs)
    s += (f.pixel - r.motion.textureToImage(r.motion.imageToTexture(f.birth_pixel, f.birth_t_ns), t))
             .norm();
  return fs.empty() ? 1e9 : s / double(fs.size());
}

TEST(FrameVerify, CorrectsFeaturesToTheFrame) {
  const Timestamp tf = 150'000'000;
  const TrackRun r = runTracker([](const SyntheticEventGenerator& g, Timestamp t) { return g.render(t); });
  ASSERT_GT(r.before.size(), 20u);
  EXPECT_GT(r.stats.frame_checks, 3 * r.before.size() / 2);  // frames 1..3
  // Nearly all survive a frame that agrees with the events, and end within 0.1 px of the
  // truth at the frame time; the event positions (last update, before the frame) were worse.
  EXPECT_GE(r.after.size(), r.before.size() * 9 / 10);
  const double before = meanErrorAt(r, r.before, tf), after = meanErrorAt(r, r.after, tf);
  EXPECT_LT(after, 0.1);
  EXPECT_GT(before, 2 * after);
  const TrackRun off = runTracker([](const SyntheticEventGenerator& g, Timestamp t) { return g.render(t); },
                             false);
  EXPECT_EQ(off.stats.frame_checks, 0u);
  EXPECT_NEAR(meanErrorAt(off, off.after, tf), meanErrorAt(off, off.before, tf), 1e-12);
}

TEST(FrameVerify, RecordsEveryCheckWithItsStartResultAndOutcome) {
  std::vector<FrameCheck> checks;
  const TrackRun r = runTracker([](const SyntheticEventGenerator& g, Timestamp t) { return g.render(t); },
                                true, &checks);
  ASSERT_GT(r.stats.frame_checks, 20u);
  ASSERT_EQ(checks.size(), r.stats.frame_checks);
  size_t kept = 0, ncc = 0, offset = 0;
  double off_sum = 0;
  for (const FrameCheck& c : checks) {
    EXPECT_GT(c.t_ns, c.birth_t_ns);
    EXPECT_GE(c.t_ns, c.last_obs_t_ns);
    // The start is the last position extrapolated with the track velocity to the frame time.
    const Eigen::Vector2d pred = c.c_last + c.vel * (double(c.t_ns - c.last_obs_t_ns) * 1e-9);
    EXPECT_LT((c.c_pred - pred).norm(), 1e-9);
    if (c.outcome == FrameCheckOutcome::Kept) {
      ++kept;
      off_sum += (c.c_aligned - c.c_pred).norm();
      EXPECT_GE(c.ncc, 0.95);  // FrameVerifyConfig::min_ncc
    }
    ncc += c.outcome == FrameCheckOutcome::DroppedNcc;
    offset += c.outcome == FrameCheckOutcome::DroppedOffset;
  }
  EXPECT_EQ(ncc, r.stats.frame_dropped_ncc);
  EXPECT_EQ(offset, r.stats.frame_dropped_offset);
  ASSERT_GT(kept, 0u);
  EXPECT_NEAR(off_sum / double(kept), r.stats.frame_mean_offset_px, 1e-9);
  // Not recorded unless asked.
  const TrackRun plain =
      runTracker([](const SyntheticEventGenerator& g, Timestamp t) { return g.render(t); });
  EXPECT_EQ(plain.stats.frame_checks, r.stats.frame_checks);
}

TEST(FrameVerify, DropsFeaturesThatDisagreeWithTheFrame) {
  // The frame shows the scene 2.5 px further than the events say: every event track
  // "slid" by more than max_disagreement_px (1.5).
  const auto tex = texture(5);
  const TrackRun r = runTracker([&](const SyntheticEventGenerator&, Timestamp t) {
    PlanarMotion m;
    m.velocity_px_s = Eigen::Vector2d(60, 35);
    m.t0_ns = -Timestamp(2.5 / std::hypot(60.0, 35.0) * 1e9);
    EventGenConfig gc;
    gc.width = kW;
    gc.height = kH;
    return SyntheticEventGenerator(gc, movingTexture(tex, m)).render(t);
  });
  ASSERT_GT(r.before.size(), 20u);
  EXPECT_LT(r.after.size(), r.before.size() / 10);
  EXPECT_GT(r.stats.frame_dropped_offset, r.before.size() / 2);
  size_t mism = 0;
  for (const auto& l : r.lost) mism += l.reason == LossReason::FrameMismatch ? 1 : 0;
  EXPECT_GE(mism, r.before.size() - r.after.size() - 2);
}

TEST(FrameVerify, DropsFeaturesWhoseTemplateNoLongerMatches) {
  const auto other = texture(77);
  const TrackRun r = runTracker([&](const SyntheticEventGenerator&, Timestamp) {
    return warpedFrame(other, Eigen::Vector2d(80, 60), Eigen::Matrix2d::Identity(),
                       Eigen::Vector2d::Zero());
  });
  ASSERT_GT(r.before.size(), 20u);
  // Survivors: features the verification skips (patch partly outside the frame).
  EXPECT_LT(r.after.size(), r.before.size() / 5);
  EXPECT_GT(r.stats.frame_dropped_ncc + r.stats.frame_dropped_offset, r.before.size() * 8 / 10);
  for (const auto& l : r.lost) EXPECT_EQ(l.reason, LossReason::FrameMismatch);
}

}  // namespace
}  // namespace gpeio::frontend

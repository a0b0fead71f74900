// Event tracker on synthetic moving textures with known sub-pixel motion (in-test event
// generator, no simulator): accuracy, loss on a texture change, determinism across threads,
// bounded memory, input checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "tracker_scenario.h"

namespace gpeio::frontend {
namespace {

using test::runScenario;
using test::Scenario;

Scenario baseScenario() {
  Scenario s;
  s.gen.width = 160;
  s.gen.height = 120;
  s.gen.contrast = 0.2;
  s.gen.dt_ns = 500'000;
  s.texture.num_blobs = 2000;
  s.texture.sigma_min = 1.0;
  s.texture.sigma_max = 3.0;
  s.duration_ns = 400'000'000;
  return s;
}

TrackerConfig baseConfig() {
  TrackerConfig cfg;
  cfg.contrast_hint = 0.2;  // the generator's C: batches span ~0.6 px of motion
  return cfg;
}

struct Summary {
  double mean_err = 0;
  int n_obs = 0, long_tracks = 0, good_long_tracks = 0;
};

Summary summarize(const test::ScenarioResult& r, int min_obs = 20, double good_px = 0.5) {
  Summary s;
  double sum = 0;
  for (const auto& [id, e] : r.errors) {
    sum += e.mean_err * e.n;
    s.n_obs += e.n;
    if (e.n >= min_obs && e.travelled_px > 5) {
      ++s.long_tracks;
      if (e.mean_err < good_px) ++s.good_long_tracks;
    }
  }
  s.mean_err = s.n_obs ? sum / s.n_obs : 1e9;
  return s;
}

TEST(EventTracker, FollowsSubPixelTranslation) {
  Scenario s = baseScenario();
  s.motion.velocity_px_s = Eigen::Vector2d(40, 25);
  const auto r = runScenario(s, baseConfig());
  const Summary sum = summarize(r);
  EXPECT_GT(sum.long_tracks, 30);
  EXPECT_LT(sum.mean_err, 0.45);
  EXPECT_GE(sum.good_long_tracks, int(0.85 * sum.long_tracks));
  // Some features follow the motion over most of the sequence (15+ px).
  int far = 0;
  for (const auto& [id, e] : r.errors) far += e.travelled_px > 15 ? 1 : 0;
  EXPECT_GT(far, 10);
  // Per feature, observation times strictly increase.
  std::map<std::int64_t, Timestamp> last;
  for (const auto& u : r.updates) {
    if (last.count(u.feature_id)) {
      EXPECT_GT(u.t_ns, last[u.feature_id]);
    }
    last[u.feature_id] = u.t_ns;
    EXPECT_LE(u.t_ns, u.trigger_t_ns);
    EXPECT_GE(u.quality, 0.6f) << u.feature_id << " t " << u.t_ns << " px " << u.pixel.transpose();
  }
}

// A texture accelerating from rest: the first batch after the birth frame spans a long time
// while the event rate grows with the speed, so most of its events (and the position they
// give) come late in it. A feature's first observation is stamped where that position holds:
// along the motion it is no farther from the truth than the later observations are.
TEST(EventTracker, StampsTheFirstObservationOfAnAcceleratingFeatureWhereItsPositionHolds) {
  Scenario s = baseScenario();
  s.duration_ns = 500'000'000;
  SyntheticTexture tex(s.texture);
  const Eigen::Vector2d dir = Eigen::Vector2d(1, 0.3).normalized();
  const double accel = 60;  // px/s^2: 15 px/s after 0.25 s
  auto shift = [&](Timestamp t_ns) { return 0.5 * accel * std::pow(1e-9 * double(t_ns), 2) * dir; };
  const IntensityFn fn = [&](double x, double y, Timestamp t_ns) {
    const Eigen::Vector2d X = Eigen::Vector2d(x, y) - shift(t_ns);
    return tex.sample(X.x(), X.y());
  };
  const auto r = runScenario(s, baseConfig(), fn);
  std::map<std::int64_t, int> seen;
  double first_sum = 0, later_sum = 0;
  int n_first = 0, n_later = 0;
  for (const auto& u : r.updates) {
    const FeatureState& b = r.births.at(u.feature_id);
    const Eigen::Vector2d gt = b.birth_pixel - shift(b.birth_t_ns) + shift(u.t_ns);
    const double along = (u.pixel - gt).dot(dir);
    if (seen[u.feature_id]++ == 0) {
      if (b.birth_t_ns == 0) first_sum += along, ++n_first;
    } else if (u.t_ns < 400'000'000) {
      later_sum += along, ++n_later;
    }
  }
  ASSERT_GT(n_first, 30);
  ASSERT_GT(n_later, 300);
  const double first_mean = first_sum / n_first, later_mean = later_sum / n_later;
  EXPECT_LT(std::abs(first_mean - later_mean), 0.15) << "first " << first_mean << " later " << later_mean;
}

// Along-motion error of the first two observations and of observations 6-20 of the tracks born
// on the first frame, on a texture at rest for 0.7 s that then accelerates to 10 px/s along
// (1, 0.3), the pixels' references below their log intensity by U(0, ref_phase) x C at the start.
struct LaunchErrors {
  double first = 0, later = 0;
  int n_first = 0, n_later = 0;
};
LaunchErrors launchAlongErrors(double ref_phase, bool skip_first_pixel_event) {
  Scenario s = baseScenario();
  s.gen.contrast = 0.3;
  s.gen.initial_ref_phase = ref_phase;
  s.duration_ns = 1'300'000'000;
  SyntheticTexture tex(s.texture);
  const Eigen::Vector2d dir = Eigen::Vector2d(1, 0.3).normalized();
  const double t_start = 0.7, accel = 30, speed = 10, t_ramp = speed / accel;
  auto shift = [&](Timestamp t_ns) {
    const double t = std::max(0.0, 1e-9 * double(t_ns) - t_start);
    return (t < t_ramp ? 0.5 * accel * t * t : 0.5 * accel * t_ramp * t_ramp + speed * (t - t_ramp)) * dir;
  };
  const IntensityFn fn = [&](double x, double y, Timestamp t_ns) {
    // A flash of the corner pixel, outside every patch: the event stream starts at t = 0 (as a
    // sensor's leak events make it start), so the pixels are silent for 0.7 s at the launch.
    if (x < 0.5 && y < 0.5 && t_ns < 2'000'000) return 1.0f;
    const Eigen::Vector2d X = Eigen::Vector2d(x, y) - shift(t_ns);
    return tex.sample(X.x(), X.y());
  };
  TrackerConfig cfg = baseConfig();
  cfg.contrast_hint = s.gen.contrast;
  cfg.first_event_skip = skip_first_pixel_event;
  const auto r = runScenario(s, cfg, fn);
  std::map<std::int64_t, int> seen;
  LaunchErrors e;
  for (const auto& u : r.updates) {
    const FeatureState& b = r.births.at(u.feature_id);
    if (b.birth_t_ns != 0) continue;
    const Eigen::Vector2d err = u.pixel - (b.birth_pixel + shift(u.t_ns));
    if (err.norm() > 3) continue;  // a track on another point
    const int k = seen[u.feature_id]++;
    if (k < 2) e.first += err.dot(dir), ++e.n_first;
    else if (k >= 5 && k < 20) e.later += err.dot(dir), ++e.n_later;
  }
  e.first /= std::max(1, e.n_first);
  e.later /= std::max(1, e.n_later);
  return e;
}

// A launch from rest (after 0.7 s still): the first observations of the tracks born before it
// lead their later ones along the motion, for two reasons. No pixel has yet seen an extremum of
// the texture pass, so the threshold's dead band that makes the later ones trail (README section
// 2) is not there yet; and where the references start below the log intensity by an unknown part
// of C (a sensor's start-up state and its leak; the simulator's randomize_leak_phase), a
// brightening pixel fires after less than C and a darkening one after more, which leads the
// pattern further. Skipping a pixel's first event after the rest (first_event_skip, the default)
// takes the second part away.
TEST(EventTracker, LeadsItsLaterObservationsAtALaunchFromRestMoreWhenTheReferencesStartBelowTheIntensity) {
  const LaunchErrors at = launchAlongErrors(0, false), below = launchAlongErrors(1, false);
  const LaunchErrors skip = launchAlongErrors(1, true);
  std::printf("along-motion error, px (first two observations, observations 6-20): references at the "
              "intensity %+.3f, %+.3f; below it %+.3f, %+.3f; below it, first pixel events skipped "
              "%+.3f, %+.3f\n", at.first, at.later, below.first, below.later, skip.first, skip.later);
  for (const LaunchErrors* e : {&at, &below, &skip}) {
    ASSERT_GT(e->n_first, 60);
    ASSERT_GT(e->n_later, 150);
  }
  EXPECT_GT(at.first - at.later, 0.1);                              // no dead band yet ...
  EXPECT_GT(below.first - below.later, at.first - at.later + 0.1);  // ... and the start-up references
  EXPECT_LT(std::abs(skip.first - skip.later), 0.1);
}

// Three events at each pixel of a bright square's left edge at t0, into the patches of the
// features born on its corners; before them, from t = 0, background events outside the patches
// at `rate` per pixel and second (over the whole image). The events the patches received.
std::uint64_t patchEventsAfterBackground(bool skip, double rate, Timestamp t0) {
  TrackerConfig cfg;
  cfg.first_event_skip = skip;
  cfg.batch_size = cfg.min_batch_size = 1000;  // no solve: the patches stay where they were born
  EventTracker t(64, 48, cfg);
  ImageF img(64, 48, 0.5f);
  for (int y = 16; y < 32; ++y)
    for (int x = 24; x < 40; ++x) img.at(x, y) = 0.9f;
  t.addFrame(0, img);
  EXPECT_GT(t.features().size(), 0u);
  std::vector<Event> ev;
  ev.push_back({0, std::uint16_t(0), std::uint16_t(0), std::int8_t(1)});  // the stream starts
  const int n_bg = int(rate * 64 * 48 * 1e-9 * double(t0));
  for (int k = 1; k < n_bg; ++k)  // rows 0-2: more than a half patch from the corners (y >= 16)
    ev.push_back({Timestamp(double(t0) * k / n_bg), std::uint16_t(k % 64), std::uint16_t((k / 64) % 3),
                  std::int8_t(k % 2 ? 1 : -1)});
  for (int k = 0; k < 3; ++k)
    for (int y = 16; y < 32; ++y)
      ev.push_back({t0 + Timestamp(100 * (16 * k + y)), std::uint16_t(24), std::uint16_t(y), std::int8_t(1)});
  t.addEvents(ev);
  EXPECT_EQ(t.stats().events, ev.size());
  return t.stats().patch_events;
}

TEST(EventTracker, SkipsAPixelsFirstEventAfterASilenceOnlyWhenTheSceneRested) {
  const Timestamp t0 = 600'000'000;  // the pixels were silent 0.6 s, more than first_event_silence_s
  const std::uint64_t all = patchEventsAfterBackground(false, 0, t0);
  ASSERT_GT(all, 0u);
  // The scene at rest before t0 (no event): the first of each pixel's three events is skipped.
  EXPECT_EQ(3 * patchEventsAfterBackground(true, 0, t0), 2 * all);
  // The scene moving (2 events per pixel and second): every event is used.
  EXPECT_EQ(patchEventsAfterBackground(true, 2, t0), all);
  // Silent for less than first_event_silence_s: used.
  EXPECT_EQ(patchEventsAfterBackground(true, 0, 400'000'000), patchEventsAfterBackground(false, 0, 400'000'000));
}

TEST(EventTracker, RejectsAnInvalidFirstEventSkipSettingByName) {
  TrackerConfig cfg;
  cfg.first_event_silence_s = 0;
  try {
    EventTracker t(64, 48, cfg);
    FAIL() << "accepted first_event_silence_s 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("first_event_silence_s"), std::string::npos) << e.what();
  }
  cfg.first_event_silence_s = 0.5;
  cfg.first_event_rest_rate_hz = std::nan("");
  EXPECT_THROW(EventTracker(64, 48, cfg), std::invalid_argument);
  cfg.first_event_skip = false;  // unused settings are not checked
  EXPECT_NO_THROW(EventTracker(64, 48, cfg));
}

// Mean error along the motion of a texture moving at speed_px_s along (1, 0.6), over each
// track's observations after its second (the birth solves are scored elsewhere).
double alongMotionError(double contrast, double speed_px_s, const TrackerConfig& base) {
  Scenario s = baseScenario();
  s.gen.contrast = contrast;
  if (speed_px_s > 150) s.gen.dt_ns = 100'000;  // keep the motion per sample below 0.1 px
  const Eigen::Vector2d dir = Eigen::Vector2d(1, 0.6).normalized();
  s.motion.velocity_px_s = speed_px_s * dir;
  TrackerConfig cfg = base;
  cfg.contrast_hint = contrast;
  const auto r = runScenario(s, cfg);
  std::map<std::int64_t, int> seen;
  double along = 0;
  int n = 0;
  for (const auto& u : r.updates) {
    if (seen[u.feature_id]++ < 2) continue;
    const FeatureState& b = r.births.at(u.feature_id);
    const Eigen::Vector2d e =
        u.pixel - s.motion.textureToImage(s.motion.imageToTexture(b.birth_pixel, b.birth_t_ns), u.t_ns);
    if (e.norm() > 3) continue;  // a track on another point
    along += e.dot(dir);
    ++n;
  }
  EXPECT_GT(n, 1000) << "C " << contrast << " speed " << speed_px_s;
  return n ? along / n : 0;
}

// The known bias of the event observations (README section 2): they trail the scene along the
// motion by a distance that follows the contrast threshold C, not the speed (the threshold's
// dead band after every turn of a pixel's intensity), and that a solver run to convergence
// keeps (so it is not the LM's warm start either).
TEST(EventTracker, TrailsTheMotionByADistanceThatFollowsTheContrastThresholdNotTheSpeed) {
  const TrackerConfig cfg = baseConfig();
  const double slow = alongMotionError(0.1, 20, cfg), fast = alongMotionError(0.1, 300, cfg);
  const double high_c = alongMotionError(0.4, 100, cfg);
  TrackerConfig converged = cfg;
  converged.solver_options.max_iterations = 30;
  converged.solver_options.step_tol_px = 1e-6;
  converged.solver_options.angle_tol = 1e-7;
  converged.solver_options.cost_tol = 1e-12;
  converged.linear_options.max_iterations = 50;
  const double high_c_converged = alongMotionError(0.4, 100, converged);
  std::printf("along-motion error, px: C 0.1 at 20 px/s %+.3f, at 300 px/s %+.3f; C 0.4 at 100 px/s "
              "%+.3f, converged %+.3f\n", slow, fast, high_c, high_c_converged);
  EXPECT_LT(slow, -0.1);                     // it trails ...
  EXPECT_LT(std::abs(fast - slow), 0.03);    // ... by the same distance at 15x the speed ...
  EXPECT_LT(high_c, 2.5 * std::min(slow, fast));  // ... about 3x farther at 4x the threshold ...
  EXPECT_LT(std::abs(high_c_converged - high_c), 0.01);  // ... and a converged solve keeps it
}

// Constant speed along a fixed direction: a pixel fires only once its log intensity has moved
// by C past the last extremum it saw, so the event pattern trails the scene by ~1.5 C px on
// this texture (0.31 px at C = 0.2, at any speed). The emitted position is corrected by the lag
// the template predicts: along the motion it is within 0.1 px of the truth, across it unbiased.
// Unclamped here, to test the prediction; the default clamp (0.15 px) has its own test below.
TEST(EventTracker, EmitsPositionsThatDoNotTrailTheMotionAtConstantSpeed) {
  Scenario s = baseScenario();
  const Eigen::Vector2d dir = Eigen::Vector2d(1, 0.6).normalized();
  s.motion.velocity_px_s = 100 * dir;
  TrackerConfig cfg = baseConfig();
  cfg.threshold_lag_contrast = s.gen.contrast;
  cfg.threshold_lag_max_px = 0;
  const auto r = runScenario(s, cfg);
  std::map<std::int64_t, int> seen;
  double along = 0, cross = 0;
  int n = 0;
  for (const auto& u : r.updates) {
    if (seen[u.feature_id]++ < 2) continue;  // the birth solves are scored elsewhere
    const FeatureState& b = r.births.at(u.feature_id);
    const Eigen::Vector2d gt = s.motion.textureToImage(s.motion.imageToTexture(b.birth_pixel, b.birth_t_ns), u.t_ns);
    const Eigen::Vector2d e = u.pixel - gt;
    if (e.norm() > 3) continue;  // a track on another point
    along += e.dot(dir);
    cross += e.y() * dir.x() - e.x() * dir.y();
    ++n;
  }
  ASSERT_GT(n, 10000);
  EXPECT_LT(std::abs(along / n), 0.1) << "along " << along / n;
  EXPECT_LT(std::abs(cross / n), 0.03) << "cross " << cross / n;
}

// The lag lead is clamped to threshold_lag_max_px: at C = 0.4 the template predicts ~0.55 px on
// every patch, so a 0.15 px clamp moves every observation forward by exactly 0.15 px.
TEST(EventTracker, ClampsTheLeadToTheThresholdLagMaximum) {
  TrackerConfig cfg = baseConfig();
  const double none = alongMotionError(0.4, 100, cfg);
  cfg.threshold_lag_contrast = 0.4;
  cfg.threshold_lag_max_px = 0.15;
  const double clamped = alongMotionError(0.4, 100, cfg);
  cfg.threshold_lag_max_px = 0;
  const double full = alongMotionError(0.4, 100, cfg);
  EXPECT_GT(clamped - none, 0.13) << "none " << none << " clamped " << clamped;
  EXPECT_LT(clamped - none, 0.1501) << "none " << none << " clamped " << clamped;
  EXPECT_GT(full - none, 0.3) << "none " << none << " full " << full;
}

// The lag lead is computed once per cached linear model (at the flow angle of the model's first
// emitted update) and each update is led by it along its own flow angle: on a translation (theta
// stays near 0, so a feature's model is rarely rebuilt) the lag lead (led minus unled position; the
// solves are the same) points along the update's flow angle and keeps its length bit for bit
// from one update of a feature to the next, but for the few rebuilds.
TEST(EventTracker, LeadsByOneLagPerCachedModelAlongEachUpdatesFlowAngle) {
  Scenario s = baseScenario();
  s.motion.velocity_px_s = Eigen::Vector2d(40, 25);
  s.duration_ns = 200'000'000;
  TrackerConfig off = baseConfig();
  TrackerConfig on = off;
  on.threshold_lag_contrast = s.gen.contrast;
  on.threshold_lag_max_px = 0;
  const auto r0 = runScenario(s, off);
  const auto r1 = runScenario(s, on);
  ASSERT_EQ(r1.updates.size(), r0.updates.size());
  ASSERT_GT(r0.updates.size(), 1000u);
  std::map<std::int64_t, double> prev;  // per feature: |lead| of its last update
  int led = 0, pairs = 0, same = 0;
  for (size_t i = 0; i < r0.updates.size(); ++i) {
    const TrackUpdate &u0 = r0.updates[i], &u1 = r1.updates[i];
    ASSERT_EQ(u1.feature_id, u0.feature_id) << i;
    ASSERT_EQ(u1.t_ns, u0.t_ns) << i;
    const Eigen::Vector2d lead = u1.pixel - u0.pixel;
    const double len = lead.norm();
    if (len > 1e-6) {  // along +-(cos phi, sin phi): theta ~ 0 here
      ++led;
      const Eigen::Vector2d v(std::cos(double(u1.flow_angle)), std::sin(double(u1.flow_angle)));
      EXPECT_GT(std::abs(lead.dot(v)) / len, 0.99) << i;
    }
    auto it = prev.find(u0.feature_id);
    if (it != prev.end()) {
      ++pairs;
      if (std::abs(len - it->second) < 1e-9) ++same;  // the rounding of the pixel difference
    }
    prev[u0.feature_id] = len;
  }
  EXPECT_GT(led, int(r0.updates.size() / 2));
  EXPECT_GT(same, int(0.9 * pairs)) << same << " of " << pairs;
  EXPECT_LT(same, pairs);  // some models are rebuilt, and their lag is computed anew
}

TEST(EventTracker, RejectsAnInvalidThresholdLagSettingByName) {
  TrackerConfig cfg;
  cfg.threshold_lag_contrast = -0.2;
  try {
    EventTracker t(64, 48, cfg);
    FAIL() << "accepted a negative threshold_lag_contrast";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("threshold_lag_contrast"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-0.2"), std::string::npos) << e.what();
  }
  cfg.threshold_lag_contrast = std::nan("");
  EXPECT_THROW(EventTracker(64, 48, cfg), std::invalid_argument);
  cfg.threshold_lag_contrast = 0.3;
  cfg.threshold_lag_max_px = -0.1;
  EXPECT_THROW(EventTracker(64, 48, cfg), std::invalid_argument);
}

TEST(EventTracker, FollowsRotationAndTranslation) {
  Scenario s = baseScenario();
  s.motion.velocity_px_s = Eigen::Vector2d(20, -10);
  s.motion.omega_rad_s = 0.6;  // 14 degrees over the sequence
  s.motion.center = Eigen::Vector2d(80, 60);
  const auto r = runScenario(s, baseConfig());
  const Summary sum = summarize(r);
  EXPECT_GT(sum.long_tracks, 30);
  EXPECT_LT(sum.mean_err, 0.5);
  EXPECT_GE(sum.good_long_tracks, int(0.8 * sum.long_tracks));
}

TEST(EventTracker, LosesFeaturesWhenTextureChanges) {
  Scenario s = baseScenario();
  s.motion.velocity_px_s = Eigen::Vector2d(30, 0);
  SyntheticTexture tex(s.texture);
  SyntheticTexture::Config other_cfg = s.texture;
  other_cfg.seed = 99;
  SyntheticTexture other(other_cfg);
  PlanarMotion other_motion;
  other_motion.velocity_px_s = Eigen::Vector2d(-20, 35);
  const Timestamp t_change = 200'000'000;
  const PlanarMotion m = s.motion;
  // From t_change on, the right part (x >= 90) shows another texture moving another way.
  IntensityFn fn = [&, m](double x, double y, Timestamp t) {
    if (t >= t_change && x >= 90) {
      const Eigen::Vector2d X = other_motion.imageToTexture(Eigen::Vector2d(x, y), t);
      return other.sample(X.x(), X.y());
    }
    const Eigen::Vector2d X = m.imageToTexture(Eigen::Vector2d(x, y), t);
    return tex.sample(X.x(), X.y());
  };
  TrackerConfig cfg = baseConfig();
  cfg.min_corners = 0;  // no re-detection: follow the first-frame features only
  // With batches spanning ~0.6 px (contrast_hint = C) good tracks mostly score 0.8-0.95 while
  // a patch showing the new texture still scores 0.6-0.75 (the change burst correlates with
  // the old template), so rpg_eklt's 0.6 keeps about 2/3 of them (measured): use 0.7 here.
  cfg.quality_threshold = 0.7;
  // The event-side quality criterion alone (the frame verification would drop these features
  // at the next frame too, as FrameMismatch: test_frame_align.cpp).
  cfg.verify.enabled = false;
  const auto r = runScenario(s, cfg, fn);
  // Position of each feature just before the change.
  std::map<std::int64_t, Eigen::Vector2d> before;
  std::map<std::int64_t, Timestamp> last_obs;
  for (const auto& u : r.updates) {
    if (u.trigger_t_ns < t_change && u.trigger_t_ns > t_change - 20'000'000)
      before[u.feature_id] = u.pixel;
    last_obs[u.feature_id] = u.trigger_t_ns;
  }
  std::map<std::int64_t, LostFeature> lost;
  for (const auto& l : r.lost) lost[l.feature_id] = l;
  for (const auto& [id, l] : lost)
    if (l.t_ns < t_change) before.erase(id);
  int inside = 0, inside_lost = 0, outside = 0, outside_kept = 0;
  for (const auto& [id, p] : before) {
    if (p.x() > 90 + 13) {  // whole patch in the changed area
      ++inside;
      if (lost.count(id) && lost[id].reason == LossReason::LowQuality &&
          lost[id].t_ns < t_change + 60'000'000)
        ++inside_lost;
    } else if (p.x() < 45) {  // far from the change even after moving right 6 px
      ++outside;
      if (!lost.count(id) || lost[id].t_ns > s.duration_ns - 50'000'000) ++outside_kept;
    }
  }
  ASSERT_GE(inside, 4);
  ASSERT_GE(outside, 5);
  EXPECT_GE(inside_lost, int(0.9 * inside)) << inside_lost << " of " << inside;
  EXPECT_GE(outside_kept, int(0.8 * outside)) << outside_kept << " of " << outside;
}

TEST(EventTracker, RaisesTheQuadrantShiftLimitWithTheTrackSpeed) {
  FrameVerifyConfig vc;
  EXPECT_DOUBLE_EQ(quadrantShiftLimit(vc, 0), vc.max_quadrant_shift_px);
  // 400 px/s (the simulated shake's fastest seconds): 0.3 + 0.002 * 400 = 1.1 px.
  EXPECT_NEAR(quadrantShiftLimit(vc, 400), 1.1, 1e-12);
  vc.quadrant_shift_per_speed_s = 0;
  EXPECT_DOUBLE_EQ(quadrantShiftLimit(vc, 400), vc.max_quadrant_shift_px);
}

TEST(EventTracker, RejectsANegativeQuadrantShiftPerSpeed) {
  TrackerConfig cfg = baseConfig();
  cfg.verify.quadrant_shift_per_speed_s = -0.001;
  try {
    EventTracker t(64, 48, cfg);
    FAIL() << "accepted a negative quadrant_shift_per_speed_s";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("quadrant_shift_per_speed_s"), std::string::npos) << e.what();
  }
}

TEST(EventTracker, OutputIndependentOfThreadsAndChunking) {
  Scenario s = baseScenario();
  s.motion.velocity_px_s = Eigen::Vector2d(-35, 20);
  s.duration_ns = 200'000'000;
  TrackerConfig c1 = baseConfig();
  c1.threshold_lag_contrast = s.gen.contrast;  // the lag's per-feature cache too
  TrackerConfig c2 = c1;
  c2.num_threads = 2;
  c2.chunk_events = 777;
  TrackerConfig c3 = c1;
  c3.num_threads = 3;
  const auto r1 = runScenario(s, c1);
  const auto r2 = runScenario(s, c2, nullptr, 1234);
  const auto r3 = runScenario(s, c3, nullptr, 999);
  ASSERT_GT(r1.updates.size(), 1000u);
  for (const auto* r : {&r2, &r3}) {
    ASSERT_EQ(r->updates.size(), r1.updates.size());
    for (size_t i = 0; i < r1.updates.size(); ++i) {
      ASSERT_EQ(r->updates[i].feature_id, r1.updates[i].feature_id) << i;
      ASSERT_EQ(r->updates[i].t_ns, r1.updates[i].t_ns) << i;
      ASSERT_EQ(r->updates[i].pixel, r1.updates[i].pixel) << i;
    }
    ASSERT_EQ(r->lost.size(), r1.lost.size());
  }
}

TEST(EventTracker, MemoryStaysBoundedOnLongStream) {
  Scenario s = baseScenario();
  s.motion.velocity_px_s = Eigen::Vector2d(60, 20);  // features leave the image: re-detection
  s.duration_ns = 1'500'000'000;
  s.gen.dt_ns = 1'000'000;
  TrackerConfig cfg = baseConfig();
  cfg.max_corners = 40;
  cfg.min_corners = 30;
  SyntheticTexture tex(s.texture);
  SyntheticEventGenerator gen(s.gen, movingTexture(tex, s.motion));
  EventTracker tracker(s.gen.width, s.gen.height, cfg);
  gen.reset(0);
  std::vector<Event> ev;
  size_t max_buf = 0, max_tmpl = 0, max_alive = 0;
  for (Timestamp tf = 0; tf < s.duration_ns; tf += 50'000'000) {
    tracker.addFrame(tf, gen.render(tf));
    ev.clear();
    gen.advance(tf + 50'000'000, &ev);
    tracker.addEvents(ev);
    tracker.takeUpdates();
    tracker.takeLost();
    max_buf = std::max(max_buf, tracker.bufferedEvents());
    max_tmpl = std::max(max_tmpl, tracker.numTemplates());
    max_alive = std::max(max_alive, tracker.numAlive());
  }
  const TrackerStats& st = tracker.stats();
  EXPECT_GT(st.born, 3u * cfg.max_corners / 2);  // several generations of features
  EXPECT_LE(max_alive, size_t(cfg.max_corners));
  EXPECT_LE(max_buf, size_t(cfg.max_corners) * cfg.batch_size);
  EXPECT_GT(max_buf, 0u);
  // A template lives only while a feature born on it is alive: far fewer than 30 frames.
  EXPECT_LE(max_tmpl, 15u);
  EXPECT_LT(tracker.templateBytes(), 16u * 160 * 120 * 2 * sizeof(float));
  for (const auto& f : tracker.features()) tracker.killFeature(f.feature_id, s.duration_ns);
  EXPECT_EQ(tracker.numAlive(), 0u);
  EXPECT_EQ(tracker.bufferedEvents(), 0u);
  EXPECT_EQ(tracker.numTemplates(), 0u);
  const auto lost = tracker.takeLost();
  ASSERT_FALSE(lost.empty());
  EXPECT_EQ(lost.back().reason, LossReason::Killed);
}

TEST(EventTracker, TracksAFeatureOnThePartOfItsPatchInsideTheImage) {
  Scenario s = baseScenario();
  s.motion.velocity_px_s = Eigen::Vector2d(60, 0);  // features run into the right border
  s.duration_ns = 600'000'000;
  const int half = baseConfig().patch_size / 2;
  const double full_limit = s.gen.width - 1 - half;  // the centre where the patch touches it
  auto borderStats = [&](const TrackerConfig& cfg, int* n_border, double* err_border) {
    const auto r = runScenario(s, cfg);
    *n_border = 0;
    double sum = 0;
    for (const auto& u : r.updates) {
      if (u.pixel.x() <= full_limit) continue;
      const FeatureState& b = r.births.at(u.feature_id);
      const Eigen::Vector2d X = s.motion.imageToTexture(b.birth_pixel, b.birth_t_ns);
      sum += (u.pixel - s.motion.textureToImage(X, u.t_ns)).norm();
      ++*n_border;
    }
    *err_border = *n_border ? sum / *n_border : 0;
  };
  TrackerConfig cfg = baseConfig();
  int n = 0;
  double err = 0;
  borderStats(cfg, &n, &err);
  EXPECT_GT(n, 200) << "observations with the patch clipped by the border";
  EXPECT_LT(err, 0.5) << "their mean error, px";
  cfg.border_margin_px = half;  // the whole patch inside: none there
  borderStats(cfg, &n, &err);
  EXPECT_EQ(n, 0);
}

// The texture slides left by up to 45 px and back, so the features near the left border leave
// the image and come back into view.
struct ShuttleRun {
  std::vector<TrackUpdate> updates;
  std::vector<LostFeature> lost;
  std::map<std::int64_t, FeatureState> births;
  TrackerStats stats;
};
double shuttleOffset(Timestamp t) { return -45.0 * std::sin(3.14159265358979 * double(t) / 1.2e9); }

// roll_rad: the image also turns about its centre by up to this angle, one turn there and back
// while the texture slides out (a corner returns at the opposite angle to its loss).
ShuttleRun runShuttle(const TrackerConfig& cfg, int event_slice = 100000, double roll_rad = 0) {
  Scenario s = baseScenario();
  SyntheticTexture tex(s.texture);
  const double cx = 0.5 * s.gen.width, cy = 0.5 * s.gen.height;
  const IntensityFn fn = [&tex, roll_rad, cx, cy](double x, double y, Timestamp t) {
    const double a = roll_rad * std::sin(2 * 3.14159265358979 * double(t) / 1.2e9);
    const double xr = cx + std::cos(a) * (x - cx) + std::sin(a) * (y - cy);
    const double yr = cy - std::sin(a) * (x - cx) + std::cos(a) * (y - cy);
    return tex.sample(xr - shuttleOffset(t) + 30, yr + 10);
  };
  SyntheticEventGenerator gen(s.gen, fn);
  EventTracker tracker(s.gen.width, s.gen.height, cfg);
  gen.reset(0);
  ShuttleRun out;
  std::vector<Event> ev;
  for (Timestamp tf = 0; tf < 1'200'000'000; tf += 50'000'000) {
    tracker.addFrame(tf, gen.render(tf));
    for (const auto& f : tracker.features()) out.births.try_emplace(f.feature_id, f);
    ev.clear();
    gen.advance(tf + 50'000'000, &ev);
    for (size_t i = 0; i < ev.size(); i += size_t(event_slice))
      tracker.addEvents(ev.data() + i, std::min(ev.size() - i, size_t(event_slice)));
    for (auto& u : tracker.takeUpdates()) out.updates.push_back(u);
    for (auto& l : tracker.takeLost()) out.lost.push_back(l);
  }
  out.stats = tracker.stats();
  return out;
}

TEST(EventTracker, ContinuesATrackUnderItsIdWhenItsCornerComesBackIntoView) {
  const ShuttleRun r = runShuttle(baseConfig());
  std::map<std::int64_t, Timestamp> lost_at;
  for (const auto& l : r.lost) lost_at.try_emplace(l.feature_id, l.t_ns);
  // Observations of an id after its first loss, and their error against the point it was
  // born on (a revival onto another point would be far off).
  std::set<std::int64_t> returned;
  int n_after = 0, far_off = 0;
  for (const auto& u : r.updates) {
    const auto it = lost_at.find(u.feature_id);
    if (it == lost_at.end() || u.t_ns <= it->second) continue;
    returned.insert(u.feature_id);
    const FeatureState& b = r.births.at(u.feature_id);
    const double X = b.birth_pixel.x() - shuttleOffset(b.birth_t_ns);
    const Eigen::Vector2d gt(X + shuttleOffset(u.t_ns), b.birth_pixel.y());
    ++n_after;
    far_off += (u.pixel - gt).norm() > 3 ? 1 : 0;
  }
  EXPECT_GT(r.stats.revived, 3u);
  EXPECT_GE(returned.size(), 3u) << "ids observed again after they were lost";
  EXPECT_GT(n_after, 100);
  EXPECT_LE(far_off, n_after / 50) << "observations of revived ids more than 3 px off";
  TrackerConfig off = baseConfig();
  off.reid.enabled = false;
  EXPECT_EQ(runShuttle(off).stats.revived, 0u);
}

TEST(EventTracker, CountsTheBankedTracksThatExpireByTheFurthestSearchStepTheyReached) {
  // Kept 0.3 s only, the tracks that left at the left border expire while the texture still
  // moves them away. The texture translates, so their motion is always known: they expire after
  // the prediction, searched on every frame (fewer than min_corners alive).
  TrackerConfig cfg = baseConfig();
  cfg.reid.keep_s = 0.3;
  const ShuttleRun r = runShuttle(cfg);
  std::uint64_t expired = 0;
  std::string counts;
  for (size_t k = 0; k < r.stats.reid_expired.size(); ++k) {
    expired += r.stats.reid_expired[k];
    counts += std::string(reidStageName(ReidStage(k))) + " " + std::to_string(r.stats.reid_expired[k]) + "; ";
  }
  EXPECT_GT(r.stats.banked, 3u);
  EXPECT_GT(expired, 3u) << counts;
  EXPECT_LE(r.stats.revived + expired, r.stats.banked);
  EXPECT_EQ(r.stats.reid_expired[size_t(ReidStage::NotSearched)], 0u) << counts;
  EXPECT_EQ(r.stats.reid_expired[size_t(ReidStage::FewCommonTracks)], 0u) << counts;
  EXPECT_EQ(r.stats.reid_expired[size_t(ReidStage::MotionDisagrees)], 0u) << counts;
  EXPECT_STREQ(reidStageName(ReidStage::PredictedOutside), "predicted_outside");
}

TEST(EventTracker, FindsMoreReturningCornersWithinTwentyPixelsThanTenWhenTheImageAlsoRolls) {
  // A roll about the image centre moves a corner near the border away from the median
  // translation of the tracks in view: the prediction of a lost track is off where it comes
  // back (it returns at the opposite angle, 0.24 rad from its loss: ~10-20 px 40-80 px from the
  // centre). The default 20 px finds some of them, 10 px none.
  const double roll = 0.12;
  TrackerConfig narrow = baseConfig();
  narrow.reid.search_radius_px = 10;
  const TrackerConfig wide = baseConfig();
  ASSERT_EQ(wide.reid.search_radius_px, 20);
  const ShuttleRun rn = runShuttle(narrow, 100000, roll);
  const ShuttleRun rw = runShuttle(wide, 100000, roll);
  EXPECT_EQ(rn.stats.revived, 0u);
  EXPECT_GE(rw.stats.revived, 2u);
  // The revived ids follow the texture point they were born on (the inverse of the roll and
  // slide of runShuttle's intensity function).
  const Scenario sc = baseScenario();
  const double cx = 0.5 * sc.gen.width, cy = 0.5 * sc.gen.height;
  const auto angle = [&](Timestamp t) { return roll * std::sin(2 * 3.14159265358979 * double(t) / 1.2e9); };
  const auto toTexture = [&](const Eigen::Vector2d& p, Timestamp t) {
    const double a = angle(t), dx = p.x() - cx, dy = p.y() - cy;
    return Eigen::Vector2d(cx + std::cos(a) * dx + std::sin(a) * dy - shuttleOffset(t),
                           cy - std::sin(a) * dx + std::cos(a) * dy);
  };
  const auto toImage = [&](const Eigen::Vector2d& q, Timestamp t) {
    const double a = angle(t), qx = q.x() + shuttleOffset(t) - cx, qy = q.y() - cy;
    return Eigen::Vector2d(cx + std::cos(a) * qx - std::sin(a) * qy, cy + std::sin(a) * qx + std::cos(a) * qy);
  };
  std::map<std::int64_t, Timestamp> lost_at;
  for (const auto& l : rw.lost) lost_at.try_emplace(l.feature_id, l.t_ns);
  int n_after = 0, far_off = 0;
  for (const auto& u : rw.updates) {
    const auto it = lost_at.find(u.feature_id);
    if (it == lost_at.end() || u.t_ns <= it->second) continue;
    const FeatureState& b = rw.births.at(u.feature_id);
    ++n_after;
    far_off += (u.pixel - toImage(toTexture(b.birth_pixel, b.birth_t_ns), u.t_ns)).norm() > 3 ? 1 : 0;
  }
  EXPECT_GT(n_after, 20);
  EXPECT_LE(far_off, n_after / 50) << "observations of revived ids more than 3 px off";
}

TEST(EventTracker, ReidentificationGivesTheSameTracksForAnyThreadCountAndChunking) {
  const ShuttleRun r1 = runShuttle(baseConfig());
  ASSERT_GT(r1.stats.revived, 0u);
  TrackerConfig c2 = baseConfig();
  c2.num_threads = 2;
  c2.chunk_events = 777;
  const ShuttleRun r2 = runShuttle(c2, 1234);
  ASSERT_EQ(r2.stats.revived, r1.stats.revived);
  ASSERT_EQ(r2.updates.size(), r1.updates.size());
  for (size_t i = 0; i < r1.updates.size(); ++i) {
    ASSERT_EQ(r2.updates[i].feature_id, r1.updates[i].feature_id) << i;
    ASSERT_EQ(r2.updates[i].pixel, r1.updates[i].pixel) << i;
  }
}

TEST(EventTracker, RejectsInvalidBorderAndReidentificationSettingsByName) {
  const auto expectRejected = [](const TrackerConfig& cfg, const std::string& name) {
    try {
      EventTracker t(64, 48, cfg);
      ADD_FAILURE() << "accepted an invalid " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  TrackerConfig c = baseConfig();
  c.border_margin_px = -1;
  expectRejected(c, "border_margin_px");
  c = baseConfig();
  c.min_patch_fraction = 0;
  expectRejected(c, "min_patch_fraction");
  c = baseConfig();
  c.min_patch_fraction = std::nan("");
  expectRejected(c, "min_patch_fraction");
  c = baseConfig();
  c.reid.min_ncc = 1.5;
  expectRejected(c, "min_ncc");
  c = baseConfig();
  c.reid.max_ratio = 0;
  expectRejected(c, "max_ratio");
  c = baseConfig();
  c.reid.search_radius_px = -3;
  expectRejected(c, "search_radius_px");
}

TEST(EventTracker, RejectsBadInput) {
  TrackerConfig cfg;
  EXPECT_THROW(EventTracker(0, 10, cfg), std::invalid_argument);
  cfg.patch_size = 24;
  EXPECT_THROW(EventTracker(100, 100, cfg), std::invalid_argument);
  cfg = TrackerConfig{};
  EventTracker tr(100, 80, cfg);
  EXPECT_THROW(tr.addFrame(0, ImageF(90, 80, 0.5f)), std::invalid_argument);
  std::vector<Event> ev(2);
  ev[0].t_ns = 10;
  ev[1].t_ns = 5;
  EXPECT_THROW(tr.addEvents(ev), std::invalid_argument);
  ev[1].t_ns = 20;
  ev[1].x = 100;
  EXPECT_THROW(tr.addEvents(ev), std::invalid_argument);
  // A flat frame has no corners.
  tr.addFrame(0, ImageF(100, 80, 0.5f));
  EXPECT_EQ(tr.numAlive(), 0u);
}

TEST(EventTracker, FrameVerificationOnTheWorkerThreadsGivesTheSameTracksAndStatsForAnyThreadCount) {
  Scenario s = baseScenario();
  s.motion.velocity_px_s = Eigen::Vector2d(45, -25);
  s.duration_ns = 600'000'000;
  SyntheticTexture tex(s.texture);
  struct Out {
    std::vector<TrackUpdate> updates;
    std::vector<LostFeature> lost;
    TrackerStats stats;
    std::vector<FrameCheck> checks;
  };
  auto run = [&](int threads) {
    TrackerConfig cfg = baseConfig();
    cfg.num_threads = threads;
    cfg.verify.record_checks = true;
    SyntheticEventGenerator gen(s.gen, movingTexture(tex, s.motion));
    EventTracker tracker(s.gen.width, s.gen.height, cfg);
    gen.reset(0);
    Out out;
    std::vector<Event> ev;
    for (Timestamp tf = 0; tf < s.duration_ns; tf += 50'000'000) {
      tracker.addFrame(tf, gen.render(tf));
      ev.clear();
      gen.advance(tf + 50'000'000, &ev);
      tracker.addEvents(ev);
      for (auto& u : tracker.takeUpdates()) out.updates.push_back(u);
      for (auto& l : tracker.takeLost()) out.lost.push_back(l);
    }
    out.stats = tracker.stats();
    out.checks = tracker.frameChecks();
    return out;
  };
  const Out r1 = run(1);
  ASSERT_TRUE(baseConfig().verify.enabled);
  ASSERT_GT(r1.stats.frame_checks, 50u);  // the frames verified features
  ASSERT_GT(r1.updates.size(), 1000u);
  for (int threads : {2, 3}) {
    const Out r = run(threads);
    ASSERT_EQ(r.updates.size(), r1.updates.size()) << threads;
    for (size_t i = 0; i < r1.updates.size(); ++i) {
      ASSERT_EQ(r.updates[i].feature_id, r1.updates[i].feature_id) << i;
      ASSERT_EQ(r.updates[i].pixel, r1.updates[i].pixel) << i;
    }
    ASSERT_EQ(r.lost.size(), r1.lost.size());
    for (size_t i = 0; i < r1.lost.size(); ++i) {
      EXPECT_EQ(r.lost[i].feature_id, r1.lost[i].feature_id) << i;
      EXPECT_EQ(r.lost[i].reason, r1.lost[i].reason) << i;
    }
    EXPECT_EQ(r.stats.frame_checks, r1.stats.frame_checks);
    EXPECT_EQ(r.stats.frame_dropped_ncc, r1.stats.frame_dropped_ncc);
    EXPECT_EQ(r.stats.frame_dropped_offset, r1.stats.frame_dropped_offset);
    EXPECT_EQ(r.stats.frame_reanchored, r1.stats.frame_reanchored);
    // The recorded checks too, in the same order.
    ASSERT_EQ(r.checks.size(), r1.checks.size());
    for (size_t i = 0; i < r1.checks.size(); ++i) {
      ASSERT_EQ(r.checks[i].feature_id, r1.checks[i].feature_id) << i;
      ASSERT_EQ(r.checks[i].c_aligned, r1.checks[i].c_aligned) << i;
      ASSERT_EQ(r.checks[i].outcome, r1.checks[i].outcome) << i;
    }
    // Summed per worker in worker order: the same terms, rounded in another order.
    EXPECT_DOUBLE_EQ(r.stats.frame_mean_offset_px, r1.stats.frame_mean_offset_px);
  }
}

}  // namespace
}  // namespace gpeio::frontend


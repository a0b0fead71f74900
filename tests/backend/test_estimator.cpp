// End-to-end back-end tests on a synthetic scenario (both twins): accuracy with ground-truth
// and with automatic initialisation, bounded window, IMU gaps and the restart back-off, input
// validation.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <random>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include "backend_scenario.h"
#include "test_support.h"

namespace gpeio {
namespace {

using backend::Method;

struct Errors {
  double pos_rms = 0, rot_rms_deg = 0;
  int n = 0;
};

/// Position NEES of an estimate against a true position, its covariance taken to the world.
double positionNees(const backend::Estimate& e, const Vec3& p_true) {
  const Mat3 R = e.state.T_w_b.rotationMatrix();
  const Mat3 P_w = R * e.pose_cov.topLeftCorner<3, 3>() * R.transpose();
  const Vec3 err = p_true - e.state.T_w_b.translation();
  return err.dot(P_w.ldlt().solve(err));
}

Errors errorsVsTruth(const test::Scenario& sc, const std::vector<backend::Estimate>& est,
                     bool align_first) {
  Errors e;
  if (est.empty()) return e;
  // Optional alignment by the first estimate: yaw and position only (the gauge of an
  // automatic initialisation; roll and pitch are observable and must be estimated).
  SE3d A;
  if (align_first) {
    const SE3d Tg0 = sc.motion.pose(toSeconds(est.front().state.t_ns));
    const SE3d Te0 = est.front().state.T_w_b;
    const Mat3 M = Tg0.rotationMatrix() * Te0.rotationMatrix().transpose();
    const SO3d Rz = SO3d::exp(Vec3(0, 0, std::atan2(M(1, 0), M(0, 0))));
    A = SE3d(Rz, Tg0.translation() - Rz * Te0.translation());
  }
  double sp = 0, sr = 0;
  for (const auto& x : est) {
    const SE3d T_gt = sc.motion.pose(toSeconds(x.state.t_ns));
    const SE3d T = A * x.state.T_w_b;
    sp += (T.translation() - T_gt.translation()).squaredNorm();
    const double r = (T_gt.so3().inverse() * T.so3()).log().norm() * 180 / M_PI;
    sr += r * r;
    ++e.n;
  }
  e.pos_rms = std::sqrt(sp / e.n);
  e.rot_rms_deg = std::sqrt(sr / e.n);
  return e;
}

class EstimatorTwins : public ::testing::TestWithParam<Method> {};

TEST_P(EstimatorTwins, AccurateWithGroundTruthInitialisation) {
  const auto sc = test::makeScenario(GetParam(), 4.0, 0.5, true, 3);
  auto cfg = sc.cfg;
  cfg.init_mode = backend::InitMode::GroundTruth;
  backend::Estimator est(cfg);
  const auto out = test::runScenario(sc, est, true);
  ASSERT_GT(out.size(), 60u);
  const Errors e = errorsVsTruth(sc, out, false);
  RecordProperty("pos_rms_m", std::to_string(e.pos_rms));
  std::cout << backend::methodName(GetParam()) << " GT-init: pos RMS " << e.pos_rms
            << " m, rot RMS " << e.rot_rms_deg << " deg over " << e.n << " knots\n";
  EXPECT_TRUE(est.failures().empty());
  EXPECT_LT(e.pos_rms, 0.02);
  EXPECT_LT(e.rot_rms_deg, 0.5);
  // The window stays bounded.
  EXPECT_LE(est.knots().size(), static_cast<size_t>(cfg.window_knots));
}

TEST_P(EstimatorTwins, InitialisesWithoutGroundTruthOnAMovingStart) {
  const auto sc = test::makeScenario(GetParam(), 5.0, 0.5, true, 5);
  backend::Estimator est(sc.cfg);
  const auto out = test::runScenario(sc, est, false);
  ASSERT_TRUE(est.initialized());
  ASSERT_GT(out.size(), 40u);
  const Errors e = errorsVsTruth(sc, out, true);
  std::cout << backend::methodName(GetParam()) << " auto-init: pos RMS " << e.pos_rms
            << " m, rot RMS " << e.rot_rms_deg << " deg over " << e.n << " knots\n";
  EXPECT_LT(e.pos_rms, 0.1);
  // CT-IMU measured 1.48 deg with the defaults (adaptive Qc, interpolation covariance); 2.06
  // with the paper's fixed Qc.
  EXPECT_LT(e.rot_rms_deg, 2.5);
}

INSTANTIATE_TEST_SUITE_P(Twins, EstimatorTwins, ::testing::Values(Method::CtImu, Method::GpImu),
                         [](const auto& info) {
                           return std::string(info.param == Method::CtImu ? "CtImu" : "GpImu");
                         });

/// Ends the test process with a message if `body` has not returned within `limit_s` (a hang
/// would otherwise hold the suite until CTest's timeout).
void withinSeconds(double limit_s, const std::function<void()>& body) {
  std::atomic<bool> done{false};
  std::thread watchdog([&] {
    const auto t_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
    while (!done && std::chrono::steady_clock::now() < t_end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!done) {
      std::fprintf(stderr, "did not finish within %.0f s: the estimator hangs\n", limit_s);
      std::_Exit(1);
    }
  });
  struct Join {
    std::atomic<bool>& done;
    std::thread& t;
    ~Join() {
      done = true;
      t.join();
    }
  } join{done, watchdog};
  body();
}

/// The scenario's IMU without the samples in (t0_s, t1_s).
void dropImu(test::Scenario& sc, double t0_s, double t1_s) {
  sc.imu.erase(std::remove_if(sc.imu.begin(), sc.imu.end(),
                              [&](const ImuSample& s) {
                                return s.t_ns > fromSeconds(t0_s) && s.t_ns < fromSeconds(t1_s);
                              }),
               sc.imu.end());
}

// One dropped IMU packet (100 ms) in the middle of the data, with seconds of data after it: the
// gap is reported once, at its time, and the window starts again after it, warm from the last
// state (the dead reckoning crosses the gap), so the estimates go on in the same world frame.
// The gap check used to meet the same gap again at the restarted window's first knot, forever.
TEST_P(EstimatorTwins, AnImuGapIsReportedOnceAndTheTrajectoryGoesOnInTheSameWorldFrame) {
  auto sc = test::makeScenario(GetParam(), 6.0, 0.5, true, 13);
  dropImu(sc, 2.0, 2.1);
  sc.cfg.init_mode = backend::InitMode::GroundTruth;
  backend::Estimator est(sc.cfg);
  est.setComputeCovariance(true);
  std::vector<backend::Estimate> out;
  withinSeconds(120, [&] { out = test::runScenario(sc, est, true); });
  ASSERT_EQ(est.failures().size(), 1u);
  const auto& f = est.failures().front();
  EXPECT_NE(f.what.find("IMU gap of 0.1"), std::string::npos) << f.what;
  EXPECT_NE(f.what.find("warm restart"), std::string::npos) << f.what;
  EXPECT_GE(f.t_ns, fromSeconds(2.09));
  EXPECT_LE(f.t_ns, fromSeconds(2.11));
  std::vector<backend::Estimate> after;
  for (const auto& e : out) {
    ASSERT_TRUE(e.state.T_w_b.translation().allFinite());
    if (e.state.t_ns > f.t_ns) after.push_back(e);
  }
  ASSERT_GT(after.size(), 40u) << "no estimates after the gap";
  EXPECT_GE(after.back().state.t_ns, fromSeconds(5.5));
  const Errors e = errorsVsTruth(sc, after, false);  // no alignment: the same world frame
  std::cout << "after the IMU gap: pos RMS " << e.pos_rms << " m, rot RMS " << e.rot_rms_deg
            << " deg over " << e.n << " knots\n";
  // Measured: CT-IMU 0.027 m / 0.95 deg, GP-IMU 0.017 m / 0.35 deg (without the gap 0.007 m /
  // 0.27 deg and 0.006 m / 0.26 deg): the dead reckoning's 1-2 deg tilt error after the gap
  // is inside its prior and the accelerometer takes it out within about 1.5 s.
  EXPECT_LT(e.pos_rms, 0.05);
  EXPECT_LT(e.rot_rms_deg, 1.5);
}

// With the warm restart off the gap still ends in one report and a new initialisation after
// it (a new world frame), never in a loop.
TEST(Estimator, AnImuGapWithoutWarmRestartInitialisesAnewAfterIt) {
  auto sc = test::makeScenario(Method::GpImu, 6.0, 0.5, true, 13);
  dropImu(sc, 2.0, 2.1);
  sc.cfg.warm_restart = 0;
  backend::Estimator est(sc.cfg);
  std::vector<backend::Estimate> out;
  withinSeconds(120, [&] { out = test::runScenario(sc, est, false); });
  ASSERT_EQ(est.failures().size(), 1u);
  EXPECT_NE(est.failures().front().what.find("IMU gap"), std::string::npos);
  EXPECT_EQ(est.failures().front().what.find("warm restart"), std::string::npos);
  int after = 0;
  for (const auto& e : out) after += e.state.t_ns > est.failures().front().t_ns ? 1 : 0;
  EXPECT_GT(after, 20);
}

// Data that keep failing (a 60 ms IMU gap every 0.5 s for 20 s, 40 gaps): the restarts back
// off (each attempt waits twice as long as the last, up to restart_backoff_max_s), so the run
// ends, no restart repeats an earlier one's time, and far fewer restarts than gaps are made.
TEST(Estimator, RestartsBackOffWhenTheDataKeepFailing) {
  auto sc = test::makeScenario(Method::GpImu, 20.0, 0.5, true, 13);
  for (double t = 0.7; t < 20.0; t += 0.5) dropImu(sc, t, t + 0.06);
  sc.cfg.init_mode = backend::InitMode::GroundTruth;
  backend::Estimator est(sc.cfg);
  std::vector<backend::Estimate> out;
  withinSeconds(240, [&] { out = test::runScenario(sc, est, true); });
  const auto& fs = est.failures();
  ASSERT_GE(fs.size(), 2u);
  bool backed_off = false;
  for (size_t i = 0; i < fs.size(); ++i) {
    if (i > 0) {
      EXPECT_GT(fs[i].t_ns, fs[i - 1].t_ns) << fs[i].what;
    }
    backed_off = backed_off || fs[i].what.find("the next attempt waits") != std::string::npos;
  }
  EXPECT_TRUE(backed_off);
  std::cout << fs.size() << " restarts for 39 gaps; last: " << fs.back().what << "\n";
  EXPECT_LE(fs.size(), 20u);
  for (const auto& e : out) ASSERT_TRUE(e.state.T_w_b.translation().allFinite());
}

TEST(Estimator, CtImuAdaptiveQcFollowsAggressiveMotion) {
  // Aggressive analytic motion (about 2.5 rad/s, angular accelerations up to ~7 rad/s^2): its
  // twist PSD is ~1 rad^2/s^3, 20x the fixed Qc = 0.05 I. The fixed prior then fights the IMU
  // factors; the adaptive Qc (max of the fixed one and the IMU's empirical PSD) does not.
  const auto sc = test::makeScenario(Method::CtImu, 4.0, 0.5, true, 11, 1.5);
  Errors e[2];
  for (int adaptive = 0; adaptive < 2; ++adaptive) {
    auto cfg = sc.cfg;
    cfg.init_mode = backend::InitMode::GroundTruth;
    cfg.inertial.wnoa.adaptive.enabled = adaptive == 1;
    backend::Estimator est(cfg);
    const auto out = test::runScenario(sc, est, true);
    ASSERT_GT(out.size(), 60u);
    e[adaptive] = errorsVsTruth(sc, out, false);
    std::cout << "CT-IMU aggressive, adaptive Qc " << adaptive << ": pos RMS " << e[adaptive].pos_rms
              << " m, rot RMS " << e[adaptive].rot_rms_deg << " deg, " << est.failures().size()
              << " failures\n";
  }
  // Measured (both with the default interpolation covariance): adaptive 0.0122 m / 0.27 deg,
  // fixed 0.0346 m / 0.61 deg.
  EXPECT_LT(e[1].pos_rms, 0.02);
  EXPECT_LT(e[1].rot_rms_deg, 0.45);
  EXPECT_LT(e[1].pos_rms, 0.6 * e[0].pos_rms);
  EXPECT_LT(e[1].rot_rms_deg, 0.7 * e[0].rot_rms_deg);
}

TEST(Estimator, SameInputGivesBitIdenticalTrajectory) {
  const auto sc = test::makeScenario(Method::GpImu, 2.0, 0.5, true, 11);
  std::vector<std::vector<backend::Estimate>> runs;
  for (int i = 0; i < 2; ++i) {
    backend::Estimator est(sc.cfg);
    est.setComputeCovariance(true);
    runs.push_back(test::runScenario(sc, est, false));
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  ASSERT_GT(runs[0].size(), 10u);
  for (size_t i = 0; i < runs[0].size(); ++i) {
    const auto &a = runs[0][i], &b = runs[1][i];
    EXPECT_EQ(a.state.t_ns, b.state.t_ns);
    EXPECT_EQ(a.state.T_w_b.translation(), b.state.T_w_b.translation()) << "pose " << i;
    EXPECT_EQ(a.state.T_w_b.quat().coeffs(), b.state.T_w_b.quat().coeffs()) << "pose " << i;
    EXPECT_EQ(a.pose_cov, b.pose_cov) << "covariance " << i;
  }
}

// ct_interp_shared counts a landmark's observations in each interval: with one observation per
// feature and interval (k = 1 everywhere) it must give bit for bit the per-observation output,
// with three it must inflate (a larger pose covariance where the adaptive Qc is large).
TEST(Estimator, CtInterpSharedCountsEachLandmarksObservationsInTheInterval) {
  const auto sc = test::makeScenario(Method::CtImu, 3.0, 0.5, true, 11, 1.5);
  const auto run = [&](int max_obs, bool shared) {
    auto cfg = sc.cfg;
    cfg.init_mode = backend::InitMode::GroundTruth;
    cfg.max_obs_per_interval = max_obs;
    cfg.ct_imu.interp_shared = shared;
    backend::Estimator est(cfg);
    est.setComputeCovariance(true);
    return test::runScenario(sc, est, true);
  };
  const auto one_off = run(1, false), one_on = run(1, true);
  ASSERT_EQ(one_off.size(), one_on.size());
  ASSERT_GT(one_off.size(), 40u);
  for (size_t i = 0; i < one_off.size(); ++i) {
    EXPECT_EQ(one_off[i].state.T_w_b.translation(), one_on[i].state.T_w_b.translation()) << i;
    EXPECT_EQ(one_off[i].pose_cov, one_on[i].pose_cov) << i;
  }
  const auto three_off = run(3, false), three_on = run(3, true);
  ASSERT_EQ(three_off.size(), three_on.size());
  double trace_off = 0, trace_on = 0;
  for (size_t i = 0; i < three_off.size(); ++i) {
    trace_off += three_off[i].pose_cov.bottomRightCorner<3, 3>().trace();
    trace_on += three_on[i].pose_cov.bottomRightCorner<3, 3>().trace();
  }
  std::cout << "CT-IMU aggressive, 3 obs per interval: orientation covariance trace sum "
            << trace_off << " (per observation) against " << trace_on << " (shared)\n";
  EXPECT_GT(trace_on, trace_off);
  const Errors e = errorsVsTruth(sc, three_on, false);
  EXPECT_LT(e.pos_rms, 0.02);
  EXPECT_LT(e.rot_rms_deg, 0.45);
}

TEST(Estimator, ReportsLostVisionAndRestarts) {
  auto sc = test::makeScenario(Method::GpImu, 5.0, 0.5, true, 13);
  // Observations stop after 2 s (e.g. the camera is covered): the IMU alone must not be
  // trusted silently.
  sc.obs.erase(std::remove_if(sc.obs.begin(), sc.obs.end(),
                              [](const FeatureObservation& o) { return o.t_ns > fromSeconds(2.0); }),
               sc.obs.end());
  backend::Estimator est(sc.cfg);
  const auto out = test::runScenario(sc, est, false);
  ASSERT_FALSE(est.failures().empty());
  const auto& f = est.failures().front();
  EXPECT_NE(f.what.find("vision lost"), std::string::npos) << f.what;
  EXPECT_GT(f.t_ns, fromSeconds(2.0));
  EXPECT_LT(f.t_ns, fromSeconds(4.5));
  for (const auto& e : out) {
    EXPECT_TRUE(e.state.T_w_b.translation().allFinite());
    EXPECT_LE(e.state.t_ns, f.t_ns);  // no new estimates without vision to initialise from
  }
}

// No observations from 2 s to 5.5 s (vision is declared lost once the window holds too few
// landmarks for 1 s): the warm restart (default) continues from the
// last state in the same world frame, so the estimates after the gap stay accurate without any
// alignment; a cold restart (warm_restart = false) initialises a new frame (yaw 0 and position 0
// at its first knot), which is far from the ground truth's.
TEST(Estimator, WarmRestartAfterLostVisionKeepsTheWorldFrame) {
  auto sc = test::makeScenario(Method::GpImu, 8.0, 0.5, true, 13);
  sc.obs.erase(std::remove_if(sc.obs.begin(), sc.obs.end(),
                              [](const FeatureObservation& o) {
                                return o.t_ns > fromSeconds(2.0) && o.t_ns < fromSeconds(5.5);
                              }),
               sc.obs.end());
  std::vector<double> after_err;
  for (bool warm : {true, false}) {
    auto cfg = sc.cfg;
    cfg.init_mode = backend::InitMode::GroundTruth;
    cfg.warm_restart = warm ? 1 : 0;
    backend::Estimator est(cfg);
    est.setComputeCovariance(true);
    const auto out = test::runScenario(sc, est, true);
    ASSERT_FALSE(est.failures().empty()) << "warm " << warm;
    const auto& f = est.failures().front();
    EXPECT_NE(f.what.find("vision lost"), std::string::npos) << f.what;
    EXPECT_EQ(f.what.find("warm restart") != std::string::npos, warm) << f.what;
    std::vector<backend::Estimate> after;
    for (const auto& e : out) {
      ASSERT_TRUE(e.state.T_w_b.translation().allFinite());
      if (e.state.t_ns > f.t_ns) after.push_back(e);
    }
    ASSERT_GT(after.size(), 10u) << "warm " << warm << ": no estimates after the restart";
    const Errors e = errorsVsTruth(sc, after, false);
    std::cout << (warm ? "warm" : "cold") << " restart: pos RMS after it " << e.pos_rms
              << " m, rot RMS " << e.rot_rms_deg << " deg over " << e.n << " knots\n";
    after_err.push_back(e.pos_rms);
    if (warm) {
      // What is left is the drift of the 3.5 s without vision before the restart (measured
      // 0.09 m, 0.58 deg); the cold restart's new frame is off by metres.
      EXPECT_LT(e.pos_rms, 0.2);
      EXPECT_LT(e.rot_rms_deg, 1.0);
      // The restart's first-knot prior carries that drift (the lost window's pose covariance
      // plus the dead reckoning's), so the covariances after it cover the error: position
      // and yaw are not re-pinned as a gauge at the restarted pose.
      double nees_pos = 0;
      int n_cov = 0;
      for (const auto& a : after) {
        if (!a.has_covariance) continue;
        nees_pos += positionNees(a, sc.motion.pose(toSeconds(a.state.t_ns)).translation());
        ++n_cov;
      }
      ASSERT_GT(n_cov, 10);
      std::cout << "warm restart: mean position NEES after it " << nees_pos / n_cov << "\n";
      EXPECT_LT(nees_pos / n_cov, 3.0);
    }
  }
  EXPECT_GT(after_err[1], 10 * after_err[0]);
}

// A static start (a hover) cannot tell tilt from the horizontal accelerometer bias, but the
// mean specific force knows their sum: the acceleration the IMU then implies. With the two
// tied (static_sigma_accel, default 0.02 m/s^2) the position sigma of the first second stays
// near the velocity prior's; with independent priors (0) it grew as if the body could
// accelerate by g times the tilt sigma plus the bias sigma (0.28 m/s^2). No vision here: the
// IMU alone, at rest, with a 0.11 m/s^2 horizontal bias that tilts the start by 0.65 deg.
TEST(Estimator, StaticStartTiesTiltToTheAccelerometerBias) {
  auto sc = test::makeScenario(Method::GpImu, 2.0, 0.5, false, 5);
  sc.obs.clear();
  const SO3d R_w_b = SO3d::exp(Vec3(0.1, -0.2, 0.3));
  const Vec3 b_a(0.1, -0.05, 0.03), b_g(0.002, -0.001, 0.001);
  sc.imu.clear();
  for (Timestamp t = 0; t <= fromSeconds(2.1); t += 1'000'000) {
    ImuSample s;
    s.t_ns = t;
    s.accel = R_w_b.inverse() * Vec3(0, 0, 9.81) + b_a;
    s.gyro = b_g;
    sc.imu.push_back(s);
  }
  sc.imu = test::addImuNoise(sc.imu, sc.cfg.inertial.preintegration.noise, 9);
  std::vector<double> sigma_1s;
  for (double tie : {0.02, 0.0}) {
    auto cfg = sc.cfg;
    cfg.static_sigma_accel = tie;
    backend::Estimator est(cfg);
    est.setComputeCovariance(true);
    const auto out = test::runScenario(sc, est, false);
    ASSERT_FALSE(out.empty());
    const Vec3 p0 = out.front().state.T_w_b.translation();
    double sigma = 0, nees = 0;
    int n = 0;
    for (const auto& e : out) {
      const double t = toSeconds(e.state.t_ns - out.front().state.t_ns);
      if (!e.has_covariance || t < 0.9 || t > 1.0) continue;
      sigma = std::sqrt(e.pose_cov.topLeftCorner<3, 3>().trace());  // the trace is frame-free
      nees += positionNees(e, p0);  // the truth does not move
      ++n;
    }
    ASSERT_GT(n, 0) << "tie " << tie;
    std::cout << "static_sigma_accel " << tie << ": position sigma at 1 s " << sigma
              << " m, mean NEES over 0.9-1 s " << nees / n << "\n";
    sigma_1s.push_back(sigma);
    EXPECT_LT(nees / n, 11.3) << "tie " << tie;  // 3 dof, 99 %
  }
  EXPECT_LT(sigma_1s[0], 0.5 * sigma_1s[1]);
}

// Solving every 4 knots (the default) and at every knot: each knot gets exactly one estimate,
// at the same times, with a covariance, and both are accurate; the GP-IMU factor that also
// optimises the bias (gp_visual_bias_jacobian) is as accurate as the fixed-bias default.
TEST(Estimator, SolveCadenceAndBiasBlockGiveTheSameKnotsAndAccuracy) {
  const auto sc = test::makeScenario(Method::GpImu, 3.0, 0.5, true, 3);
  std::vector<std::vector<backend::Estimate>> outs;
  std::vector<double> rot;
  // Variants: 0 fixed-bias projection factors, 1 the same solved at every knot, 2 the bias
  // block throughout, 3 the bias block for the first 1.5 s only (the default's mechanism).
  for (int variant = 0; variant < 4; ++variant) {
    auto cfg = sc.cfg;
    cfg.init_mode = backend::InitMode::GroundTruth;
    cfg.solve_every_knots = variant == 1 ? 1 : 4;
    cfg.gp_imu.visual_bias_jacobian = variant == 2;
    cfg.gp_imu.visual_bias_jacobian_start_s = variant == 3 ? 1.5 : 0.0;
    backend::Estimator est(cfg);
    est.setComputeCovariance(true);
    outs.push_back(test::runScenario(sc, est, true));
    EXPECT_TRUE(est.failures().empty());
    const Errors e = errorsVsTruth(sc, outs.back(), false);
    std::cout << "variant " << variant << ": pos RMS " << e.pos_rms << " m, rot RMS "
              << e.rot_rms_deg << " deg over " << e.n << " knots\n";
    EXPECT_LT(e.pos_rms, 0.02) << "variant " << variant;
    // Measured (initial trust region 1e8): 0.44 / 0.52 / 0.41 / 0.40 deg. Solving
    // at every knot with the fixed-bias factor converges further towards a drifted gyro bias
    // (the factor does not see the bias), hence its larger error; the bias-Jacobian variants are
    // the most accurate.
    EXPECT_LT(e.rot_rms_deg, 0.7) << "variant " << variant;
    rot.push_back(e.rot_rms_deg);
  }
  // The bias block in the first 1.5 s alone gets the whole-run bias block's accuracy. Measured
  // 0.400 / 0.410 deg against 0.444 deg with fixed-bias factors throughout (initial trust
  // region 1e8; with Ceres' 1e4 the windows converged less and it was 0.337 / 0.340 / 0.480).
  EXPECT_LT(rot[3], 0.95 * rot[0]);
  EXPECT_LT(rot[2], 0.95 * rot[0]);
  EXPECT_LT(std::abs(rot[3] - rot[2]), 0.1 * rot[2]);
  ASSERT_GT(outs[0].size(), 50u);
  for (int v = 1; v < 4; ++v) {
    ASSERT_EQ(outs[v].size(), outs[0].size()) << "variant " << v;
    for (size_t i = 0; i < outs[0].size(); ++i)
      EXPECT_EQ(outs[v][i].state.t_ns, outs[0][i].state.t_ns) << "variant " << v << " pose " << i;
  }
  for (size_t i = 1; i < outs[0].size(); ++i)
    EXPECT_TRUE(outs[0][i].has_covariance) << "pose " << i;
}

TEST(Estimator, LandmarkTruthDiagnosis) {
  // setLandmarkTruth (diagnosis only): the depth errors of marginalized landmarks are counted.
  // With landmark_truth_init the landmarks start at their true points instead of their
  // triangulation; the window's solves move them to what the data say, so the depth errors at
  // marginalization are the same to 10 % (the triangulated start does not bias them).
  const auto sc = test::makeScenario(Method::GpImu, 4.0, 0.5, true, 3);
  std::map<std::int64_t, Vec3> truth;
  for (size_t i = 0; i < sc.landmarks.size(); ++i) truth[static_cast<std::int64_t>(i)] = sc.landmarks[i];
  double rms[2] = {0, 0};
  for (int init = 0; init < 2; ++init) {
    auto cfg = sc.cfg;
    cfg.init_mode = backend::InitMode::GroundTruth;
    cfg.landmark_truth_init = init == 1;
    backend::Estimator est(cfg);
    est.setLandmarkTruth(truth);
    test::runScenario(sc, est, false);
    EXPECT_TRUE(est.failures().empty());
    const auto& e = est.landmarkDepthErrors().marginalized;
    ASSERT_GT(e.n, 20) << "truth init " << init;
    rms[init] = std::sqrt(e.sq_sum / e.n);
    std::cout << "truth init " << init << ": " << e.n << " marginalized, relative depth error mean "
              << e.sum / e.n << ", RMS " << rms[init] << "\n";
  }
  EXPECT_GT(rms[0], 1e-3);
  EXPECT_NEAR(rms[1], rms[0], 0.1 * rms[0]);
}

// A landmark that starts behind the camera (here: a wrong start point given through the
// truth diagnosis) makes its observations' residuals unevaluable at the solve's starting point;
// Ceres then stops without an iteration ("Residual and Jacobian evaluation failed") and the
// window's new knots stay the IMU's prediction. Those observations are gated before the solve.
TEST_P(EstimatorTwins, ObservationsOfALandmarkBehindTheCameraAreGatedBeforeTheSolve) {
  const auto sc = test::makeScenario(GetParam(), 3.0, 0.5, true, 3);
  auto cfg = sc.cfg;
  cfg.init_mode = backend::InitMode::GroundTruth;
  cfg.landmark_truth_init = true;
  std::map<std::int64_t, Vec3> truth;
  for (size_t i = 0; i < sc.landmarks.size(); ++i) truth[static_cast<std::int64_t>(i)] = sc.landmarks[i];
  const SE3d T_w_c0 = sc.motion.pose(0.0) * cfg.calib.T_b_c;
  for (std::int64_t id = 0; id < 5; ++id) truth[id] = T_w_c0 * Vec3(0.1 * id, 0, -3.0);
  backend::Estimator est(cfg);
  est.setLandmarkTruth(truth);
  test::runScenario(sc, est, true);
  EXPECT_TRUE(est.failures().empty());
  ASSERT_GT(est.stats().size(), 10u);
  int gated = 0;
  for (const auto& st : est.stats()) {
    EXPECT_GT(st.solver_iterations, 0) << "the solve at t=" << toSeconds(st.t_ns) << " s did not run";
    gated += st.outliers_removed;
  }
  EXPECT_GT(gated, 0);
  for (const auto& [key, l] : est.landmarks()) EXPECT_GE(l.feature_id, 5) << "landmark " << key;
}

// A solve that Ceres ends in FAILURE (a NaN residual, injected at 2 s) is not ignored: it is
// reported with its time and the state whose residual is not finite, and the window restarts
// (warm here) so the trajectory goes on in the same world frame.
TEST_P(EstimatorTwins, AFailedSolveIsReportedWithItsStateAndTheWindowRestarts) {
  auto sc = test::makeScenario(GetParam(), 5.0, 0.5, true, 13);
  sc.cfg.init_mode = backend::InitMode::GroundTruth;
  sc.cfg.warm_restart = 1;
  backend::Estimator est(sc.cfg);
  est.injectNonFiniteResidualForTesting(fromSeconds(2.0));
  const auto out = test::runScenario(sc, est, true);
  ASSERT_EQ(est.failures().size(), 1u);
  const auto& f = est.failures().front();
  EXPECT_NE(f.what.find("solver failure at t=2"), std::string::npos) << f.what;
  EXPECT_NE(f.what.find("evaluation failed"), std::string::npos) << f.what;
  EXPECT_NE(f.what.find("injected for testing on the pose of the knot at t=2"), std::string::npos) << f.what;
  EXPECT_NE(f.what.find("warm restart"), std::string::npos) << f.what;
  EXPECT_GE(f.t_ns, fromSeconds(2.0));
  EXPECT_LE(f.t_ns, fromSeconds(2.0) + 2 * sc.cfg.knot_dt_ns);
  std::vector<backend::Estimate> after;
  for (const auto& e : out) {
    ASSERT_TRUE(e.state.T_w_b.translation().allFinite());
    if (e.state.t_ns > f.t_ns) after.push_back(e);
  }
  ASSERT_GT(after.size(), 30u) << "no estimates after the failure";
  const Errors e = errorsVsTruth(sc, after, false);  // no alignment: the same world frame
  std::cout << "after the failed solve: pos RMS " << e.pos_rms << " m, rot RMS " << e.rot_rms_deg
            << " deg over " << e.n << " knots\n";
  EXPECT_LT(e.pos_rms, 0.05);
  EXPECT_LT(e.rot_rms_deg, 1.5);
}

TEST(BackendConfig, InitialiserWindowIsInSecondsWhateverTheGrid) {
  // Counted in knots, the initialiser's 1 s / 5 s halved on a 0.025 s grid, and 3 of 8
  // ten-second poster runs then lost vision at 2.4 s (reports/backend/ct_fine_grid.md).
  backend::BackendConfig cfg;
  EXPECT_EQ(cfg.initKnots(), 20);
  EXPECT_EQ(cfg.initMaxKnots(), 100);
  cfg.knot_dt_ns = 25'000'000;
  EXPECT_EQ(cfg.initKnots(), 40);
  EXPECT_EQ(cfg.initMaxKnots(), 200);
  cfg.knot_dt_ns = 30'000'000;  // 33.3 and 166.7 knots: rounded
  EXPECT_EQ(cfg.initKnots(), 33);
  EXPECT_EQ(cfg.initMaxKnots(), 167);
  cfg.init_max_window_s = cfg.init_window_s;
  EXPECT_EQ(cfg.initMaxKnots(), cfg.initKnots());
}

TEST(Estimator, RejectsBadInput) {
  auto sc = test::makeScenario(Method::GpImu, 0.2, 0.5, false, 1);
  backend::Estimator est(sc.cfg);
  est.addImu(sc.imu[1]);
  EXPECT_THROW(est.addImu(sc.imu[0]), std::invalid_argument);  // out of order
  ImuSample bad = sc.imu[2];
  bad.gyro.x() = std::nan("");
  EXPECT_THROW(est.addImu(bad), std::invalid_argument);
  // Each invalid setting is refused with an error that names it.
  using Set = std::function<void(backend::BackendConfig&)>;
  const std::vector<std::pair<std::string, Set>> invalid = {
      {"window_knots", [](auto& c) { c.window_knots = 1; }},
      {"solve_every_knots", [](auto& c) { c.solve_every_knots = 0; }},
      {"inertial.wnoa.adaptive.window_s", [](auto& c) { c.inertial.wnoa.adaptive.window_s = 0; }},
      {"inertial.wnoa.adaptive.lag_s", [](auto& c) { c.inertial.wnoa.adaptive.lag_s = -0.01; }},
      {"inertial.wnoa.adaptive.lag_s", [](auto& c) { c.inertial.wnoa.adaptive.lag_s = 0.3; }},
      {"ct_interp_uncertainty", [](auto& c) { c.ct_imu.interp_uncertainty = -1; }},
      {"gp_visual_bias_jacobian_start_s", [](auto& c) { c.gp_imu.visual_bias_jacobian_start_s = -1; }},
      // without the ground-truth initialisation
      {"landmark_truth_init", [](auto& c) { c.landmark_truth_init = true; }},
      {"initial_trust_region_radius", [](auto& c) { c.initial_trust_region_radius = 0; }},
      {"initial_trust_region_radius", [](auto& c) { c.initial_trust_region_radius = 1e17; }},
      {"init_sigma_ba", [](auto& c) { c.init_sigma_ba = 0; }},
      {"init_sigma_position", [](auto& c) { c.init_sigma_position = 0; }},
      {"init_sigma_yaw", [](auto& c) { c.init_sigma_yaw = -1; }},
      {"static_sigma_accel", [](auto& c) { c.static_sigma_accel = -0.1; }},
      {"max_imu_gap_s", [](auto& c) { c.max_imu_gap_s = 0; }},
      {"imu_gap_sigma_accel", [](auto& c) { c.imu_gap_sigma_accel = std::nan(""); }},
      {"imu_gap_sigma_rate", [](auto& c) { c.imu_gap_sigma_rate = -1; }},
      // the offset and correlated shares leave no white share
      {"obs_offset_share", [](auto& c) { c.obs_offset_share = 0.5, c.obs_corr_share = 0.5; }},
      {"restart_backoff_window_s", [](auto& c) { c.restart_backoff_window_s = -1; }},
      {"restart_backoff_max_s", [](auto& c) { c.restart_backoff_max_s = 0; }},
      {"init_window_s", [](auto& c) { c.init_window_s = 0.04; }},  // one knot of 0.05 s
      {"init_window_s", [](auto& c) { c.init_window_s = std::nan(""); }},
      {"init_max_window_s", [](auto& c) { c.init_max_window_s = 0.5; }},  // below the 1 s
      // --set qc_rotation_scale=0
      {"inertial.wnoa.Qc",
       [](backend::BackendConfig& c) { c.inertial.wnoa.Qc.bottomRightCorner<3, 3>() *= 0.0; }},
      // --set num_threads=-3: Ceres refused every solve (0 iterations) and the run exited 0
      {"num_threads = -3 is out of range (allowed: [1, 256])", [](auto& c) { c.num_threads = -3; }},
      {"num_threads", [](auto& c) { c.num_threads = 0; }},
      {"num_threads", [](auto& c) { c.num_threads = 100000; }},
      {"knot_dt_ns", [](auto& c) { c.knot_dt_ns = 20 * kSToNs; }},
      {"window_knots", [](auto& c) { c.window_knots = 1 << 30; }},
      {"pixel_sigma", [](auto& c) { c.pixel_sigma = std::numeric_limits<double>::infinity(); }},
      {"huber_px", [](auto& c) { c.huber_px = std::nan(""); }},
      {"chi2_gate", [](auto& c) { c.chi2_gate = std::numeric_limits<double>::infinity(); }},
      {"max_outliers_per_track", [](auto& c) { c.max_outliers_per_track = -1; }},
      {"max_outlier_share", [](auto& c) { c.max_outlier_share = 1.5; }},
      {"max_outlier_share", [](auto& c) { c.max_outlier_share = std::nan(""); }},
      {"max_landmarks", [](auto& c) { c.max_landmarks = -1; }},
      {"max_iterations", [](auto& c) { c.max_iterations = 0; }},
      {"max_solver_time_s", [](auto& c) { c.max_solver_time_s = 0; }},
      {"prior_rows_per_factor", [](auto& c) { c.prior_rows_per_factor = 0; }},
      {"max_obs_per_interval", [](auto& c) { c.max_obs_per_interval = 0; }},
      {"gp_visual_bias_jacobian_start_s",
       [](auto& c) { c.gp_imu.visual_bias_jacobian_start_s = std::numeric_limits<double>::infinity(); }},
      {"triangulation.min_parallax_deg", [](auto& c) { c.triangulation.min_parallax_deg = -1; }},
      {"triangulation.max_depth_m", [](auto& c) { c.triangulation.max_depth_m = 0.01; }},
      {"triangulation.gauss_newton_iterations",
       [](auto& c) { c.triangulation.gauss_newton_iterations = -1; }},
      {"static_gyro_std", [](auto& c) { c.static_gyro_std = 0; }},
      {"static_accel_std", [](auto& c) { c.static_accel_std = std::nan(""); }},
      {"static_max_flow_px", [](auto& c) { c.static_max_flow_px = -1; }},
      {"static_sigma_accel", [](auto& c) { c.static_sigma_accel = std::numeric_limits<double>::infinity(); }},
      {"init_min_median_depth_m", [](auto& c) { c.init_min_median_depth_m = -1; }},
      {"max_speed", [](auto& c) { c.max_speed = std::nan(""); }},
      {"max_bias_accel", [](auto& c) { c.max_bias_accel = 0; }},
      {"max_bias_gyro", [](auto& c) { c.max_bias_gyro = -1; }},
      {"min_landmarks", [](auto& c) { c.min_landmarks = -1; }},
      {"vision_lost_s", [](auto& c) { c.vision_lost_s = 0; }},
      {"warm_restart", [](auto& c) { c.warm_restart = 2; }},
      {"warm_max_gap_s", [](auto& c) { c.warm_max_gap_s = -1; }},
      {"warm_min_interval_s", [](auto& c) { c.warm_min_interval_s = std::nan(""); }},
      {"warm_sigma_tilt", [](auto& c) { c.warm_sigma_tilt = 0; }},
      {"warm_sigma_velocity", [](auto& c) { c.warm_sigma_velocity = -1; }},
      {"warm_sigma_bg", [](auto& c) { c.warm_sigma_bg = 0; }},
      {"init_sigma_omega", [](auto& c) { c.init_sigma_omega = 0; }},
      {"init_sigma_tilt_moving", [](auto& c) { c.init_sigma_tilt_moving = -1; }},
      {"init_sigma_position", [](auto& c) { c.init_sigma_position = std::numeric_limits<double>::infinity(); }},
      {"calib.camera", [](auto& c) { c.calib.camera.cx = std::nan(""); }},
      {"calib.camera", [](auto& c) { c.calib.camera.dist[0] = std::numeric_limits<double>::infinity(); }},
      {"calib.time_shift_s", [](auto& c) { c.calib.time_shift_s = 1e9; }},
      {"inertial noise gyro_noise_density", [](auto& c) { c.inertial.preintegration.noise.gyro_noise_density = 0; }},
      {"inertial noise rate_hz",
       [](auto& c) { c.inertial.preintegration.noise.rate_hz = std::numeric_limits<double>::infinity(); }},
      {"inertial.gravity_w", [](auto& c) { c.inertial.gravity_w.z() = std::nan(""); }},
      {"inertial.wnoa.adaptive.scale", [](auto& c) { c.inertial.wnoa.adaptive.scale = -1; }},
      {"gp_imu.preint.state_freq_hz", [](auto& c) { c.gp_imu.preint.state_freq_hz = 0; }},
      {"gp_imu.preint.lengthscale_factor", [](auto& c) { c.gp_imu.preint.lengthscale_factor = std::nan(""); }},
      {"gp_imu.preint.overlap_states", [](auto& c) { c.gp_imu.preint.overlap_states = 1; }},
      {"gp_imu.preint.max_iterations", [](auto& c) { c.gp_imu.preint.max_iterations = 0; }},
      {"gp_imu.preint.tolerance_rad", [](auto& c) { c.gp_imu.preint.tolerance_rad = 0; }},
      {"gp_imu.preint.prior_weight", [](auto& c) { c.gp_imu.preint.prior_weight = -1; }},
      {"gp_imu.preint.jitter", [](auto& c) { c.gp_imu.preint.jitter = std::numeric_limits<double>::infinity(); }},
      {"gp_imu.preint.cache_capacity", [](auto& c) { c.gp_imu.preint.cache_capacity = 0; }},
  };
  for (const auto& [what, set] : invalid) {
    backend::BackendConfig cfg = sc.cfg;
    set(cfg);
    try {
      backend::Estimator rejected(cfg);
      ADD_FAILURE() << what << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}

// An event track's first observation is not used (estimator/backend/README.md,
// "Observation model"): with drop_first_track_obs=1 a feature id's first observation never
// enters the estimator, so moving it changes nothing; by default (-1) tracks with independent
// errors (obs_corr_share 0, the simulator's) keep it.
TEST(Estimator, ATrackersFirstObservationIsNotUsed) {
  const auto sc = test::makeScenario(Method::GpImu, 2.0, 0.5, true, 11);
  auto moved = sc;
  std::set<std::int64_t> seen;
  for (FeatureObservation& o : moved.obs)
    if (seen.insert(o.feature_id).second) o.pixel.x() += 1.0;
  const auto run = [](const test::Scenario& s, int drop) {
    test::Scenario c = s;
    c.cfg.drop_first_track_obs = drop;
    backend::Estimator est(c.cfg);
    return test::runScenario(c, est, false);
  };
  const auto same = [](const std::vector<backend::Estimate>& a, const std::vector<backend::Estimate>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (a[i].state.T_w_b.translation() != b[i].state.T_w_b.translation()) return false;
    return true;
  };
  const auto a = run(sc, 1), b = run(moved, 1);
  ASSERT_GT(a.size(), 10u);
  EXPECT_TRUE(same(a, b)) << "the moved first observations changed the trajectory";
  EXPECT_FALSE(same(run(sc, -1), run(moved, -1))) << "independent tracks keep their first observation";
  test::Scenario correlated = sc, correlated_moved = moved;
  correlated.cfg.obs_corr_share = correlated_moved.cfg.obs_corr_share = 0.6;
  EXPECT_TRUE(same(run(correlated, -1), run(correlated_moved, -1))) << "a tracker's seed is dropped by default";
}

// Each track off its point by one constant (1 px per axis) plus the white 0.5 px: with the track
// offset (obs_offset_share, the constant's share of the variance) each landmark estimates its
// track's offset and the trajectory is more accurate than under independent errors of the
// same variance, which over-trust each track's constant.
TEST(Estimator, ATrackOffsetAbsorbsEachTracksConstantErrorWithItsLandmark) {
  auto sc = test::makeScenario(Method::GpImu, 4.0, 0.5, true, 21);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::map<std::int64_t, Eigen::Vector2d> offset;
  for (FeatureObservation& o : sc.obs) {
    auto it = offset.find(o.feature_id);
    if (it == offset.end()) it = offset.emplace(o.feature_id, Eigen::Vector2d(n01(rng), n01(rng))).first;
    o.pixel += it->second;
  }
  sc.cfg.pixel_sigma = std::sqrt(0.5 * 0.5 + 1.0);
  sc.cfg.drop_first_track_obs = 0;
  sc.cfg.init_mode = backend::InitMode::GroundTruth;
  const auto run = [&](double share) {
    test::Scenario c = sc;
    c.cfg.obs_offset_share = share;
    backend::Estimator est(c.cfg);
    const auto e = test::runScenario(c, est, true);
    EXPECT_TRUE(est.failures().empty());
    return errorsVsTruth(c, e, false);
  };
  const Errors with = run(1.0 / 1.25), without = run(0.0);
  ASSERT_GT(with.n, 60);
  ASSERT_EQ(with.n, without.n);
  std::cout << "position RMS " << with.pos_rms << " m with the track offset, " << without.pos_rms
            << " m without\n";
  EXPECT_LT(with.pos_rms, 0.9 * without.pos_rms);
}

/// The scenario with features 0-9 sliding away from their points from 1 s on (10 px/s along
/// the image x axis, as a tracker that lags the image motion).
test::Scenario withSlidTracks(test::Scenario sc) {
  for (FeatureObservation& o : sc.obs)
    if (o.feature_id < 10 && toSeconds(o.t_ns) > 1.0) o.pixel.x() += 10.0 * (toSeconds(o.t_ns) - 1.0);
  return sc;
}

// The observation log (diagnosis, `gpeio run --observation-log`) names every observation the
// gate removed, each after it was used, as many as the solve statistics count, and the slid
// tracks dropped for them.
TEST(Estimator, TheObservationLogNamesEachGatedObservationAndTheDroppedSlidTracks) {
  const auto sc = withSlidTracks(test::makeScenario(Method::GpImu, 3.0, 0.5, true, 3));
  backend::Estimator est(sc.cfg);
  est.setRecordObservations(true);
  test::runScenario(sc, est, true);
  std::set<std::pair<std::int64_t, Timestamp>> used;
  std::set<std::int64_t> dropped;
  int gated = 0;
  for (const auto& e : est.observationEvents()) {
    if (e.kind == backend::ObservationEvent::Used) used.insert({e.feature_id, e.t_ns});
    if (e.kind == backend::ObservationEvent::Gated) {
      ++gated;
      EXPECT_TRUE(used.count({e.feature_id, e.t_ns})) << "feature " << e.feature_id << " gated unused";
    }
    if (e.kind == backend::ObservationEvent::TrackDropped) dropped.insert(e.feature_id);
  }
  int counted = 0;
  for (const auto& st : est.stats()) counted += st.outliers_removed;
  EXPECT_EQ(gated, counted);
  EXPECT_GT(used.size(), 1000u);
  // Every slid feature the window used before it slid and after it had slid by 5 px is
  // dropped (one that enters only after, with every observation slid, may fit another point).
  int slid_used = 0;
  for (std::int64_t id = 0; id < 10; ++id) {
    const auto early = used.lower_bound({id, 0});
    const auto late = used.lower_bound({id, fromSeconds(1.5)});
    if (early == used.end() || early->first != id || early->second > fromSeconds(1.0)) continue;
    if (late == used.end() || late->first != id) continue;
    ++slid_used;
    EXPECT_TRUE(dropped.count(id)) << "slid feature " << id << " used from " << toSeconds(late->second);
  }
  EXPECT_GE(slid_used, 2);
  backend::Estimator off(sc.cfg);
  test::runScenario(sc, off, true);
  EXPECT_TRUE(off.observationEvents().empty());
}

// A slid track dropped for its gated observations stays dropped (track_outlier_memory, the
// default): none of its later observations enters the window, while the clean tracks stay in
// it to the end. Without the memory the same track comes back as a new landmark with a fresh
// count, and its slid observations are used again.
TEST(Estimator, ADroppedSlidTrackStaysDroppedAndTheCleanTracksAreKept) {
  const auto sc = withSlidTracks(test::makeScenario(Method::GpImu, 3.0, 0.5, true, 3));
  const auto run = [&](int memory) {
    test::Scenario c = sc;
    c.cfg.track_outlier_memory = memory;
    backend::Estimator est(c.cfg);
    est.setRecordObservations(true);
    test::runScenario(c, est, true);
    return est.observationEvents();
  };
  // Per slid feature: used after its first drop; per clean feature: used in the last 0.5 s.
  const auto tally = [](const std::vector<backend::ObservationEvent>& ev, int* slid_dropped,
                        int* used_after_drop, int* clean_late) {
    std::map<std::int64_t, Timestamp> first_drop;
    std::set<std::int64_t> late;
    *used_after_drop = 0;
    for (const auto& e : ev) {
      if (e.kind == backend::ObservationEvent::TrackDropped && e.feature_id < 10)
        first_drop.emplace(e.feature_id, e.t_ns);
      if (e.kind != backend::ObservationEvent::Used) continue;
      if (e.feature_id >= 10 && e.t_ns > fromSeconds(2.5)) late.insert(e.feature_id);
      const auto d = first_drop.find(e.feature_id);
      if (d != first_drop.end() && e.t_ns > d->second) ++*used_after_drop;
    }
    *slid_dropped = static_cast<int>(first_drop.size());
    *clean_late = static_cast<int>(late.size());
  };
  int dropped = 0, after = 0, clean = 0;
  tally(run(1), &dropped, &after, &clean);
  EXPECT_GE(dropped, 3);
  EXPECT_EQ(after, 0) << "a dropped slid track came back";
  EXPECT_GE(clean, 40) << "clean tracks in the window at the end";
  int dropped0 = 0, after0 = 0, clean0 = 0;
  tally(run(0), &dropped0, &after0, &clean0);
  EXPECT_GT(after0, 0) << "without the memory a dropped track returns as a new landmark";
  EXPECT_NEAR(clean, clean0, 3);
}

// A clean track followed for long collects chance gates (1 % of its observations at the
// default 99 % gate; here a 90 % gate makes it 10 %, so 3 s suffice): counted over its life it
// is dropped for good, while the gated share of its observations in the window stays at chance
// level. With max_outlier_share above that level the clean tracks stay to the end, and the slid
// ones, whose observations are gated nearly all once they slid, are still dropped.
TEST(Estimator, ChanceGatesDoNotDropACleanLongTrackWhenTheGatedShareIsLow) {
  const auto sc = withSlidTracks(test::makeScenario(Method::GpImu, 3.0, 0.5, true, 3));
  const auto run = [&](double share, int* slid_dropped, int* clean_late) {
    test::Scenario c = sc;
    c.cfg.chi2_gate = 4.61;  // 90 % for 2 dof
    c.cfg.max_outlier_share = share;
    backend::Estimator est(c.cfg);
    est.setRecordObservations(true);
    test::runScenario(c, est, true);
    std::set<std::int64_t> dropped, late;
    for (const auto& e : est.observationEvents()) {
      if (e.kind == backend::ObservationEvent::TrackDropped && e.feature_id < 10) dropped.insert(e.feature_id);
      if (e.kind == backend::ObservationEvent::Used && e.feature_id >= 10 && e.t_ns > fromSeconds(2.5))
        late.insert(e.feature_id);
    }
    *slid_dropped = static_cast<int>(dropped.size());
    *clean_late = static_cast<int>(late.size());
  };
  int slid0 = 0, clean0 = 0, slid = 0, clean = 0;
  run(0.0, &slid0, &clean0);
  run(0.3, &slid, &clean);
  EXPECT_GE(slid, 3) << "slid tracks dropped with the share rule";
  EXPECT_GE(clean, 40) << "clean tracks in the window at the end with the share rule";
  EXPECT_GT(clean, clean0 + 10) << "the count alone drops clean long tracks for their chance gates";
}

// The ids the first-observation drop remembers stay bounded on a long run of fresh ids (a
// front-end's), while every id observed within the memory is still known (its next observation
// is used); with the drop off nothing is remembered.
TEST(Estimator, TheFirstObservationDropRemembersABoundedSetOfIdsOnALongRun) {
  const auto sc = test::makeScenario(Method::GpImu, 2.0, 0.5, true, 11);
  backend::BackendConfig cfg = sc.cfg;
  cfg.drop_first_track_obs = 1;
  backend::Estimator est(cfg);
  const Timestamp dt = 5'000'000;  // a fresh id every 5 ms, each seen again 50 ms later
  const std::int64_t n = 120'000;  // 600 s
  const auto observe = [&](std::int64_t id, Timestamp t) {
    FeatureObservation o;
    o.feature_id = id;
    o.t_ns = t;
    o.pixel = Eigen::Vector2d(100, 80);
    est.addObservation(o);
  };
  size_t most = 0;
  for (std::int64_t k = 0; k < n; ++k) {
    observe(k, k * dt);
    if (k >= 10) observe(k - 10, k * dt);
    most = std::max(most, est.seenFeatureCount());
  }
  const size_t in_memory = size_t(backend::Estimator::kSeenFeatureMemoryNs / dt);
  EXPECT_LE(most, 2 * std::max(backend::Estimator::kSeenFeaturesPruneSize, in_memory) + 1);
  EXPECT_LT(most, size_t(n) / 2) << "the set grew with the run";
  for (std::int64_t k = n - std::int64_t(in_memory); k < n; ++k)
    ASSERT_TRUE(est.featureSeen(k)) << "id " << k << " was observed within the memory";
  EXPECT_FALSE(est.featureSeen(0)) << "an id silent for 600 s is forgotten";

  cfg.drop_first_track_obs = 0;
  backend::Estimator off(cfg);
  FeatureObservation o;
  o.pixel = Eigen::Vector2d(100, 80);
  off.addObservation(o);
  EXPECT_EQ(off.seenFeatureCount(), 0u);
}

}  // namespace
}  // namespace gpeio

namespace gpeio::backend {
namespace {

TEST(ObservationModel, KappaSumsTheCorrelationWithTheEarlierAndTheExpectedLaterObservations) {
  std::vector<Observation> earlier(2);
  earlier[0].t_ns = 0;
  earlier[1].t_ns = 100'000'000;  // 0.1 s
  const Timestamp t = 200'000'000;
  const double share = 0.6, tau = 0.2, spacing = 0.05;
  // The later ones: one every 0.05 s, sum_k exp(-0.05 k / 0.2).
  double later = 0;
  for (int k = 1; k < 2000; ++k) later += std::exp(-spacing * k / tau);
  EXPECT_NEAR(correlatedNoiseScale({}, t, share, tau, spacing), 1 + share * later, 1e-9);
  const double expect = 1 + share * (later + std::exp(-0.1 / tau) + std::exp(-0.2 / tau));
  EXPECT_NEAR(correlatedNoiseScale(earlier, t, share, tau, spacing), expect, 1e-9);
  EXPECT_DOUBLE_EQ(correlatedNoiseScale(earlier, t, 0, tau, spacing), 1.0);  // independent
  // Observed rarely (every 10 s) and long after the others: independent of them.
  EXPECT_NEAR(correlatedNoiseScale(earlier, 100 * kSToNs, share, tau, 10.0), 1.0, 1e-9);
}

}  // namespace
}  // namespace gpeio::backend


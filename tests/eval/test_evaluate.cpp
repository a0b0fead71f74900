// End-to-end evaluate(): association modes, windowed vs whole alignment, NEES frames, JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>

#include "eval_test_utils.h"
#include "gpeio/eval/evaluate.h"

namespace gpeio::eval {
namespace {

using testing::makeTrajectory;
using testing::randomPose;

TEST(Associate, NearestWithinMaxDt) {
  const auto gt = makeTrajectory(5.0, 200.0);  // 5 ms spacing
  std::vector<StampedPose> est;
  for (std::size_t k = 0; k < gt.size(); k += 4) {
    StampedPose sp = gt[k];
    sp.t_ns += 2'000'000;  // 2 ms late: nearest is still gt[k]
    est.push_back(sp);
  }
  AssociationConfig nearest;
  nearest.method = AssociationMethod::Nearest;
  const Association a = associate(gt, est, nearest);
  ASSERT_EQ(a.est.size(), est.size() - 1 + (gt.back().t_ns + 3'000'000 > est.back().t_ns));
  EXPECT_EQ(a.max_abs_dt_ns, 2'000'000);
  for (std::size_t k = 0; k < a.est.size(); ++k)
    EXPECT_LT((a.gt[k].T_w_b.translation() - a.est[k].T_w_b.translation()).norm(), 1e-15);
  // With a 1 ms tolerance nothing matches.
  AssociationConfig tight = nearest;
  tight.max_dt_ns = 1'000'000;
  EXPECT_EQ(associate(gt, est, tight).est.size(), 0u);
  EXPECT_EQ(associate(gt, est, tight).n_unmatched, est.size());
  // A time offset can undo the lateness.
  tight.time_offset_ns = -2'000'000;
  EXPECT_EQ(associate(gt, est, tight).est.size(), est.size());
  // Exactly midway between two samples: the earlier one wins (numpy argmin, as evo).
  StampedPose mid = gt[10];
  mid.t_ns = (gt[10].t_ns + gt[11].t_ns) / 2;
  ASSERT_EQ((gt[11].t_ns - gt[10].t_ns) % 2, 0);
  const Association m = associate(gt, {mid}, nearest);
  ASSERT_EQ(m.gt.size(), 1u);
  EXPECT_LT((m.gt[0].T_w_b.translation() - gt[10].T_w_b.translation()).norm(), 1e-15);
}

TEST(Associate, InterpolationIsExactForConstantVelocityAndRate) {
  std::vector<StampedPose> gt;
  const Vec3 v(0.3, -0.2, 0.1), w(0.0, 0.0, 0.4);
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.01 * i;
    gt.push_back({i * 10'000'000LL, SE3d(SO3<double>::exp(w * t), v * t)});
  }
  std::vector<StampedPose> est;
  for (int i = 0; i < 100; ++i) {
    const double t = 0.01 * i + 0.0037;
    est.push_back({fromSeconds(t), SE3d(SO3<double>::exp(w * t), v * t)});
  }
  est.push_back({fromSeconds(1.5), SE3d()});  // outside the ground-truth span: dropped
  AssociationConfig cfg;
  cfg.method = AssociationMethod::Interpolate;
  const Association a = associate(gt, est, cfg);
  EXPECT_EQ(a.est.size(), 100u);
  EXPECT_EQ(a.n_unmatched, 1u);
  for (std::size_t k = 0; k < a.est.size(); ++k) {
    EXPECT_LT((a.gt[k].T_w_b.translation() - a.est[k].T_w_b.translation()).norm(), 1e-12);
    EXPECT_LT(a.gt[k].T_w_b.quat().angularDistance(a.est[k].T_w_b.quat()), 1e-9);
  }
  // A gap larger than max_gap_ns is not bridged.
  std::vector<StampedPose> gappy = {gt[0], gt[50], gt[100]};
  EXPECT_EQ(associate(gappy, est, cfg).est.size(), 0u);
}

TEST(Associate, DefaultInterpolatesSoAnOffGridEstimateCarriesNoTimingError) {
  // Ground truth at 200 Hz rotating at 2 rad/s; exact estimates 2 ms after every 10th sample
  // (the GP-IMU grid starts 22 ms into the IMU). The default association interpolates: no
  // error. The nearest sample is 2 ms away: a spurious 2 rad/s * 2 ms = 4 mrad.
  std::vector<StampedPose> gt, est;
  const Vec3 w(0.0, 2.0, 0.0);
  for (int i = 0; i <= 400; ++i) {
    const Timestamp t = i * 5'000'000LL;
    gt.push_back({t, SE3d(SO3<double>::exp(w * toSeconds(t)), Vec3::Zero())});
    if (i % 10 == 0 && i < 400) {
      const Timestamp te = t + 2'000'000;
      est.push_back({te, SE3d(SO3<double>::exp(w * toSeconds(te)), Vec3::Zero())});
    }
  }
  const Association a = associate(gt, est);
  ASSERT_EQ(a.est.size(), est.size());
  AssociationConfig nearest;
  nearest.method = AssociationMethod::Nearest;
  const Association b = associate(gt, est, nearest);
  ASSERT_EQ(b.est.size(), est.size());
  for (std::size_t k = 0; k < est.size(); ++k) {
    EXPECT_LT(a.gt[k].T_w_b.quat().angularDistance(a.est[k].T_w_b.quat()), 1e-9);
    EXPECT_NEAR(b.gt[k].T_w_b.quat().angularDistance(b.est[k].T_w_b.quat()), 4e-3, 1e-9);
  }
}

// Analytic motion with angular acceleration (exact pose and rates): theta(t) sinusoids,
// R = Exp(theta), omega_b = Jr(theta) theta_dot, peaks about 9 rad/s and 90 rad/s^2.
struct SinusoidMotion {
  static Vec3 theta(double t) {
    return Vec3(0.5 * std::sin(18.0 * t), 0.3 * std::sin(11.0 * t + 1.0), 0.4 * std::sin(7.0 * t + 2.0));
  }
  static Vec3 thetaDot(double t) {
    return Vec3(9.0 * std::cos(18.0 * t), 3.3 * std::cos(11.0 * t + 1.0), 2.8 * std::cos(7.0 * t + 2.0));
  }
  static SE3d pose(double t) {
    return SE3d(SO3d::exp(theta(t)), Vec3(std::sin(5.0 * t), 0.5 * std::cos(3.0 * t), 0.2 * t));
  }
  static PoseRate rate(double t) {
    PoseRate r;
    r.v_w = Vec3(5.0 * std::cos(5.0 * t), -1.5 * std::sin(3.0 * t), 0.2);
    r.omega_b = SO3d::rightJacobian(theta(t)) * thetaDot(t);
    return r;
  }
};

struct InterpolationErrors {
  double rot = 0, pos = 0;
};

/// Largest error of the ground truth associate() builds at exact estimates 2 ms off a 200 Hz
/// ground truth of SinusoidMotion.
InterpolationErrors interpolationErrors(const AssociationConfig& cfg, bool with_rates,
                                        std::string* name) {
  std::vector<StampedPose> gt, est;
  std::vector<PoseRate> rates;
  for (int i = 0; i <= 200; ++i) {
    const Timestamp t = i * 5'000'000LL;
    gt.push_back({t, SinusoidMotion::pose(toSeconds(t))});
    rates.push_back(SinusoidMotion::rate(toSeconds(t)));
    if (i < 200) est.push_back({t + 2'000'000, SinusoidMotion::pose(toSeconds(t + 2'000'000))});
  }
  const Association a = associate(gt, est, cfg, with_rates ? &rates : nullptr);
  EXPECT_EQ(a.est.size(), est.size());
  *name = associationName(cfg.method, with_rates);
  EXPECT_EQ(a.hermite, *name == "hermite");
  InterpolationErrors e;
  for (std::size_t k = 0; k < a.est.size(); ++k) {
    e.rot = std::max(e.rot, (a.gt[k].T_w_b.so3().inverse() * a.est[k].T_w_b.so3()).log().norm());
    e.pos = std::max(e.pos, (a.gt[k].T_w_b.translation() - a.est[k].T_w_b.translation()).norm());
  }
  return e;
}

TEST(Associate, HermiteWithRatesRemovesTheSlerpError) {
  // Linear/SLERP errs by u(1-u)/2 dt^2 times the acceleration: at 2 ms off a 5 ms grid and
  // 90 rad/s^2 about 3e-4 rad, the size of a converged estimator's tilt sigma. With the
  // samples' velocities the default interpolates by cubic Hermite, exact to O(dt^4).
  AssociationConfig interp, linear;
  linear.method = AssociationMethod::Linear;
  std::string name;
  const InterpolationErrors h = interpolationErrors(interp, true, &name);
  EXPECT_EQ(name, "hermite");
  const InterpolationErrors l = interpolationErrors(interp, false, &name);
  EXPECT_EQ(name, "linear");
  const InterpolationErrors forced = interpolationErrors(linear, true, &name);
  EXPECT_EQ(name, "linear");
  std::printf("[assoc] max error hermite %.2e rad %.2e m, linear %.2e rad %.2e m\n", h.rot, h.pos,
              l.rot, l.pos);
  EXPECT_GT(l.rot, 1e-4);
  EXPECT_GT(l.pos, 1e-5);
  EXPECT_LT(h.rot, 1e-3 * l.rot);
  EXPECT_LT(h.pos, 1e-3 * l.pos);
  EXPECT_EQ(forced.rot, l.rot);  // Linear ignores the rates
  EXPECT_EQ(forced.pos, l.pos);
}

TEST(Associate, HermiteMeetsTheSamplesAndTheirRates) {
  const double ta = 0.31, tb = 0.32;
  const StampedPose a{fromSeconds(ta), SinusoidMotion::pose(ta)};
  const StampedPose b{fromSeconds(tb), SinusoidMotion::pose(tb)};
  const PoseRate ra = SinusoidMotion::rate(ta), rb = SinusoidMotion::rate(tb);
  auto at = [&](Timestamp t) { return interpolatePoseHermite(a, ra, b, rb, t); };
  EXPECT_LT((at(a.t_ns).so3().inverse() * a.T_w_b.so3()).log().norm(), 1e-12);
  EXPECT_LT((at(b.t_ns).so3().inverse() * b.T_w_b.so3()).log().norm(), 1e-12);
  EXPECT_LT((at(b.t_ns).translation() - b.T_w_b.translation()).norm(), 1e-12);
  // One-sided differences at both ends give the samples' body rate and world velocity.
  const Timestamp h = 1000;  // 1 us
  const double hs = toSeconds(h);
  const Vec3 w_a = (a.T_w_b.so3().inverse() * at(a.t_ns + h).so3()).log() / hs;
  const Vec3 w_b = (at(b.t_ns - h).so3().inverse() * b.T_w_b.so3()).log() / hs;
  const Vec3 v_a = (at(a.t_ns + h).translation() - a.T_w_b.translation()) / hs;
  EXPECT_LT((w_a - ra.omega_b).norm(), 1e-3 * ra.omega_b.norm());
  EXPECT_LT((w_b - rb.omega_b).norm(), 1e-3 * rb.omega_b.norm());
  EXPECT_LT((v_a - ra.v_w).norm(), 1e-3 * ra.v_w.norm());
}

TEST(Associate, RejectsRatesThatDoNotFitTheGroundTruth) {
  const auto gt = makeTrajectory(1.0, 10.0);
  std::vector<PoseRate> rates(gt.size() - 1);
  EXPECT_THROW(associate(gt, gt, {}, &rates), std::invalid_argument);
  rates.resize(gt.size());
  rates[3].omega_b.y() = std::nan("");
  try {
    associate(gt, gt, {}, &rates);
    ADD_FAILURE() << "a NaN rate was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("index 3"), std::string::npos) << e.what();
  }
}

TEST(Associate, RejectsUnsortedInput) {
  auto gt = makeTrajectory(1.0, 10.0);
  std::swap(gt[2], gt[3]);
  EXPECT_THROW(associate(gt, makeTrajectory(1.0, 10.0)), std::invalid_argument);
  EXPECT_THROW(associate({}, gt), std::invalid_argument);
}

TEST(Evaluate, FirstFiveSecondsAlignmentVersusWholeTrajectory) {
  const auto gt = makeTrajectory(30.0, 20.0);
  std::mt19937_64 rng(31);
  const SE3d T = randomPose(rng, 2.0);
  // Estimate in another world frame, exact for 5 s, then drifting linearly in x.
  std::vector<StampedPose> est = gt;
  for (auto& sp : est) {
    const double u = std::max(0.0, toSeconds(sp.t_ns) - 5.0);
    sp.T_w_b.translation() += Vec3(0.02 * u, 0, 0);
    sp.T_w_b = T * sp.T_w_b;
  }
  EvalConfig cfg;
  const EvalResult r = evaluate(gt, est, cfg);
  EXPECT_EQ(r.windowed.alignment.method_used, "se3-umeyama");
  EXPECT_EQ(r.windowed.alignment.n_used, 101u);  // t = 0 .. 5 s at 20 Hz
  // Windowed errors equal the injected drift exactly.
  for (std::size_t k = 0; k < gt.size(); ++k) {
    const double u = std::max(0.0, toSeconds(gt[k].t_ns) - 5.0);
    ASSERT_NEAR(r.windowed.trans_per_pose_m[k], 0.02 * u, 1e-9);
  }
  EXPECT_NEAR(r.windowed.trans_m.max, 0.02 * 25.0, 1e-9);
  // Aligning on everything spreads the drift: smaller RMS than the windowed one.
  EXPECT_LT(r.ate.trans_m.rmse, r.windowed.trans_m.rmse);
  EXPECT_NEAR(r.windowed.trans_mean_pct, 100 * r.windowed.trans_m.mean / r.path_length_m, 1e-12);
  EXPECT_EQ(r.relative.size(), 5u);
  EXPECT_DOUBLE_EQ(r.relative[0].length_pct, 10.0);
}

TEST(Evaluate, NeesUsesGroundTruthMappedIntoTheEstimateFrame) {
  const auto gt = makeTrajectory(12.0, 20.0);
  std::mt19937_64 rng(41);
  std::normal_distribution<double> n01(0.0, 1.0);
  const SE3d T_est_gt = randomPose(rng, 3.0);  // estimate world <- gt world
  Mat6 P = Mat6::Identity();
  P.topLeftCorner<3, 3>() *= 0.01 * 0.01;
  P.bottomRightCorner<3, 3>() *= 0.005 * 0.005;
  P(0, 4) = P(4, 0) = 0.2 * 0.01 * 0.005;
  const Mat6 L = P.llt().matrixL();
  std::vector<StampedPose> est = gt;
  std::vector<StampedCovariance> cov;
  std::vector<Vec6> xis;
  for (auto& sp : est) {
    Vec6 xi = Vec6::Zero();
    if (sp.t_ns > 5 * kSToNs) {  // error-free first 5 s: the alignment recovers T exactly
      Vec6 z;
      for (int i = 0; i < 6; ++i) z(i) = n01(rng);
      xi = L * z;
    }
    xis.push_back(xi);
    // T_est_gt * T_gt = T_est * Exp(xi)
    sp.T_w_b = T_est_gt * sp.T_w_b * SE3d::exp(-xi);
    cov.push_back({sp.t_ns, P});
  }
  EvalConfig cfg;
  cfg.nees_alignment = NeesAlignment::Headline;  // T_est_gt is a full rotation, not a gauge
  const EvalResult r = evaluate(gt, est, cfg, &cov);
  ASSERT_TRUE(r.has_nees);
  ASSERT_EQ(r.nees.size(), gt.size());
  EXPECT_EQ(r.nees_missing, 0u);
  EXPECT_EQ(r.nees_alignment.method_used, r.windowed.alignment.method_used);
  const Mat6 Pinv = P.inverse();
  for (std::size_t k = 0; k < gt.size(); ++k) {
    EXPECT_NEAR(r.nees[k].pose, xis[k].dot(Pinv * xis[k]), 1e-6 * (1 + xis[k].dot(Pinv * xis[k])));
    const Vec3 phi = xis[k].tail<3>();
    EXPECT_NEAR(r.nees[k].ori, phi.dot(P.bottomRightCorner<3, 3>().inverse() * phi), 1e-6);
  }
  EXPECT_GT(r.nees_summary.mean_pose, 2.0);  // about 6 * (7/12) with 5 of 12 s error-free
}

TEST(Evaluate, GaugeNeesUsesTheFirstPoseNotAFitThatCarriesTheEarlyTilt) {
  // The estimate lives in a frame that differs from the ground truth's by yaw and position
  // (the VIO gauge), and its first pose is exact there (the estimator pins it). Over its first
  // 5 s the trajectory is tilted by 0.02 rad about that first pose (an early gravity error,
  // inside its covariance then); after 5 s the tilt is corrected and the remaining error is
  // small and consistent with P. The gauge alignment (the first pose's yaw and position) maps
  // the ground truth exactly; the SE(3) fit on the first 5 s takes the early tilt for the frame
  // difference and moves it onto every later pose.
  const auto gt = makeTrajectory(12.0, 20.0);
  const SE3d T_est_gt(SO3d::exp(Vec3(0, 0, 0.7)), Vec3(0.3, -1.0, 0.2));
  const Vec3 p0 = gt.front().T_w_b.translation();
  const SE3d T_tilt = SE3d(SO3d(), p0) * SE3d(SO3d::exp(Vec3(0.02, 0, 0)), Vec3::Zero()) *
                      SE3d(SO3d(), -p0);
  Mat6 P_late = Mat6::Identity();
  P_late.topLeftCorner<3, 3>() *= 0.01 * 0.01;
  P_late.bottomRightCorner<3, 3>() *= 0.002 * 0.002;
  const Mat6 P_early = 100.0 * P_late;  // 0.1 m and 0.02 rad sigma
  const Mat6 L = P_late.llt().matrixL();
  std::mt19937_64 rng(43);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<StampedPose> est = gt;
  std::vector<StampedCovariance> cov;
  std::vector<Vec6> xis;
  for (auto& sp : est) {
    Vec6 xi = Vec6::Zero();
    if (sp.t_ns <= 5 * kSToNs) {
      sp.T_w_b = T_est_gt * T_tilt * sp.T_w_b;
      cov.push_back({sp.t_ns, P_early});
    } else {
      Vec6 z;
      for (int i = 0; i < 6; ++i) z(i) = n01(rng);
      xi = L * z;
      sp.T_w_b = T_est_gt * sp.T_w_b * SE3d::exp(-xi);
      cov.push_back({sp.t_ns, P_late});
    }
    xis.push_back(xi);
  }
  auto evalWith = [&](NeesAlignment mode) {
    EvalConfig cfg;  // headline: SE(3) on the first 5 s
    cfg.nees_alignment = mode;
    return evaluate(gt, est, cfg, &cov);
  };
  const EvalResult gauge = evalWith(NeesAlignment::Gauge);
  const EvalResult same = evalWith(NeesAlignment::Headline);
  EXPECT_EQ(gauge.nees_alignment.method_used.rfind("posyaw-first", 0), 0u)
      << gauge.nees_alignment.method_used;
  EXPECT_EQ(same.nees_alignment.method_used.rfind("se3", 0), 0u) << same.nees_alignment.method_used;
  ASSERT_EQ(gauge.nees.size(), gt.size());
  const Mat6 Pinv = P_late.inverse();
  double exact = 0, g = 0, h = 0;
  int n_late = 0;
  for (std::size_t k = 0; k < gt.size(); ++k) {
    if (gt[k].t_ns <= 5 * kSToNs) continue;
    EXPECT_NEAR(gauge.nees[k].pose, xis[k].dot(Pinv * xis[k]), 1e-6 * (1 + xis[k].dot(Pinv * xis[k])));
    const Vec3 phi = xis[k].tail<3>();
    exact += phi.dot(P_late.bottomRightCorner<3, 3>().inverse() * phi);
    g += gauge.nees[k].ori;
    h += same.nees[k].ori;
    ++n_late;
  }
  std::printf("[eval] orientation NEES after 5 s: exact %.2f, gauge %.2f, se3 fit %.2f\n",
              exact / n_late, g / n_late, h / n_late);
  EXPECT_NEAR(g, exact, 1e-6 * exact);
  EXPECT_GT(h, 10 * exact);  // (0.02 / 0.002)^2 = 100 per step from the carried tilt
  EXPECT_EQ(neesAlignMethod(AlignMethod::SE3, NeesAlignment::Gauge), AlignMethod::PosYawFirstPose);
  EXPECT_EQ(neesAlignMethod(AlignMethod::PosYaw, NeesAlignment::Gauge),
            AlignMethod::PosYawFirstPose);
  EXPECT_EQ(neesAlignMethod(AlignMethod::None, NeesAlignment::Gauge), AlignMethod::None);
  EXPECT_EQ(neesAlignMethod(AlignMethod::Sim3, NeesAlignment::Headline), AlignMethod::Sim3);
}

TEST(Evaluate, AFittedAlignmentInflatesTheNees) {
  // estimator/eval/README.md "5.": 25 runs of 15 s at 20 Hz whose poses carry independent errors with
  // sigma_p = 2 cm and sigma_phi = 0.01 rad (consistent covariances), in the ground truth's
  // frame. Without alignment the Monte-Carlo NEES is at its expectation; a 5 s SE(3) fit has an
  // error of its own that no covariance holds, and inflates it.
  const auto gt = makeTrajectory(15.0, 20.0);
  Mat6 P = Mat6::Identity();
  P.topLeftCorner<3, 3>() *= 0.02 * 0.02;
  P.bottomRightCorner<3, 3>() *= 0.01 * 0.01;
  const Mat6 L = P.llt().matrixL();
  std::mt19937_64 rng(47);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<std::vector<NeesSample>> none_runs, se3_runs;
  for (int run = 0; run < 25; ++run) {
    std::vector<StampedPose> est = gt;
    std::vector<StampedCovariance> cov;
    for (auto& sp : est) {
      Vec6 z;
      for (int i = 0; i < 6; ++i) z(i) = n01(rng);
      sp.T_w_b = sp.T_w_b * SE3d::exp(-(L * z));
      cov.push_back({sp.t_ns, P});
    }
    EvalConfig cfg;
    cfg.compute_relative = false;
    cfg.nees_alignment = NeesAlignment::Headline;
    cfg.alignment.method = AlignMethod::None;
    none_runs.push_back(evaluate(gt, est, cfg, &cov).nees);
    cfg.alignment.method = AlignMethod::SE3;  // first 5 s
    se3_runs.push_back(evaluate(gt, est, cfg, &cov).nees);
  }
  const MonteCarloNees none = monteCarloNees(none_runs), se3 = monteCarloNees(se3_runs);
  std::printf("[eval] 25 runs: no alignment %.2f / %.2f / %.2f (%.0f %% of steps in band), "
              "5 s SE(3) %.2f / %.2f / %.2f (%.0f %%)\n",
              none.mean_pos, none.mean_ori, none.mean_pose, 100 * none.frac_pose_in_band,
              se3.mean_pos, se3.mean_ori, se3.mean_pose, 100 * se3.frac_pose_in_band);
  const NeesBand grand3 = neesBand(3, 25 * static_cast<int>(gt.size()), 0.99);
  EXPECT_GT(none.mean_pos, grand3.lo);
  EXPECT_LT(none.mean_pos, grand3.hi);
  EXPECT_GT(none.mean_ori, grand3.lo);
  EXPECT_LT(none.mean_ori, grand3.hi);
  EXPECT_GT(se3.mean_pose, none.mean_pose + 0.3);
  EXPECT_LT(se3.frac_pose_in_band, none.frac_pose_in_band);
}

TEST(Evaluate, JsonAndTextCarryTheNumbers) {
  const auto gt = makeTrajectory(10.0, 20.0);
  auto est = gt;
  for (auto& sp : est) sp.T_w_b.translation() += Vec3(0.01, 0, 0);
  EvalConfig cfg;
  cfg.alignment.method = AlignMethod::None;
  const EvalResult r = evaluate(gt, est, cfg);
  const auto j = nlohmann::json::parse(toJson(r, true));
  EXPECT_EQ(j["format"], "gpeio eval v1");
  EXPECT_EQ(j["association"]["method"], "linear");  // no rates given
  EXPECT_FALSE(j.contains("nees"));  // no covariance given
  EXPECT_NEAR(j["windowed"]["trans_m"]["rmse"].get<double>(), 0.01, 1e-12);
  EXPECT_EQ(j["windowed"]["trans_per_pose_m"].size(), gt.size());
  EXPECT_EQ(j["association"]["n_matched"].get<std::size_t>(), gt.size());
  EXPECT_EQ(j["relative"].size(), 5u);
  const std::string text = toText(r);
  EXPECT_NE(text.find("ATE (SE3 on all poses)"), std::string::npos);
  EXPECT_NE(text.find("0.0100"), std::string::npos);
}

TEST(Evaluate, NoOverlapIsAnError) {
  const auto gt = makeTrajectory(2.0, 10.0);
  const auto est = makeTrajectory(2.0, 10.0, 100 * kSToNs);
  EvalConfig cfg;
  EXPECT_THROW(evaluate(gt, est, cfg), std::invalid_argument);
}

}  // namespace
}  // namespace gpeio::eval

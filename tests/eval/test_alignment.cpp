// Alignment: Umeyama SE(3)/Sim(3), yaw-only, first-pose, windows and the degenerate fallback.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "eval_test_utils.h"
#include "gpeio/eval/alignment.h"

namespace gpeio::eval {
namespace {

using testing::makeTrajectory;
using testing::randomPose;
using testing::transformAll;

std::vector<Vec3> randomPoints(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<Vec3> v(n);
  for (auto& p : v) p = Vec3(3 * n01(rng), 2 * n01(rng), n01(rng));
  return v;
}

TEST(Umeyama, RecoversKnownSim3AndSe3Exactly) {
  std::mt19937_64 rng(7);
  const auto src = randomPoints(rng, 50);
  const SE3d T = randomPose(rng, 5.0);
  for (double s : {1.0, 2.7}) {
    std::vector<Vec3> dst;
    for (const auto& x : src) dst.push_back(s * (T.so3() * x) + T.translation());
    const Similarity S = umeyama(src, dst, /*with_scale=*/s != 1.0);
    EXPECT_NEAR(S.s, s, 1e-12);
    EXPECT_LT((S.R - T.rotationMatrix()).norm(), 1e-12);
    EXPECT_LT((S.t - T.translation()).norm(), 1e-11);
  }
}

TEST(Umeyama, MatchesEigenUmeyamaOnNoisyPoints) {
  std::mt19937_64 rng(11);
  const auto src = randomPoints(rng, 80);
  const SE3d T = randomPose(rng, 2.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  Eigen::Matrix3Xd A(3, src.size()), B(3, src.size());
  std::vector<Vec3> dst;
  for (std::size_t i = 0; i < src.size(); ++i) {
    dst.push_back(1.3 * (T.so3() * src[i]) + T.translation() +
                  Vec3(noise(rng), noise(rng), noise(rng)));
    A.col(i) = src[i];
    B.col(i) = dst[i];
  }
  for (bool with_scale : {false, true}) {
    const Eigen::Matrix4d ref = Eigen::umeyama(A, B, with_scale);
    const Similarity S = umeyama(src, dst, with_scale);
    const double s_ref = std::cbrt(ref.topLeftCorner<3, 3>().determinant());
    EXPECT_NEAR(S.s, s_ref, 1e-10);
    EXPECT_LT((S.s * S.R - ref.topLeftCorner<3, 3>()).norm(), 1e-10);
    EXPECT_LT((S.t - ref.topRightCorner<3, 1>()).norm(), 1e-10);
  }
}

TEST(Umeyama, YawOnlyIsTheLeastSquaresYaw) {
  std::mt19937_64 rng(3);
  const auto src = randomPoints(rng, 40);
  // Exact yaw-only transform is recovered exactly.
  const Mat3 Rz = rotZ(1.1);
  const Vec3 t(0.5, -2.0, 0.3);
  std::vector<Vec3> dst;
  for (const auto& x : src) dst.push_back(Rz * x + t);
  Similarity S = umeyama(src, dst, false, /*yaw_only=*/true);
  EXPECT_LT((S.R - Rz).norm(), 1e-12);
  EXPECT_LT((S.t - t).norm(), 1e-12);
  // With roll/pitch in the true transform, the returned yaw minimises the cost.
  const Mat3 R = (Eigen::AngleAxisd(0.9, Vec3::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3::UnitX()))
                     .toRotationMatrix();
  dst.clear();
  for (const auto& x : src) dst.push_back(R * x + t);
  S = umeyama(src, dst, false, true);
  const double yaw = std::atan2(S.R(1, 0), S.R(0, 0));
  auto cost = [&](double y) {
    double c = 0;
    Vec3 mx = Vec3::Zero(), my = Vec3::Zero();
    for (std::size_t i = 0; i < src.size(); ++i) mx += src[i], my += dst[i];
    mx /= src.size();
    my /= src.size();
    for (std::size_t i = 0; i < src.size(); ++i)
      c += (dst[i] - my - rotZ(y) * (src[i] - mx)).squaredNorm();
    return c;
  };
  EXPECT_LT(cost(yaw), cost(yaw + 1e-3));
  EXPECT_LT(cost(yaw), cost(yaw - 1e-3));
  EXPECT_NEAR((cost(yaw + 1e-5) - cost(yaw - 1e-5)) / 2e-5, 0.0, 1e-6);
}

TEST(AlignTrajectory, RecoversKnownTransformForEveryPoseMethod) {
  const auto gt = makeTrajectory(10.0, 50.0);
  std::mt19937_64 rng(5);
  const SE3d T_gt_est = randomPose(rng, 3.0);
  const auto est = transformAll(T_gt_est.inverse(), gt);
  for (AlignMethod m : {AlignMethod::SE3, AlignMethod::Sim3, AlignMethod::SE3FirstPose}) {
    AlignmentConfig cfg;
    cfg.method = m;
    const AlignmentResult a = alignTrajectory(gt, est, cfg);
    EXPECT_FALSE(a.fallback) << toString(m);
    EXPECT_NEAR(a.scale, 1.0, 1e-10);
    EXPECT_LT((a.T_gt_est.rotationMatrix() - T_gt_est.rotationMatrix()).norm(), 1e-10) << toString(m);
    EXPECT_LT((a.T_gt_est.translation() - T_gt_est.translation()).norm(), 1e-9) << toString(m);
    for (std::size_t k = 0; k < gt.size(); k += 37) {
      const SE3d back = a.gtToEstimateFrame(gt[k].T_w_b);
      EXPECT_LT((back.translation() - est[k].T_w_b.translation()).norm(), 1e-9);
    }
  }
  // Yaw-only methods on a yaw-only transform.
  const SE3d T_yaw(SO3<double>::fromMatrix(rotZ(-2.0)), Vec3(1, 2, 3));
  const auto est_yaw = transformAll(T_yaw.inverse(), gt);
  for (AlignMethod m : {AlignMethod::PosYaw, AlignMethod::PosYawFirstPose}) {
    AlignmentConfig cfg;
    cfg.method = m;
    const AlignmentResult a = alignTrajectory(gt, est_yaw, cfg);
    EXPECT_LT((a.T_gt_est.rotationMatrix() - T_yaw.rotationMatrix()).norm(), 1e-10) << toString(m);
    EXPECT_LT((a.T_gt_est.translation() - T_yaw.translation()).norm(), 1e-9) << toString(m);
  }
}

TEST(AlignTrajectory, Sim3RecoversScale) {
  const auto gt = makeTrajectory(8.0, 40.0);
  std::mt19937_64 rng(9);
  const SE3d T = randomPose(rng, 2.0);
  const double s = 0.8;
  std::vector<StampedPose> est = gt;  // p_gt = s R p_est + t  =>  p_est = R^T (p_gt - t) / s
  for (auto& sp : est)
    sp.T_w_b = SE3d(T.so3().inverse() * sp.T_w_b.so3(),
                    (T.so3().inverse() * (sp.T_w_b.translation() - T.translation())) / s);
  AlignmentConfig cfg;
  cfg.method = AlignMethod::Sim3;
  const AlignmentResult a = alignTrajectory(gt, est, cfg);
  EXPECT_NEAR(a.scale, s, 1e-10);
  for (std::size_t k = 0; k < gt.size(); k += 13)
    EXPECT_LT((a.applyToPoint(est[k].T_w_b.translation()) - gt[k].T_w_b.translation()).norm(), 1e-9);
}

TEST(AlignTrajectory, WindowUsesOnlyTheFirstSeconds) {
  const auto gt = makeTrajectory(20.0, 50.0, /*t0=*/3 * kSToNs);
  std::mt19937_64 rng(13);
  const SE3d T_gt_est = randomPose(rng, 2.0);
  auto est = transformAll(T_gt_est.inverse(), gt);
  // Corrupt every pose after the first 5 s: a window-5 s fit must not see them.
  std::size_t n_in = 0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    if (gt[k].t_ns - gt.front().t_ns <= 5 * kSToNs) {
      ++n_in;
      continue;
    }
    est[k].T_w_b.translation() += Vec3(0.3 * k * 1e-2, -0.1, 0.05 * std::sin(k));
  }
  AlignmentConfig cfg;  // SE3, 5 s
  const AlignmentResult a = alignTrajectory(gt, est, cfg);
  EXPECT_EQ(a.n_used, n_in);
  EXPECT_EQ(a.t_begin_ns, gt.front().t_ns);
  EXPECT_EQ(a.t_end_ns, gt.front().t_ns + 5 * kSToNs);
  EXPECT_LT((a.T_gt_est.rotationMatrix() - T_gt_est.rotationMatrix()).norm(), 1e-10);
  EXPECT_LT((a.T_gt_est.translation() - T_gt_est.translation()).norm(), 1e-9);
  // The whole-trajectory fit is pulled away by the corrupted poses.
  cfg.window_ns = 0;
  const AlignmentResult all = alignTrajectory(gt, est, cfg);
  EXPECT_EQ(all.n_used, gt.size());
  EXPECT_GT((all.T_gt_est.translation() - T_gt_est.translation()).norm(), 1e-2);
}

TEST(AlignTrajectory, NearStaticWindowFallsBackToOrientationFit) {
  // Static for 6 s (tiny jitter), then moving.
  auto gt = makeTrajectory(15.0, 50.0);
  const SE3d hold = gt.front().T_w_b;
  for (auto& sp : gt)
    if (sp.t_ns <= 6 * kSToNs) {
      const double u = toSeconds(sp.t_ns);
      sp.T_w_b = hold * SE3d::exp((Vec6() << 1e-4 * std::sin(7 * u), 1e-4 * std::cos(5 * u), 0,
                                   0.05 * std::sin(u), 0.02 * u, 0.1 * u).finished());
    }
  std::mt19937_64 rng(17);
  const SE3d T_gt_est = randomPose(rng, 2.0);
  const auto est = transformAll(T_gt_est.inverse(), gt);
  for (AlignMethod m : {AlignMethod::SE3, AlignMethod::Sim3}) {
    AlignmentConfig cfg;
    cfg.method = m;
    const AlignmentResult a = alignTrajectory(gt, est, cfg);
    EXPECT_TRUE(a.fallback);
    EXPECT_EQ(a.method_used, "se3-orientation-fallback");
    EXPECT_FALSE(a.note.empty());
    EXPECT_LT(a.principal_std_m(1), cfg.min_extent_m);
    EXPECT_DOUBLE_EQ(a.scale, 1.0);
    EXPECT_LT((a.T_gt_est.rotationMatrix() - T_gt_est.rotationMatrix()).norm(), 1e-10);
    EXPECT_LT((a.T_gt_est.translation() - T_gt_est.translation()).norm(), 1e-9);
    cfg.allow_fallback = false;
    EXPECT_THROW(alignTrajectory(gt, est, cfg), std::invalid_argument);
  }
  const SE3d T_yaw(SO3<double>::fromMatrix(rotZ(0.7)), Vec3(-1, 0.5, 0.2));
  AlignmentConfig cfg;
  cfg.method = AlignMethod::PosYaw;
  const AlignmentResult a = alignTrajectory(gt, transformAll(T_yaw.inverse(), gt), cfg);
  EXPECT_TRUE(a.fallback);
  EXPECT_EQ(a.method_used, "posyaw-orientation-fallback");
  EXPECT_LT((a.T_gt_est.rotationMatrix() - T_yaw.rotationMatrix()).norm(), 1e-10);
  EXPECT_LT((a.T_gt_est.translation() - T_yaw.translation()).norm(), 1e-9);
}

TEST(AlignTrajectory, StraightLineWindowIsDegenerateForSe3ButNotForYaw) {
  std::vector<StampedPose> gt;
  for (int i = 0; i <= 300; ++i) {  // straight line along x at 0.5 m/s
    StampedPose sp;
    sp.t_ns = i * 20'000'000LL;
    sp.T_w_b = SE3d(SO3<double>::exp(Vec3(0, 0, 0.01 * i)), Vec3(0.01 * i, 0, 1));
    gt.push_back(sp);
  }
  AlignmentConfig cfg;
  EXPECT_TRUE(alignTrajectory(gt, gt, cfg).fallback);
  cfg.method = AlignMethod::PosYaw;
  const AlignmentResult a = alignTrajectory(gt, gt, cfg);
  EXPECT_FALSE(a.fallback);
  EXPECT_LT((a.T_gt_est.rotationMatrix() - Mat3::Identity()).norm(), 1e-12);
}

TEST(AlignTrajectory, PositionFitOnAThinWindowIsCheckedAgainstTheOrientations) {
  // A thin window: an ellipse of semi-axes 0.2 m (x) and 0.08 m (y), flat in z, like the
  // slow first 5 s of poster_6dof (principal spreads 0.17 / 0.05 / 0.01 m); its second
  // spread, 0.057 m, passes the 0.05 m degeneracy rule. The estimate's orientations are exact
  // and its position error is a correlated step of c = 3 mm in z across the thin axis,
  // e_z = c sign(y). The SE(3) fit tilts about x to absorb part of it: for a uniform phase it
  // turns by 4c / (pi b) (2.7 deg here) and leaves a residual of c sqrt(1 - 8 / pi^2). The
  // orientations say the rotation is the identity, so the check reports the whole tilt, which
  // every later pose would carry.
  const double a_m = 0.2, b_m = 0.08, c = 0.003;
  std::vector<StampedPose> gt, est;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double th = 2 * M_PI * (i + 0.5) / n;
    StampedPose sp;
    sp.t_ns = i * 1'000'000LL;  // 4 s, inside the 5 s window
    sp.T_w_b = SE3d(SO3d::exp(Vec3(0, 0, th)), Vec3(a_m * std::cos(th), b_m * std::sin(th), 1.0));
    gt.push_back(sp);
    sp.T_w_b.translation().z() += c * (std::sin(th) > 0 ? 1.0 : -1.0);
    est.push_back(sp);
  }
  AlignmentConfig cfg;  // SE3 on the first 5 s
  const AlignmentResult al = alignTrajectory(gt, est, cfg);
  ASSERT_FALSE(al.fallback);
  EXPECT_NEAR(al.fit_residual_m, c * std::sqrt(1 - 8 / (M_PI * M_PI)), 1e-5);
  const double tilt_deg = al.T_gt_est.so3().log().norm() * 180 / M_PI;
  EXPECT_NEAR(tilt_deg, 4 * c / (M_PI * b_m) * 180 / M_PI, 0.01);
  EXPECT_NEAR(al.rotation_vs_orientations_deg, tilt_deg, 1e-9);
  EXPECT_GT(al.rotation_vs_orientations_deg, 1.0);  // gpeio eval warns about this fit
  // With exact positions the position fit and the orientations agree.
  EXPECT_LT(alignTrajectory(gt, gt, cfg).rotation_vs_orientations_deg, 1e-6);
  // PosYaw cannot tilt: a z-only error leaves yaw exact, the residual is the error itself.
  cfg.method = AlignMethod::PosYaw;
  const AlignmentResult ay = alignTrajectory(gt, est, cfg);
  EXPECT_NEAR(ay.fit_residual_m, c, 1e-9);
  EXPECT_LT(ay.rotation_vs_orientations_deg, 1e-6);
  // First-pose alignments and None fit no positions: nothing to check.
  for (AlignMethod m : {AlignMethod::None, AlignMethod::SE3FirstPose, AlignMethod::PosYawFirstPose}) {
    cfg.method = m;
    EXPECT_EQ(alignTrajectory(gt, est, cfg).rotation_vs_orientations_deg, 0.0);
  }
}

TEST(AlignTrajectory, RejectsBadInput) {
  AlignmentConfig cfg;
  EXPECT_THROW(alignTrajectory({}, {}, cfg), std::invalid_argument);
  const auto gt = makeTrajectory(1.0, 10.0);
  EXPECT_THROW(alignTrajectory(gt, std::vector<StampedPose>(gt.begin(), gt.end() - 1), cfg),
               std::invalid_argument);
  EXPECT_THROW(parseAlignMethod("affine"), std::runtime_error);
  EXPECT_EQ(parseAlignMethod(toString(AlignMethod::PosYawFirstPose)), AlignMethod::PosYawFirstPose);
}

}  // namespace
}  // namespace gpeio::eval

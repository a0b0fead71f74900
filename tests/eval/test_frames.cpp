// Ground truth of the camera frame (ECD, MVSEC) against a body-frame estimate: the estimate is
// converted with T_b_c before association and alignment (changePoseFrame).
#include <gtest/gtest.h>

#include <random>

#include "eval_test_utils.h"
#include "gpeio/eval/evaluate.h"

namespace gpeio::eval {
namespace {

using testing::makeTrajectory;

// The ECD DAVIS240C's camera -> IMU transform (estimator/core/calib/ecd_davis240c.yaml), 3.4 cm.
SE3d ecdTbc() {
  return SE3d(SO3d::exp(Vec3(-0.0093, 0.0064, 0.0122)), Vec3(0.0067, 0.0007, 0.0343));
}

EvalConfig config(AlignMethod m) {
  EvalConfig c;
  c.alignment.method = m;
  c.compute_relative = false;
  return c;
}

/// The body trajectory with exact rotations and N(0, sigma^2) position errors.
std::vector<StampedPose> withPositionNoise(std::vector<StampedPose> v, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  for (auto& p : v) p.T_w_b.translation() += Vec3(n(rng), n(rng), n(rng));
  return v;
}

/// ... and rotation errors of sigma_rad per axis on top.
std::vector<StampedPose> withRotationNoise(std::vector<StampedPose> v, double sigma_rad, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sigma_rad);
  for (auto& p : v) p.T_w_b.so3() = p.T_w_b.so3() * SO3d::exp(Vec3(n(rng), n(rng), n(rng)));
  return v;
}

TEST(PoseFrames, ChangingToTheCameraAndBackGivesTheBodyPosesAndCovariances) {
  const auto body = makeTrajectory(2.0, 50.0);
  const SE3d T_b_c = ecdTbc();
  const auto cam = changePoseFrame(body, T_b_c);
  ASSERT_EQ(cam.size(), body.size());
  EXPECT_LT((cam[7].T_w_b.translation() - (body[7].T_w_b * T_b_c.translation())).norm(), 1e-15);
  const auto back = changePoseFrame(cam, T_b_c.inverse());
  for (std::size_t i = 0; i < body.size(); ++i)
    EXPECT_LT((back[i].T_w_b.matrix() - body[i].T_w_b.matrix()).norm(), 1e-12);
  Mat6 P = Mat6::Identity() * 1e-4;
  P(0, 3) = P(3, 0) = 2e-5;
  const std::vector<StampedCovariance> covs = {{0, P}};
  const auto P_c = changeCovarianceFrame(covs, T_b_c);
  const auto P_b = changeCovarianceFrame(P_c, T_b_c.inverse());
  EXPECT_LT((P_b[0].P - P).norm(), 1e-16);
  // A pure position perturbation of the body moves the camera by R_c_b rho.
  Mat6 Pp = Mat6::Zero();
  Pp(0, 0) = 1;
  const Mat6 Pc = changeCovarianceFrame({{0, Pp}}, T_b_c)[0].P;
  const Vec3 r = T_b_c.so3().inverse() * Vec3::UnitX();
  EXPECT_LT((Pc.topLeftCorner<3, 3>() - r * r.transpose()).norm(), 1e-12);
}

TEST(PoseFrames, AnExactEstimateAgainstCameraTruthHasZeroErrorOnlyOnceConverted) {
  const auto body = makeTrajectory(20.0, 100.0);
  const SE3d T_b_c = ecdTbc();
  const auto gt_cam = changePoseFrame(body, T_b_c);
  const EvalConfig cfg = config(AlignMethod::SE3);
  const EvalResult like = evaluate(gt_cam, changePoseFrame(body, T_b_c), cfg);
  EXPECT_LT(like.ate.trans_m.rmse, 1e-9);
  EXPECT_LT(like.ate.rot_deg.rmse, 1e-7);
  // Comparing the body estimate with camera truth directly (unlike frames) leaves the lever
  // arm: the rotating 3.4 cm offset cannot be aligned away.
  const EvalResult unlike = evaluate(gt_cam, body, cfg);
  EXPECT_GT(unlike.ate.trans_m.rmse, 0.005);  // 8 mm: the yaw rotates the 6.7 mm x offset
  EXPECT_LT(unlike.ate.trans_m.rmse, T_b_c.translation().norm() + 1e-9);
}

TEST(PoseFrames, CameraFrameEvaluationGivesTheBodyFrameMetricsForExactRotations) {
  // Position errors only: p_gt_c - p_est_c = p_gt_b - p_est_b exactly when R_est = R_gt, so
  // without an alignment every metric is that of the body-frame evaluation.
  const auto body = makeTrajectory(20.0, 100.0);
  const auto est = withPositionNoise(body, 0.02, 7);
  const SE3d T_b_c = ecdTbc();
  const EvalConfig cfg = config(AlignMethod::None);
  const EvalResult b = evaluate(body, est, cfg);
  const EvalResult c = evaluate(changePoseFrame(body, T_b_c), changePoseFrame(est, T_b_c), cfg);
  ASSERT_EQ(b.n_matched, c.n_matched);
  EXPECT_NEAR(c.windowed.trans_m.rmse, b.windowed.trans_m.rmse, 1e-12);
  EXPECT_NEAR(c.windowed.trans_m.max, b.windowed.trans_m.max, 1e-12);
  EXPECT_NEAR(c.windowed.rot_deg.rmse, b.windowed.rot_deg.rmse, 1e-9);
}

TEST(PoseFrames, CameraFrameRotationErrorsEqualTheBodyFrameOnesUnderAFirstPoseAlignment) {
  // The first-pose SE(3) alignment is frame-independent (T_gt0 T_b_c (T_est0 T_b_c)^-1 =
  // T_gt0 T_est0^-1), and a rotation error's angle is unchanged by the conjugation with R_b_c;
  // the position errors differ by at most |t_b_c| times the rotation error (the lever arm).
  const auto body = makeTrajectory(20.0, 100.0);
  const auto est = withRotationNoise(withPositionNoise(body, 0.02, 3), 0.01, 4);
  const SE3d T_b_c = ecdTbc();
  const EvalConfig cfg = config(AlignMethod::SE3FirstPose);
  const EvalResult b = evaluate(body, est, cfg);
  const EvalResult c = evaluate(changePoseFrame(body, T_b_c), changePoseFrame(est, T_b_c), cfg);
  EXPECT_NEAR(c.windowed.rot_deg.rmse, b.windowed.rot_deg.rmse, 1e-9);
  EXPECT_NEAR(c.windowed.rot_deg.max, b.windowed.rot_deg.max, 1e-9);
  const double lever = T_b_c.translation().norm() * b.windowed.rot_deg.max * M_PI / 180.0;
  EXPECT_LE(std::abs(c.windowed.trans_m.rmse - b.windowed.trans_m.rmse), lever);
  EXPECT_GT(std::abs(c.windowed.trans_m.rmse - b.windowed.trans_m.rmse), 0.0);
}

}  // namespace
}  // namespace gpeio::eval

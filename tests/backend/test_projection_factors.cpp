// Analytic Jacobians of the back-end projection factors vs numeric differentiation through
// the SE(3) manifold (ceres::GradientChecker), and zero residual on exact data.
#include <ceres/gradient_checker.h>

#include <cmath>
#include <iostream>
#include <string>

#include "../inertial/test_motion.h"
#include "gpeio/backend/projection_factors.h"
#include "gpeio/core/manifolds.h"
#include "test_support.h"

namespace gpeio::backend {
namespace {

ProjectionModel model() {
  ProjectionModel m;
  m.T_b_c = SE3d(SO3d::exp(Vec3(0.01, -0.02, 0.005)), Vec3(0.006, 0.0007, 0.034));
  m.focal_px = 200;
  m.sigma_px = 0.5;
  return m;
}

Eigen::Vector2d measure(const ProjectionModel& m, const SE3d& T_w_b, const Vec3& l) {
  const Vec3 p_c = (T_w_b * m.T_b_c).inverse() * l;
  return Eigen::Vector2d(p_c.x() / p_c.z(), p_c.y() / p_c.z());
}

/// One CT-IMU interval [0.40, 0.45] s of the test motion, its knots as Ceres parameters, the
/// WNOA pose at tau = 0.43 s and a landmark seen from there.
struct CtInterval {
  test::TestMotion motion{1.0};
  ProjectionModel m = model();
  Timestamp tau = fromSeconds(0.43);
  WnoaInterpolator interp{fromSeconds(0.40), fromSeconds(0.45)};
  std::array<double, 7> T1, T2;
  Vec6 w1 = motion.bodyTwist(0.40), w2 = motion.bodyTwist(0.45);
  SE3d T_tau;
  Vec3 l;
  CtInterval() {
    se3ToParams(motion.pose(0.40), T1.data());
    se3ToParams(motion.pose(0.45), T2.data());
    interp.interpolate(tau, motion.pose(0.40), w1, motion.pose(0.45), w2, &T_tau, nullptr);
    l = motion.pose(0.43) * (m.T_b_c * Vec3(0.3, -0.2, 3.0));
  }
  double residualNorm(const CtProjectionFactor& f) const {
    const double* p[5] = {T1.data(), w1.data(), T2.data(), w2.data(), l.data()};
    double r[2];
    EXPECT_TRUE(f.Evaluate(p, r, nullptr));
    return std::hypot(r[0], r[1]);
  }
  /// ceres::GradientChecker at knots and landmark moved off the exact point.
  bool jacobiansMatchNumeric(const CtProjectionFactor& f, std::string* log) const {
    std::array<double, 7> T1p, T2p;
    Vec6 d;
    d << 0.01, -0.02, 0.005, 0.01, 0.02, -0.015;
    se3ToParams(motion.pose(0.40) * SE3d::exp(d), T1p.data());
    se3ToParams(motion.pose(0.45) * SE3d::exp(-d), T2p.data());
    const Vec3 lp = l + Vec3(0.05, -0.03, 0.1);
    SE3Manifold se3;
    std::vector<const ceres::Manifold*> mans = {&se3, nullptr, &se3, nullptr, nullptr};
    ceres::GradientChecker checker(&f, &mans, ceres::NumericDiffOptions());
    ceres::GradientChecker::ProbeResults res;
    const double* pp[5] = {T1p.data(), w1.data(), T2p.data(), w2.data(), lp.data()};
    const bool ok = checker.Probe(pp, 1e-6, &res);
    *log = res.error_log;
    return ok;
  }
};

TEST(ProjectionFactors, CtFactorJacobiansAndExactResidual) {
  const CtInterval c;
  // Measurement consistent with the interpolated pose -> zero residual.
  const CtProjectionFactor f(c.m, c.interp.coefficients(c.tau), measure(c.m, c.T_tau, c.l));
  EXPECT_NEAR(c.residualNorm(f), 0, 1e-9);
  std::string log;
  EXPECT_TRUE(c.jacobiansMatchNumeric(f, &log)) << log;
}

TEST(ProjectionFactors, CtFactorWithSharedSegmentCacheIsBitIdentical) {
  // Two observations of one interval share a WnoaSegmentCache; every evaluation (with and
  // without Jacobians, before and after the knots move) equals the uncached factor's exactly.
  const test::TestMotion motion(1.0);
  const ProjectionModel m = model();
  const Timestamp t1 = fromSeconds(0.40), t2 = fromSeconds(0.45);
  const WnoaInterpolator interp(t1, t2);
  std::array<double, 7> T1, T2;
  se3ToParams(motion.pose(0.40), T1.data());
  se3ToParams(motion.pose(0.45), T2.data());
  Vec6 w1 = motion.bodyTwist(0.40), w2 = motion.bodyTwist(0.45);
  Vec3 l = motion.pose(0.43) * (m.T_b_c * Vec3(0.3, -0.2, 3.0));
  const Eigen::Vector2d xn(0.1, -0.05);
  auto cache = std::make_shared<WnoaSegmentCache>();
  const Timestamp taus[2] = {fromSeconds(0.41), fromSeconds(0.437)};
  std::vector<std::unique_ptr<CtProjectionFactor>> cached, plain;
  for (Timestamp tau : taus) {
    cached.push_back(std::make_unique<CtProjectionFactor>(m, interp.coefficients(tau), xn, cache));
    plain.push_back(std::make_unique<CtProjectionFactor>(m, interp.coefficients(tau), xn));
  }
  const double* p[5] = {T1.data(), w1.data(), T2.data(), w2.data(), l.data()};
  auto evaluate = [&](const CtProjectionFactor& f, bool jac) {
    std::vector<double> out(2 + 2 * (7 + 6 + 7 + 6 + 3));
    double* J[5] = {&out[2], &out[16], &out[28], &out[42], &out[54]};
    EXPECT_TRUE(f.Evaluate(p, out.data(), jac ? J : nullptr));
    if (!jac) out.resize(2);
    return out;
  };
  for (int round = 0; round < 3; ++round) {
    for (bool jac : {true, false, true})
      for (int i = 0; i < 2; ++i)
        EXPECT_EQ(evaluate(*cached[i], jac), evaluate(*plain[i], jac))
            << "round " << round << " obs " << i << " jacobians " << jac;
    // Move the knots (and the landmark, which is not part of the key).
    se3ToParams(motion.pose(0.40) * SE3d::exp(Vec6::Constant(0.003 * (round + 1))), T1.data());
    w2[4] += 0.01;
    l[0] += 0.02;
  }
  SE3Manifold se3;
  std::vector<const ceres::Manifold*> mans = {&se3, nullptr, &se3, nullptr, nullptr};
  ceres::GradientChecker checker(cached[1].get(), &mans, ceres::NumericDiffOptions());
  ceres::GradientChecker::ProbeResults res;
  EXPECT_TRUE(checker.Probe(p, 1e-6, &res)) << res.error_log;
}

/// The test motion's IMU (biases b_a, b_g) preintegrated over [0.40 s, 0.45 s], at 0.433 s.
struct PreintCase {
  const test::TestMotion motion{1.0};
  const ProjectionModel m = model();
  const Vec3 b_a{0.02, -0.01, 0.03}, b_g{0.003, -0.002, 0.001};
  PreintegratedImu pim;
  PreintCase() {
    const auto imu = motion.imuSamples(0, fromSeconds(0.6), 1000.0, b_a, b_g);
    Preintegrator pre(PreintegrationConfig{}, b_a, b_g);
    pre.integrate(imu, fromSeconds(0.40), fromSeconds(0.45));
    pim = pre.at(fromSeconds(0.433));
  }
};

TEST(ProjectionFactors, PreintFactorJacobiansAndExactResidual) {
  const PreintCase c;
  const test::TestMotion& motion = c.motion;
  const ProjectionModel& m = c.m;
  const Vec3 &b_a = c.b_a, &b_g = c.b_g;
  const PreintegratedImu& pim = c.pim;
  std::array<double, 7> Ta;
  se3ToParams(motion.pose(0.40), Ta.data());
  Vec3 va = motion.velocity(0.40);
  Vec6 bias;
  bias << b_a, b_g;
  const Vec3 g = test::TestMotion::gravity();
  // The preintegrated pose reproduces the true pose at tau (midpoint scheme, 1 kHz).
  const SE3d T_pred = preintPose(pim, g, motion.pose(0.40), va, bias);
  EXPECT_LT((T_pred.translation() - motion.position(0.433)).norm(), 1e-5);
  EXPECT_LT((motion.rotation(0.433).inverse() * T_pred.so3()).log().norm(), 1e-5);
  const Vec3 l = motion.pose(0.433) * (m.T_b_c * Vec3(-0.4, 0.1, 2.5));
  PreintProjectionFactor f(m, pim, g, measure(m, T_pred, l));
  const double* p[4] = {Ta.data(), va.data(), bias.data(), l.data()};
  double r[2];
  ASSERT_TRUE(f.Evaluate(p, r, nullptr));
  EXPECT_NEAR(std::hypot(r[0], r[1]), 0, 1e-9);
  // Jacobians away from the linearisation bias and the truth.
  Vec6 d;
  d << -0.02, 0.01, 0.03, 0.02, -0.01, 0.015;
  std::array<double, 7> Tap;
  se3ToParams(motion.pose(0.40) * SE3d::exp(d), Tap.data());
  Vec3 vap = va + Vec3(0.1, -0.05, 0.02);
  Vec6 biasp = bias + 0.01 * Vec6::Ones();
  const Vec3 lp = l + Vec3(0.05, 0.02, -0.1);
  SE3Manifold se3;
  std::vector<const ceres::Manifold*> mans = {&se3, nullptr, nullptr, nullptr};
  ceres::GradientChecker checker(&f, &mans, ceres::NumericDiffOptions());
  ceres::GradientChecker::ProbeResults res;
  const double* pp[4] = {Tap.data(), vap.data(), biasp.data(), lp.data()};
  EXPECT_TRUE(checker.Probe(pp, 1e-6, &res)) << res.error_log;

  // The fixed-bias variant: same residual and T / v / l Jacobians as the full factor at the
  // bias it reads, its own Jacobians numeric-checked, and it follows the bias it points at.
  const Eigen::Matrix2d W = (Eigen::Matrix2d() << 1.2, 0.1, 0.0, 0.9).finished();
  PreintProjectionFactor full(m, pim, g, measure(m, T_pred, l), W);
  PreintProjectionFactorFixedBias fixed(m, pim, g, measure(m, T_pred, l), biasp.data(), W);
  double r_full[2], r_fixed[2];
  double jf0[14], jf1[6], jf2[12], jf3[6], jx0[14], jx1[6], jx2[6];
  double* jac_full[4] = {jf0, jf1, jf2, jf3};
  double* jac_fixed[3] = {jx0, jx1, jx2};
  const double* pf[3] = {Tap.data(), vap.data(), lp.data()};
  ASSERT_TRUE(full.Evaluate(pp, r_full, jac_full));
  ASSERT_TRUE(fixed.Evaluate(pf, r_fixed, jac_fixed));
  for (int i = 0; i < 2; ++i) EXPECT_DOUBLE_EQ(r_full[i], r_fixed[i]);
  for (int i = 0; i < 14; ++i) EXPECT_DOUBLE_EQ(jf0[i], jx0[i]);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(jf1[i], jx1[i]);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(jf3[i], jx2[i]);
  std::vector<const ceres::Manifold*> mans3 = {&se3, nullptr, nullptr};
  ceres::GradientChecker checker3(&fixed, &mans3, ceres::NumericDiffOptions());
  EXPECT_TRUE(checker3.Probe(pf, 1e-6, &res)) << res.error_log;
  biasp[5] += 0.02;  // the factor reads the bias at each evaluation
  double r_moved[2];
  ASSERT_TRUE(fixed.Evaluate(pf, r_moved, nullptr));
  EXPECT_GT(std::hypot(r_moved[0] - r_fixed[0], r_moved[1] - r_fixed[1]), 1e-4);
}

TEST(ProjectionFactors, PreintFactorReusingItsBiasTermsIsBitIdenticalToAFreshOne) {
  const PreintCase c;
  const Vec3 g = test::TestMotion::gravity();
  std::array<double, 7> Ta;
  se3ToParams(c.motion.pose(0.40) * SE3d::exp(0.01 * Vec6::Ones()), Ta.data());
  const Vec3 va = c.motion.velocity(0.40) + Vec3(0.1, -0.05, 0.02);
  const Vec3 l = c.motion.pose(0.433) * (c.m.T_b_c * Vec3(-0.4, 0.1, 2.5));
  const Eigen::Vector2d xn(0.01, -0.02);
  Vec6 b1, b2;
  b1 << c.b_a, c.b_g;
  b2 = b1 + 0.01 * Vec6::Ones();
  PreintProjectionFactor reused(c.m, c.pim, g, xn);
  // The same bias again (cost then Jacobians, as Ceres evaluates an accepted point), another
  // bias, a bias differing in one bit only, and the first again.
  Vec6 b3 = b1;
  b3[4] = std::nextafter(b3[4], 1.0);
  for (const Vec6* b : {&b1, &b1, &b2, &b3, &b1}) {
    const double* p[4] = {Ta.data(), va.data(), b->data(), l.data()};
    PreintProjectionFactor fresh(c.m, c.pim, g, xn);
    double r_a[2], r_b[2], ja[4][21], jb[4][21];
    double* jac_a[4] = {ja[0], ja[1], ja[2], ja[3]};
    double* jac_b[4] = {jb[0], jb[1], jb[2], jb[3]};
    ASSERT_TRUE(reused.Evaluate(p, r_a, jac_a));
    ASSERT_TRUE(fresh.Evaluate(p, r_b, jac_b));
    for (int i = 0; i < 2; ++i) ASSERT_EQ(r_a[i], r_b[i]);
    const int sizes[4] = {14, 6, 12, 6};
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < sizes[k]; ++i) ASSERT_EQ(ja[k][i], jb[k][i]) << "block " << k;
  }
}

TEST(ProjectionFactors, DistortionWhiteningGivesDistortedPixelResiduals) {
  // W * (f / sigma) * (xn_pred - xn_meas) must equal the residual in the distorted image,
  // (pixel(xn_pred) - pixel(xn_meas)) / sigma, to first order in the offset.
  const CameraModel cam = test::ecdDavis240();
  const double f = 0.5 * (cam.fx + cam.fy), sigma = 0.5;
  double max_gain = 0;
  for (const Eigen::Vector2d& uv : {Eigen::Vector2d(120, 100), Eigen::Vector2d(20, 15),
                                   Eigen::Vector2d(230, 170), Eigen::Vector2d(5, 90)}) {
    const Eigen::Vector2d xn = cam.undistortToNormalized(uv);
    const Eigen::Matrix2d W = distortionWhitening(cam, xn, f);
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(1e-4, 0), Eigen::Vector2d(0, 1e-4),
                                    Eigen::Vector2d(-7e-5, 6e-5)}) {
      const Eigen::Vector2d dx = cam.distortNormalized(xn + d) - cam.distortNormalized(xn);
      const Eigen::Vector2d r_pix(cam.fx * dx.x() / sigma, cam.fy * dx.y() / sigma);
      const Eigen::Vector2d r_w = W * (f / sigma) * d;
      EXPECT_NEAR((r_w - r_pix).norm(), 0, 1e-3 * r_pix.norm()) << uv.transpose();
    }
    // Information relative to the isotropic f/sigma model: below 1 off-centre (barrel).
    max_gain = std::max(max_gain, 1.0 / std::sqrt((W.transpose() * W).determinant()));
  }
  // At the corners the isotropic model over-weights the information (det) by 2.05x.
  std::cout << "largest information over-weighting of the isotropic model: " << max_gain << "\n";
  EXPECT_GT(max_gain, 1.8);
  // No distortion, equal focal lengths: identity.
  CameraModel pin = cam;
  pin.distortion = Distortion::None;
  pin.fy = pin.fx;
  EXPECT_NEAR((distortionWhitening(pin, Eigen::Vector2d(0.4, -0.3), pin.fx) -
               Eigen::Matrix2d::Identity()).norm(), 0, 1e-15);
}

TEST(ProjectionFactors, CtFactorWithWhiteningJacobians) {
  const test::TestMotion motion(1.0);
  const ProjectionModel m = model();
  const Timestamp t1 = fromSeconds(0.40), t2 = fromSeconds(0.45), tau = fromSeconds(0.42);
  std::array<double, 7> T1, T2;
  se3ToParams(motion.pose(0.40) * SE3d::exp(Vec6::Constant(0.01)), T1.data());
  se3ToParams(motion.pose(0.45), T2.data());
  Vec6 w1 = motion.bodyTwist(0.40), w2 = motion.bodyTwist(0.45);
  const WnoaInterpolator interp(t1, t2);
  const Vec3 l = motion.pose(0.42) * (m.T_b_c * Vec3(0.3, -0.2, 3.0));
  const Eigen::Vector2d xn(0.5, -0.4);
  const Eigen::Matrix2d W = distortionWhitening(test::ecdDavis240(), xn, 199.0);
  CtProjectionFactor plain(m, interp.coefficients(tau), xn);
  CtProjectionFactor whitened(m, interp.coefficients(tau), xn, nullptr, W);
  const double* p[5] = {T1.data(), w1.data(), T2.data(), w2.data(), l.data()};
  double r0[2], r1[2];
  ASSERT_TRUE(plain.Evaluate(p, r0, nullptr));
  ASSERT_TRUE(whitened.Evaluate(p, r1, nullptr));
  EXPECT_NEAR((Eigen::Vector2d(r1[0], r1[1]) - W * Eigen::Vector2d(r0[0], r0[1])).norm(), 0, 1e-12);
  SE3Manifold se3;
  std::vector<const ceres::Manifold*> mans = {&se3, nullptr, &se3, nullptr, nullptr};
  ceres::GradientChecker checker(&whitened, &mans, ceres::NumericDiffOptions());
  ceres::GradientChecker::ProbeResults res;
  EXPECT_TRUE(checker.Probe(p, 1e-6, &res)) << res.error_log;
}

TEST(ProjectionFactors, TrackOffsetFactorAddsTheOffsetThroughItsWhiteningAndItsJacobiansMatchNumeric) {
  const CtInterval c;
  const Eigen::Vector2d xn = measure(c.m, c.T_tau, c.l) + Eigen::Vector2d(0.004, -0.003);
  Eigen::Matrix2d W, M;
  W << 1.3, 0.2, -0.1, 0.9;
  M << 0.8, 0.1, 0.05, 0.7;
  const CtProjectionFactor plain(c.m, c.interp.coefficients(c.tau), xn, nullptr, W);
  const TrackOffsetFactor f(new CtProjectionFactor(c.m, c.interp.coefficients(c.tau), xn, nullptr, W), M);
  ASSERT_EQ(f.parameter_block_sizes(), (std::vector<int32_t>{7, 6, 7, 6, 5}));
  const std::array<double, 5> x = {c.l.x(), c.l.y(), c.l.z(), 0.7, -1.2};
  const double* p3[5] = {c.T1.data(), c.w1.data(), c.T2.data(), c.w2.data(), c.l.data()};
  const double* p5[5] = {c.T1.data(), c.w1.data(), c.T2.data(), c.w2.data(), x.data()};
  double r3[2], r5[2];
  ASSERT_TRUE(plain.Evaluate(p3, r3, nullptr));
  ASSERT_TRUE(f.Evaluate(p5, r5, nullptr));
  const Eigen::Vector2d expect = Eigen::Vector2d(r3[0], r3[1]) + M * Eigen::Vector2d(0.7, -1.2);
  EXPECT_NEAR((Eigen::Vector2d(r5[0], r5[1]) - expect).norm(), 0, 1e-12);
  SE3Manifold se3;
  std::vector<const ceres::Manifold*> mans = {&se3, nullptr, &se3, nullptr, nullptr};
  ceres::GradientChecker checker(&f, &mans, ceres::NumericDiffOptions());
  ceres::GradientChecker::ProbeResults res;
  EXPECT_TRUE(checker.Probe(p5, 1e-6, &res)) << res.error_log;
}

TEST(ProjectionFactors, TrackOffsetPriorWeighsTheOffsetByItsShareAndLeavesThePointFree) {
  const TrackOffsetPrior f(0.25);
  const std::array<double, 5> x = {1.0, -2.0, 3.0, 0.5, -0.25};
  const double* p[1] = {x.data()};
  double r[2], J[10];
  double* jac[1] = {J};
  ASSERT_TRUE(f.Evaluate(p, r, jac));
  EXPECT_DOUBLE_EQ(r[0], 1.0);   // 0.5 / sqrt(0.25)
  EXPECT_DOUBLE_EQ(r[1], -0.5);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(J[c], 0) << c;
  std::vector<const ceres::Manifold*> mans = {nullptr};
  ceres::GradientChecker checker(&f, &mans, ceres::NumericDiffOptions());
  ceres::GradientChecker::ProbeResults res;
  EXPECT_TRUE(checker.Probe(p, 1e-6, &res)) << res.error_log;
}

TEST(ProjectionFactors, PointBehindCameraIsRejected) {
  const ProjectionModel m = model();
  Eigen::Vector2d r;
  EXPECT_FALSE(projectLandmark(m, SE3d(), Vec3(0, 0, -2), Eigen::Vector2d::Zero(), &r, nullptr, nullptr));
}

}  // namespace
}  // namespace gpeio::backend

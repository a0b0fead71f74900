// Property tests of SO(3)/SE(3): exp/log round trips (incl. near 0 and near pi), adjoint,
// hat/vee, and the left/right Jacobians and their inverses against numeric differentiation.
#include <ceres/jet.h>

#include <random>

#include "gpeio/core/se3.h"
#include "test_support.h"

namespace gpeio {
namespace {

std::vector<Vec3> testRotationVectors() {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Vec3> out = {Vec3::Zero(), Vec3(1e-9, 0, 0), Vec3(1e-5, -2e-5, 3e-6),
                           Vec3(0.005, 0.002, -0.001), Vec3(0.05, 0.02, -0.01),
                           Vec3(0, 0, M_PI - 1e-9), Vec3(0, M_PI - 1e-4, 0),
                           Vec3(1, 1, 1).normalized() * (M_PI - 1e-6)};
  for (int i = 0; i < 20; ++i) {
    Vec3 v(n(rng), n(rng), n(rng));
    out.push_back(v.normalized() * std::uniform_real_distribution<double>(0.0, 3.1)(rng));
  }
  return out;
}

TEST(SO3, ExpLogRoundTrip) {
  for (const Vec3& phi : testRotationVectors()) {
    const SO3d R = SO3d::exp(phi);
    EXPECT_NEAR((R.matrix() * R.matrix().transpose() - Mat3::Identity()).norm(), 0, 1e-12);
    EXPECT_NEAR((R.log() - phi).norm(), 0, 1e-9) << phi.transpose();
    // exp(log(R)) = R
    EXPECT_NEAR((SO3d::exp(R.log()).matrix() - R.matrix()).norm(), 0, 1e-12);
    // Agrees with Eigen's AngleAxis.
    if (phi.norm() > 0) {
      const Mat3 Re = Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix();
      EXPECT_NEAR((Re - R.matrix()).norm(), 0, 1e-12);
    }
  }
}

TEST(SO3, LogAtExactlyPi) {
  const SO3d R(Eigen::Quaterniond(0, 0, 0, 1));
  EXPECT_NEAR(R.log().norm(), M_PI, 1e-12);
  EXPECT_NEAR((SO3d::exp(R.log()).matrix() - R.matrix()).norm(), 0, 1e-12);
}

TEST(SO3, HatVeeAndAdjoint) {
  const Vec3 a(0.3, -0.2, 0.7), b(-1.0, 0.5, 2.0);
  EXPECT_NEAR((hat<double>(a) * b - a.cross(b)).norm(), 0, 1e-15);
  EXPECT_NEAR((vee<double>(hat<double>(a)) - a).norm(), 0, 1e-15);
  const SO3d R = SO3d::exp(Vec3(0.4, 0.1, -0.9));
  const SO3d lhs = R * SO3d::exp(a) * R.inverse();
  EXPECT_NEAR((lhs.matrix() - SO3d::exp(R.Adj() * a).matrix()).norm(), 0, 1e-12);
}

TEST(SO3, JacobiansMatchNumeric) {
  for (const Vec3& phi : testRotationVectors()) {
    if (phi.norm() > 3.0) continue;  // numeric differentiation of Log wraps near pi
    // Right Jacobian: Log(Exp(phi)^-1 Exp(phi + d)) = J_r d.
    const Eigen::MatrixXd Jr_num = test::numericJacobian(
        [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
          return (SO3d::exp(phi).inverse() * SO3d::exp(phi + Vec3(d))).log();
        },
        3);
    EXPECT_NEAR((Jr_num - SO3d::rightJacobian(phi)).norm(), 0, 1e-7) << phi.transpose();
    const Eigen::MatrixXd Jl_num = test::numericJacobian(
        [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
          return (SO3d::exp(phi + Vec3(d)) * SO3d::exp(phi).inverse()).log();
        },
        3);
    EXPECT_NEAR((Jl_num - SO3d::leftJacobian(phi)).norm(), 0, 1e-7);
    EXPECT_NEAR((SO3d::rightJacobian(phi) * SO3d::rightJacobianInverse(phi) - Mat3::Identity())
                    .norm(),
                0, 1e-9);
    EXPECT_NEAR(
        (SO3d::leftJacobian(phi) * SO3d::leftJacobianInverse(phi) - Mat3::Identity()).norm(), 0,
        1e-9);
    // Identity J_l(phi) = R J_r(phi).
    EXPECT_NEAR((SO3d::leftJacobian(phi) - SO3d::exp(phi).matrix() * SO3d::rightJacobian(phi))
                    .norm(),
                0, 1e-12);
  }
}

std::vector<Vec6> testTwists() {
  std::vector<Vec6> out;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const Vec3& phi : testRotationVectors()) {
    Vec6 xi;
    xi << n(rng), n(rng), n(rng), phi;
    out.push_back(xi);
  }
  return out;
}

TEST(SE3, ExpLogRoundTripAndMatrixExp) {
  for (const Vec6& xi : testTwists()) {
    const SE3d T = SE3d::exp(xi);
    EXPECT_NEAR((T.log() - xi).norm(), 0, 1e-8) << xi.transpose();
    // Compare with a truncated-series matrix exponential.
    const Eigen::Matrix4d X = SE3d::hat6(xi);
    Eigen::Matrix4d E = Eigen::Matrix4d::Identity(), term = Eigen::Matrix4d::Identity();
    for (int k = 1; k < 40; ++k) {
      term = term * X / k;
      E += term;
    }
    EXPECT_NEAR((E - T.matrix()).norm(), 0, 1e-8);
    EXPECT_NEAR((SE3d::vee6(X) - xi).norm(), 0, 1e-15);
  }
}

TEST(SE3, GroupOpsAndAdjoint) {
  Vec6 a, b;
  a << 0.5, -1.0, 2.0, 0.3, -0.4, 0.8;
  b << -0.2, 0.7, 0.1, -0.6, 0.2, 0.1;
  const SE3d T = SE3d::exp(a);
  EXPECT_NEAR(((T * T.inverse()).matrix() - Eigen::Matrix4d::Identity()).norm(), 0, 1e-12);
  const Vec3 p(1, 2, 3);
  EXPECT_NEAR(((T * p) - (T.matrix() * p.homogeneous()).head<3>()).norm(), 0, 1e-12);
  const SE3d lhs = T * SE3d::exp(b) * T.inverse();
  EXPECT_NEAR((lhs.matrix() - SE3d::exp(T.Adj() * b).matrix()).norm(), 0, 1e-10);
  // curlyhat is the derivative of Ad(Exp(t a)) at t = 0.
  const double eps = 1e-6;
  const Mat6 dAd = (SE3d::exp(eps * a).Adj() - SE3d::exp(-eps * a).Adj()) / (2 * eps);
  EXPECT_NEAR((dAd - SE3d::curlyhat(a)).norm(), 0, 1e-7);
}

TEST(SE3, JacobiansMatchNumeric) {
  for (const Vec6& xi : testTwists()) {
    if (xi.tail<3>().norm() > 3.0) continue;
    const Eigen::MatrixXd Jr_num = test::numericJacobian(
        [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
          return (SE3d::exp(xi).inverse() * SE3d::exp(xi + Vec6(d))).log();
        },
        6);
    EXPECT_NEAR((Jr_num - SE3d::rightJacobian(xi)).norm(), 0, 1e-6) << xi.transpose();
    const Eigen::MatrixXd Jl_num = test::numericJacobian(
        [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
          return (SE3d::exp(xi + Vec6(d)) * SE3d::exp(xi).inverse()).log();
        },
        6);
    EXPECT_NEAR((Jl_num - SE3d::leftJacobian(xi)).norm(), 0, 1e-6);
    EXPECT_NEAR(
        (SE3d::rightJacobian(xi) * SE3d::rightJacobianInverse(xi) - Mat6::Identity()).norm(), 0,
        1e-8);
    // J_l(xi) = Ad(Exp(xi)) J_r(xi)
    EXPECT_NEAR((SE3d::leftJacobian(xi) - SE3d::exp(xi).Adj() * SE3d::rightJacobian(xi)).norm(),
                0, 1e-9);
  }
}

TEST(SE3, QCoefficientsAgreeAcrossTheSeriesThreshold) {
  // Just below |phi|^2 = 1e-2 the Taylor series is used, just above the closed form.
  const Vec3 axis = Vec3(1, -2, 0.5).normalized();
  double below[3], above[3];
  SE3d::coeffsQ(axis * std::sqrt(1e-2 * (1 - 1e-9)), below[0], below[1], below[2]);
  SE3d::coeffsQ(axis * std::sqrt(1e-2 * (1 + 1e-9)), above[0], above[1], above[2]);
  const double at_zero[3] = {1.0 / 6, 1.0 / 24, 1.0 / 120};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(below[k], above[k], 1e-9 * at_zero[k]) << "c" << k + 1;
    EXPECT_NEAR(below[k], at_zero[k], 0.02 * at_zero[k]) << "c" << k + 1;
  }
}

TEST(LieGroups, WorkWithCeresJets) {
  using J = ceres::Jet<double, 6>;
  Vec6T<J> xi;
  const double v[6] = {0.1, -0.2, 0.3, 0.01, 0.2, -0.1};
  for (int i = 0; i < 6; ++i) xi[i] = J(v[i], i);
  const SE3<J> T = SE3<J>::exp(xi);
  const Vec6T<J> back = T.log();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(back[i].a, v[i], 1e-12);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(back[i].v[k], i == k ? 1.0 : 0.0, 1e-9);
  }
  // Derivatives stay finite at exactly zero rotation.
  Vec3T<J> zero;
  for (int i = 0; i < 3; ++i) zero[i] = J(0.0, i);
  const Vec3T<J> l = SO3<J>::exp(zero).log();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(l[i].v[k], i == k ? 1.0 : 0.0, 1e-12);
  // float instantiation compiles and is accurate to float precision.
  const SE3<float> Tf = SE3d::exp(Vec6(Eigen::Map<const Vec6>(v))).cast<float>();
  EXPECT_NEAR((Tf.log().cast<double>() - Eigen::Map<const Vec6>(v)).norm(), 0, 1e-5);
}

}  // namespace
}  // namespace gpeio

// WNOA SE(3) prior: zero residual on constant-twist motion, exact D term, Jacobians against
// numeric differentiation, interpolation (coefficients, exactness, Jacobians, its posterior
// covariance), and the twist -> world-velocity mapping used to couple WNOA states with the IMU
// factor; and the limit of the interpolation on fast rotation (the gyro's rotation at the
// observation times, reports/backend/what_did_not_work.md).
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "gpeio/core/manifolds.h"
#include "gpeio/inertial/preintegration.h"
#include "gpeio/inertial/wnoa.h"
#include "gpeio/inertial/wnoa_factors.h"
#include "test_motion.h"
#include "test_support.h"

namespace gpeio {
namespace {

Vec6 vec6(double a, double b, double c, double d, double e, double f) {
  Vec6 v;
  v << a, b, c, d, e, f;
  return v;
}

const SE3d kT1(SO3d::exp(Vec3(0.4, -0.3, 1.2)), Vec3(1.0, -2.0, 0.5));

TEST(Wnoa, ZeroResidualOnConstantTwist) {
  const double dt = 0.05;
  for (const Vec6& w : {vec6(1.0, 0, 0, 0, 0, 0), vec6(0.8, -0.3, 0.2, 0.5, 1.5, -0.7),
                        vec6(-2.0, 1.0, 0.5, 8.0, -6.0, 10.0)}) {
    const SE3d T2 = kT1 * SE3d::exp(dt * w);
    WnoaPriorJacobians J;
    const Vec12 e = wnoaPriorResidual(kT1, w, T2, w, dt, &J);
    EXPECT_LT(e.lpNorm<Eigen::Infinity>(), 1e-12) << e.transpose();
    EXPECT_LT(wnoaPriorResidual(kT1, w, T2, w, dt).lpNorm<Eigen::Infinity>(), 1e-12);
    // Whitened by the factor (sqrt-info ~1e3 at Qc = 0.05, dt = 0.05).
    const WnoaPriorFactor factor(0, 50'000'000);
    double p1[7], p2[7];
    se3ToParams(kT1, p1);
    se3ToParams(T2, p2);
    const double* params[4] = {p1, w.data(), p2, w.data()};
    Vec12 r;
    ASSERT_TRUE(factor.Evaluate(params, r.data(), nullptr));
    EXPECT_LT(r.lpNorm<Eigen::Infinity>(), 1e-9);
  }
}

TEST(Wnoa, NonZeroResidualWhenTwistChanges) {
  const double dt = 0.05;
  const Vec6 w1 = vec6(1, 0, 0, 0, 0, 0.5), w2 = vec6(1.2, 0, 0, 0, 0, 0.5);
  const SE3d T2 = kT1 * SE3d::exp(dt * w1);
  const Vec12 e = wnoaPriorResidual(kT1, w1, T2, w2, dt);
  EXPECT_LT(e.head<6>().norm(), 1e-12);
  EXPECT_GT(e.tail<6>().norm(), 0.19);  // ~ w2 - w1
}

TEST(Wnoa, SqrtInformationInvertsQ) {
  Mat6 Qc = 0.05 * Mat6::Identity();
  Qc(0, 1) = Qc(1, 0) = 0.01;
  for (double dt : {0.01, 0.05, 0.3}) {
    const Mat12 S = wnoaSqrtInformation(dt, Qc);
    const Mat12 Q = wnoaCovariance(dt, Qc);
    EXPECT_LT((S.transpose() * S * Q - Mat12::Identity()).norm(), 1e-9);
    EXPECT_LT(S.triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm(), 1e-15);
  }
  EXPECT_THROW(wnoaSqrtInformation(0.0, Qc), std::runtime_error);
  EXPECT_THROW(wnoaSqrtInformation(0.05, -Qc), std::runtime_error);
  EXPECT_THROW(WnoaPriorFactor(10, 10), std::runtime_error);
}

// d(J_r^-1(xi) w)/dxi and d(J_r(xi) w)/dxi: exact (Jet) vs central differences, including
// the small-angle (Taylor) branch and a large rotation.
TEST(Wnoa, ExactJacobianOfJrInverseTimesVector) {
  const Vec6 w = vec6(0.7, -1.1, 0.4, 0.9, -0.3, 1.6);
  for (const Vec6& xi : {vec6(0.3, -0.2, 0.1, 0.2, 0.15, -0.25), vec6(0.05, 0.02, -0.01, 1e-3, -2e-3, 5e-4),
                         vec6(1.0, 0.5, -0.7, 1.2, -0.8, 1.5), vec6(0.2, 0.1, 0.3, 0, 0, 0)}) {
    for (bool inverse : {true, false}) {
      Vec6 value;
      const Mat6 D = inverse ? dJrInvTimesVec(xi, w, &value) : dJrTimesVec(xi, w, &value);
      const Mat6 M = inverse ? SE3d::rightJacobianInverse(xi) : SE3d::rightJacobian(xi);
      EXPECT_LT((value - M * w).norm(), 1e-14);
      const auto f = [&](const Eigen::VectorXd& d) {
        const Vec6 x = xi + d;
        const Mat6 Mx = inverse ? SE3d::rightJacobianInverse(x) : SE3d::rightJacobian(x);
        return Eigen::VectorXd(Mx * w - M * w);
      };
      const Eigen::MatrixXd Dn = test::numericJacobian(f, 6, 1e-6);
      EXPECT_LT((D - Dn).lpNorm<Eigen::Infinity>(), 1e-6) << "xi " << xi.transpose() << "\n"
                                                          << D << "\n" << Dn;
    }
    // The classical first-order approximation (-1/2 w^curlyhat here) is NOT exact.
    if (xi.tail<3>().norm() > 0.5) {
      const Mat6 D = dJrInvTimesVec(xi, w);
      EXPECT_GT((D - (-0.5 * SE3d::curlyhat(w))).norm(), 1e-2);
    }
  }
  // At xi = 0 both coincide.
  EXPECT_LT((dJrInvTimesVec(Vec6::Zero(), w) + 0.5 * SE3d::curlyhat(w)).norm(), 1e-15);
}

struct Knots {
  SE3d T1, T2;
  Vec6 w1, w2;
};
Knots moderateKnots() {
  Knots k;
  k.T1 = kT1;
  k.w1 = vec6(1.2, -0.4, 0.3, 0.8, -1.5, 2.0);
  k.w2 = vec6(0.9, -0.1, 0.6, 1.4, -0.7, 2.6);
  k.T2 = kT1 * SE3d::exp(0.05 * vec6(1.1, -0.2, 0.5, 1.0, -1.2, 2.4)) *
         SE3d::exp(vec6(0.01, -0.02, 0.015, 0.03, 0.02, -0.01));
  return k;
}

TEST(Wnoa, PriorJacobiansMatchNumeric) {
  const double dt = 0.05;
  for (double scale : {1.0, 6.0}) {  // moderate and fast (|phi21| ~ 0.9 rad)
    Knots k = moderateKnots();
    k.T2 = k.T1 * SE3d::exp(scale * (k.T1.inverse() * k.T2).log());
    k.w2 *= scale;
    WnoaPriorJacobians J;
    const Vec12 e0 = wnoaPriorResidual(k.T1, k.w1, k.T2, k.w2, dt, &J);
    const auto f = [&](int which) {
      return [&, which](const Eigen::VectorXd& d) {
        Knots p = k;
        if (which == 0) p.T1 = k.T1 * SE3d::exp(d);
        if (which == 1) p.w1 += d;
        if (which == 2) p.T2 = k.T2 * SE3d::exp(d);
        if (which == 3) p.w2 += d;
        return Eigen::VectorXd(wnoaPriorResidual(p.T1, p.w1, p.T2, p.w2, dt) - e0);
      };
    };
    const Mat12x6 analytic[4] = {J.T1, J.w1, J.T2, J.w2};
    for (int b = 0; b < 4; ++b) {
      const Eigen::MatrixXd Jn = test::numericJacobian(f(b), 6, 1e-6);
      EXPECT_LT((analytic[b] - Jn).lpNorm<Eigen::Infinity>(), 1e-6)
          << "scale " << scale << " block " << b << "\n" << analytic[b] << "\n" << Jn;
    }
  }
}

TEST(Wnoa, PriorFactorCeresGradientCheck) {
  const Knots k = moderateKnots();
  const WnoaPriorFactor factor(1'000'000'000, 1'050'000'000);
  double p1[7], p2[7];
  se3ToParams(k.T1, p1);
  se3ToParams(k.T2, p2);
  const double* params[4] = {p1, k.w1.data(), p2, k.w2.data()};
  const SE3Manifold se3;
  const std::vector<const ceres::Manifold*> manifolds = {&se3, nullptr, &se3, nullptr};
  const ceres::GradientChecker checker(&factor, &manifolds, ceres::NumericDiffOptions{});
  ceres::GradientChecker::ProbeResults res;
  checker.Probe(params, 1e-5, &res);
  ASSERT_TRUE(res.return_value);
  for (int b = 0; b < 4; ++b) {
    EXPECT_LT((res.local_jacobians[b] - res.local_numeric_jacobians[b]).norm(),
              1e-6 * res.local_numeric_jacobians[b].norm())
        << "block " << b;
  }
  // Whitened residual = S * raw residual.
  Vec12 r;
  ASSERT_TRUE(factor.Evaluate(params, r.data(), nullptr));
  const Vec12 e = wnoaPriorResidual(k.T1, k.w1, k.T2, k.w2, 0.05);
  EXPECT_LT((r - factor.sqrtInformation() * e).norm(), 1e-12 * r.norm());
}

/// The WNOA transition matrix Phi(t) = [I, t I; 0, I] (12x12).
Mat12 wnoaTransition(double t) {
  Mat12 P = Mat12::Identity();
  P.topRightCorner<6, 6>() = t * Mat6::Identity();
  return P;
}

/// A Qc with distinct axes and one off-diagonal term; `omega_scale` scales the rotation axes.
Mat6 testQc(double omega_scale) {
  Mat6 Qc = Mat6::Identity();
  Qc.diagonal() << 0.3, 0.05, 1.0, 0.02 * omega_scale, 0.5 * omega_scale, 0.07 * omega_scale;
  Qc(0, 3) = Qc(3, 0) = 0.01;
  return Qc;
}

// Psi = Q(tau) Phi(dt - tau)^T Q(dt)^-1, Lambda = Phi(tau) - Psi Phi(dt) with a non-trivial
// Qc: the 12x12 blocks are the scalar coefficients times I (Qc cancels).
TEST(Wnoa, InterpolationCoefficientsMatchMatrixForm) {
  const Mat6 Qc = testQc(1.0);
  const double dt = 0.05;
  const auto Phi = wnoaTransition;
  for (double tau : {0.0, 0.013, 0.025, 0.04, 0.05}) {
    Mat12 Qt = Mat12::Zero();
    if (tau > 0) Qt = wnoaCovariance(tau, Qc);
    const Mat12 Psi = Qt * Phi(dt - tau).transpose() * wnoaCovariance(dt, Qc).inverse();
    const Mat12 Lambda = Phi(tau) - Psi * Phi(dt);
    const WnoaInterpCoeffs c = WnoaInterpCoeffs::compute(tau, dt);
    const Mat6 I = Mat6::Identity();
    EXPECT_LT((Psi.topLeftCorner<6, 6>() - c.psi11 * I).norm(), 1e-9);
    EXPECT_LT((Psi.topRightCorner<6, 6>() - c.psi12 * I).norm(), 1e-9);
    EXPECT_LT((Psi.bottomLeftCorner<6, 6>() - c.psi21 * I).norm(), 1e-9);
    EXPECT_LT((Psi.bottomRightCorner<6, 6>() - c.psi22 * I).norm(), 1e-9);
    EXPECT_LT((Lambda.topLeftCorner<6, 6>() - c.lambda11 * I).norm(), 1e-9);
    EXPECT_LT((Lambda.topRightCorner<6, 6>() - c.lambda12 * I).norm(), 1e-9);
    EXPECT_LT((Lambda.bottomLeftCorner<6, 6>() - c.lambda21 * I).norm(), 1e-9);
    EXPECT_LT((Lambda.bottomRightCorner<6, 6>() - c.lambda22 * I).norm(), 1e-9);
  }
}

TEST(Wnoa, InterpolationCovarianceIsThePosteriorBetweenTheKnots) {
  const Mat6 Qc = testQc(400.0);  // poster-like rotation PSD
  const double dt = 0.05;
  const auto Phi = wnoaTransition;
  // The closed form against the block conditional of the linear process (Barfoot 2014):
  // Q(tau) - Q(tau) Phi(dt - tau)^T Q(dt)^-1 Phi(dt - tau) Q(tau), its xi block.
  for (double tau : {0.0, 0.004, 0.013, 0.025, 0.04, 0.05}) {
    Mat12 Qt = Mat12::Zero();
    if (tau > 0) Qt = wnoaCovariance(tau, Qc);
    const Mat12 post = Qt - Qt * Phi(dt - tau).transpose() * wnoaCovariance(dt, Qc).inverse() *
                                Phi(dt - tau) * Qt;
    const Mat6 P = wnoaInterpolationCovariance(tau, dt, Qc);
    EXPECT_LT((P - post.topLeftCorner<6, 6>()).norm(), 1e-12 * Qc.norm()) << tau;
  }
  EXPECT_LT((wnoaInterpolationCovariance(0.025, dt, Qc) - dt * dt * dt / 192 * Qc).norm(), 1e-15);
  // Monte Carlo on one axis: sample the process through [0, tau, dt] from a known start and
  // compare the spread of x(tau) about the interpolation (the coefficients of
  // WnoaInterpCoeffs) with P. Seeded; 20000 draws give the variance to about 1 %.
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  const double qc = 200.0;
  for (double tau : {0.01, 0.025, 0.037}) {
    const WnoaInterpCoeffs c = WnoaInterpCoeffs::compute(tau, dt);
    // Exact discretisation of d^2x/dt^2 = w over h: [x, x'] += [h x', 0] + chol(qc Q(h)) e.
    const auto draw = [&](double h, double* x, double* v) {
      const double l11 = std::sqrt(qc * h * h * h / 3);
      const double l21 = qc * h * h / 2 / l11;
      const double l22 = std::sqrt(qc * h - l21 * l21);
      const double e0 = n01(rng);
      const double e1 = n01(rng);
      *x += h * *v + l11 * e0;
      *v += l21 * e0 + l22 * e1;
    };
    double sum2 = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double x1 = 0.0, v1 = 1.3;
      double x = x1, v = v1;
      draw(tau, &x, &v);
      const double x_tau = x;
      draw(dt - tau, &x, &v);
      const double mean = c.lambda11 * x1 + c.lambda12 * v1 + c.psi11 * x + c.psi12 * v;
      sum2 += (x_tau - mean) * (x_tau - mean);
    }
    const double expected = wnoaInterpolationCovariance(tau, dt, qc * Mat6::Identity())(0, 0);
    EXPECT_NEAR(sum2 / n / expected, 1.0, 0.04) << tau;
  }
  EXPECT_THROW(wnoaInterpolationCovariance(0.06, dt, Qc), std::runtime_error);
  EXPECT_THROW(wnoaInterpolationCovariance(-1e-3, dt, Qc), std::runtime_error);
  EXPECT_THROW(wnoaInterpolationCovariance(0.0, 0.0, Qc), std::runtime_error);
}

TEST(Wnoa, InterpolationExactOnConstantTwistAndAtKnots) {
  const Timestamp t1 = 3'000'000'000, t2 = 3'050'000'000;
  const WnoaInterpolator interp(t1, t2);
  const Vec6 w = vec6(0.8, -0.3, 0.2, 0.5, 1.5, -0.7) * 3.0;
  const SE3d T2 = kT1 * SE3d::exp(0.05 * w);
  for (Timestamp tau : {t1, t1 + 1'000'000, t1 + 17'345'678, t1 + 25'000'000, t2 - 3, t2}) {
    SE3d T;
    Vec6 wt;
    interp.interpolate(tau, kT1, w, T2, w, &T, &wt);
    const SE3d T_true = kT1 * SE3d::exp(toSeconds(tau - t1) * w);
    EXPECT_LT((T_true.inverse() * T).log().norm(), 1e-12);
    EXPECT_LT((wt - w).norm(), 1e-12);
  }
  // Arbitrary knots are reproduced at the end points.
  const Knots k = moderateKnots();
  SE3d Ta, Tb;
  Vec6 wa, wb;
  interp.interpolate(t1, k.T1, k.w1, k.T2, k.w2, &Ta, &wa);
  interp.interpolate(t2, k.T1, k.w1, k.T2, k.w2, &Tb, &wb);
  EXPECT_LT((k.T1.inverse() * Ta).log().norm(), 1e-12);
  EXPECT_LT((k.T2.inverse() * Tb).log().norm(), 1e-12);
  EXPECT_LT((wa - k.w1).norm(), 1e-12);
  EXPECT_LT((wb - k.w2).norm(), 1e-12);
  EXPECT_THROW(interp.coefficients(t2 + 1), std::runtime_error);
  EXPECT_THROW(WnoaInterpolator(t2, t1), std::runtime_error);
}

TEST(Wnoa, InterpolationJacobiansMatchNumeric) {
  const Timestamp t1 = 0, t2 = 50'000'000;
  const WnoaInterpolator interp(t1, t2);
  const Knots k = moderateKnots();
  for (Timestamp tau : {Timestamp(0), Timestamp(12'000'000), Timestamp(31'000'000), t2}) {
    SE3d T0;
    Vec6 w0;
    WnoaPoseJacobians JP;
    WnoaTwistJacobians JW;
    interp.interpolate(tau, k.T1, k.w1, k.T2, k.w2, &T0, &w0, &JP, &JW);
    // Pose-only Jacobians (twist skipped) are identical.
    WnoaPoseJacobians JP_only;
    SE3d T0b;
    interp.interpolate(tau, k.T1, k.w1, k.T2, k.w2, &T0b, nullptr, &JP_only);
    EXPECT_EQ((JP_only.T1 - JP.T1).norm() + (JP_only.w2 - JP.w2).norm(), 0.0);
    const auto f = [&](int which, bool pose) {
      return [&, which, pose](const Eigen::VectorXd& d) {
        Knots p = k;
        if (which == 0) p.T1 = k.T1 * SE3d::exp(d);
        if (which == 1) p.w1 += d;
        if (which == 2) p.T2 = k.T2 * SE3d::exp(d);
        if (which == 3) p.w2 += d;
        SE3d T;
        Vec6 w;
        interp.interpolate(tau, p.T1, p.w1, p.T2, p.w2, &T, &w);
        return Eigen::VectorXd(pose ? Vec6((T0.inverse() * T).log()) : Vec6(w - w0));
      };
    };
    const Mat6 JT[4] = {JP.T1, JP.w1, JP.T2, JP.w2};
    const Mat6 Jw[4] = {JW.T1, JW.w1, JW.T2, JW.w2};
    for (int b = 0; b < 4; ++b) {
      const Eigen::MatrixXd nT = test::numericJacobian(f(b, true), 6, 1e-6);
      const Eigen::MatrixXd nw = test::numericJacobian(f(b, false), 6, 1e-6);
      EXPECT_LT((JT[b] - nT).lpNorm<Eigen::Infinity>(), 1e-6) << "tau " << tau << " block " << b;
      EXPECT_LT((Jw[b] - nw).lpNorm<Eigen::Infinity>(), 1e-6) << "tau " << tau << " block " << b;
    }
  }
  // A segment built without Jacobians refuses to produce them.
  const WnoaSegment seg(k.T1, k.w1, k.T2, k.w2, false);
  WnoaPoseJacobians J;
  EXPECT_THROW(seg.interpolate(WnoaInterpCoeffs::compute(0.01, 0.05), nullptr, nullptr, &J),
               std::runtime_error);
  SE3d Ts;
  Vec6 ws;
  EXPECT_NO_THROW(seg.interpolate(WnoaInterpCoeffs::compute(0.01, 0.05), &Ts, &ws));
}

// v_w = R_w_b v_b: the time derivative of the position along exp(t varpi) and of the analytic
// test motion, plus Jacobians vs numeric.
/// A body rate with content well above a 20 Hz knot rate (a few rad/s changing within
/// 10-20 ms, like the ECD poster_6dof trajectory).
Vec3 fastRate(double t) {
  return Vec3(3.0 * std::sin(2 * M_PI * 40 * t), 2.0 * std::cos(2 * M_PI * 25 * t) + 0.5,
              1.0 + 4.0 * t);
}

/// Reference rotation of b(t) in b(t0): midpoint rate at 1 us steps (error ~1e-9 rad).
SO3d fastRotation(double t0, double t) {
  SO3d R;
  const int n = static_cast<int>(std::lround((t - t0) / 1e-6));
  const double h = (t - t0) / n;
  for (int i = 0; i < n; ++i) R = R * SO3d::exp(fastRate(t0 + (i + 0.5) * h) * h);
  return R;
}

TEST(Wnoa, CubicMissesAFastRotationThePreintegratedGyroFollows) {
  // The rotation part of the WNOA interpolation through the TRUE knot rotations and rates is a
  // cubic in the local variable; on this rate it is off by more than 1e-2 rad (2 px at
  // f = 200 px) inside a 0.05 s interval. The interval's preintegrated gyro rotation (knots
  // and queries off the 1 kHz grid) follows it to the midpoint
  // rule's error.
  constexpr Timestamp kMs = 1'000'000;
  const Vec3 b_g(0.004, -0.003, 0.002);
  std::vector<ImuSample> imu;
  for (Timestamp t = 90 * kMs; t <= 160 * kMs; t += kMs)
    imu.push_back({t, fastRate(toSeconds(t)) + b_g, Vec3(0, 0, 9.81)});
  const Timestamp t1 = 100 * kMs + 300'000, t2 = 150 * kMs + 300'000;
  Preintegrator pre(PreintegrationConfig{}, Vec3::Zero(), b_g);
  pre.integrate(imu, t1, t2);
  const double s1 = toSeconds(t1), s2 = toSeconds(t2);
  const Vec3 phi21 = fastRotation(s1, s2).log();
  double worst_gyro = 0, worst_cubic = 0;
  for (Timestamp tau = t1; tau <= t2; tau += 2'500'000 + 100'000) {
    const SO3d truth = fastRotation(s1, toSeconds(tau));
    worst_gyro = std::max(worst_gyro, (pre.at(tau).dR.inverse() * truth).log().norm());
    const WnoaInterpCoeffs c = WnoaInterpCoeffs::compute(toSeconds(tau) - s1, s2 - s1);
    const SO3d cubic = SO3d::exp(c.lambda12 * fastRate(s1) + c.psi11 * phi21 +
                                 c.psi12 * SO3d::rightJacobianInverse(phi21) * fastRate(s2));
    worst_cubic = std::max(worst_cubic, (cubic.inverse() * truth).log().norm());
  }
  EXPECT_GT(worst_cubic, 1e-2);
  EXPECT_LT(worst_gyro, 2e-4);
}

TEST(Wnoa, WorldVelocityFromTwist) {
  const Vec6 w = vec6(0.8, -0.3, 0.2, 0.5, 1.5, -0.7);
  const double h = 1e-6;
  const Vec3 p_dot = ((kT1 * SE3d::exp(h * w)).translation() -
                      (kT1 * SE3d::exp(-h * w)).translation()) / (2 * h);
  Mat36 J_T, J_w;
  const Vec3 v_w = worldVelocityFromTwist(kT1, w, &J_T, &J_w);
  EXPECT_LT((v_w - p_dot).norm(), 1e-8);
  const test::TestMotion motion;
  for (double t : {0.3, 1.7}) {
    EXPECT_LT((worldVelocityFromTwist(motion.pose(t), motion.bodyTwist(t)) - motion.velocity(t)).norm(),
              1e-12);
  }
  const auto fT = [&](const Eigen::VectorXd& d) {
    return Eigen::VectorXd(worldVelocityFromTwist(kT1 * SE3d::exp(d), w) - v_w);
  };
  const auto fw = [&](const Eigen::VectorXd& d) {
    return Eigen::VectorXd(worldVelocityFromTwist(kT1, Vec6(w + d)) - v_w);
  };
  EXPECT_LT((J_T - test::numericJacobian(fT, 6)).norm(), 1e-8);
  EXPECT_LT((J_w - test::numericJacobian(fw, 6)).norm(), 1e-8);
}

}  // namespace
}  // namespace gpeio

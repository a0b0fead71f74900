// IntervalGyroRotation (gpeio/inertial/interval_gyro_rotation.h): the gyro's rotation over a
// knot interval follows a rotation the WNOA cubic through the true knots cannot (the reason
// for BackendConfig::ct_gyro_rotation), at and off the sample grid, with the bias removed;
// bad input throws.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "gpeio/inertial/interval_gyro_rotation.h"
#include "gpeio/inertial/wnoa.h"

namespace gpeio {
namespace {

constexpr Timestamp kMs = 1'000'000;

/// A body rate with content well above a 20 Hz knot rate (a few rad/s changing within
/// 10-20 ms, like the ECD poster_6dof trajectory).
Vec3 fastRate(double t) {
  return Vec3(3.0 * std::sin(2 * M_PI * 40 * t), 2.0 * std::cos(2 * M_PI * 25 * t) + 0.5,
              1.0 + 4.0 * t);
}

/// Reference rotation of b(t) in b(t0): midpoint rate at 1 us steps (error ~1e-9 rad).
SO3d reference(double t0, double t) {
  SO3d R;
  const int n = static_cast<int>(std::lround((t - t0) / 1e-6));
  const double h = (t - t0) / n;
  for (int i = 0; i < n; ++i) R = R * SO3d::exp(fastRate(t0 + (i + 0.5) * h) * h);
  return R;
}

std::vector<ImuSample> gyroSamples(Timestamp t0, Timestamp t1, const Vec3& b_g) {
  std::vector<ImuSample> imu;
  for (Timestamp t = t0; t <= t1; t += kMs)
    imu.push_back({t, fastRate(toSeconds(t)) + b_g, Vec3(0, 0, 9.81)});
  return imu;
}

/// The WNOA cubic's rotation at tau from the true knot rotations and rates on [t1, t2].
SO3d cubic(double t1, double t2, double tau) {
  const SO3d R21 = reference(t1, t2);
  const Vec3 phi21 = R21.log();
  const WnoaInterpCoeffs c = WnoaInterpCoeffs::compute(tau - t1, t2 - t1);
  return SO3d::exp(c.lambda12 * fastRate(t1) + c.psi11 * phi21 +
                   c.psi12 * SO3d::rightJacobianInverse(phi21) * fastRate(t2));
}

TEST(IntervalGyroRotation, FollowsARotationTheWnoaCubicCannot) {
  const Vec3 b_g(0.004, -0.003, 0.002);
  const auto imu = gyroSamples(90 * kMs, 160 * kMs, b_g);
  // Knots off the 1 kHz grid, queries on and off it.
  const Timestamp t1 = 100 * kMs + 300'000, t2 = 150 * kMs + 300'000;
  const IntervalGyroRotation g(imu, t1, t2, b_g);
  double worst_gyro = 0, worst_cubic = 0;
  for (Timestamp tau = t1; tau <= t2; tau += 2'500'000 + 100'000) {
    const SO3d truth = reference(toSeconds(t1), toSeconds(tau));
    worst_gyro = std::max(worst_gyro, (g.at(tau).inverse() * truth).log().norm());
    const SO3d c = cubic(toSeconds(t1), toSeconds(t2), toSeconds(tau));
    worst_cubic = std::max(worst_cubic, (c.inverse() * truth).log().norm());
  }
  // The cubic is off by ~3e-2 rad (6 px at f = 200 px); the gyro by its 1 kHz midpoint rule.
  EXPECT_GT(worst_cubic, 1e-2);
  EXPECT_LT(worst_gyro, 2e-4);
  // The ends: identity at t1, the whole interval at t2, clamped outside.
  EXPECT_LT(g.at(t1).log().norm(), 1e-15);
  EXPECT_LT((g.at(t2).inverse() * reference(toSeconds(t1), toSeconds(t2))).log().norm(), 2e-4);
  EXPECT_LT((g.at(t2 + 5 * kMs).inverse() * g.at(t2)).log().norm(), 1e-15);
  EXPECT_EQ(g.t1(), t1);
  EXPECT_EQ(g.t2(), t2);
}

TEST(IntervalGyroRotation, IsExactOnAConstantRate) {
  // A constant rate integrates exactly (to rounding) with any sample spacing.
  const Vec3 w(0.3, -1.2, 2.0), b_g(0.01, 0.02, -0.03);
  std::vector<ImuSample> imu;
  for (Timestamp t = 0; t <= 60 * kMs; t += 5 * kMs / 2) imu.push_back({t, w + b_g, Vec3::Zero()});
  const IntervalGyroRotation g(imu, 3 * kMs, 53 * kMs + 700'000, b_g);
  for (Timestamp tau : {Timestamp(3 * kMs), Timestamp(17 * kMs + 123'456), Timestamp(53 * kMs)})
    EXPECT_LT((g.at(tau).inverse() * SO3d::exp(w * toSeconds(tau - 3 * kMs))).log().norm(), 1e-12);
}

TEST(IntervalGyroRotation, BiasJacobianMatchesReintegration) {
  // dR(b_g + d) against a fresh integration with that bias, on and off the sample grid: the
  // first-order update leaves O(|d|^2) (1e-8 rad for d = 1e-2 rad/s over 50 ms); without it
  // the error is the full |J d| ~ 5e-4 rad.
  const auto imu = gyroSamples(0, 200 * kMs, Vec3::Zero());
  const Timestamp t1 = 100 * kMs + 300'000, t2 = 150 * kMs + 300'000;
  const Vec3 b0(0.002, -0.001, 0.003), d(0.01, -0.006, 0.004);
  const IntervalGyroRotation lin(imu, t1, t2, b0), exact(imu, t1, t2, b0 + d);
  EXPECT_EQ(lin.biasLin(), b0);
  for (Timestamp tau : {t1 + 10 * kMs, t1 + 27 * kMs + 450'000, t2}) {
    const double first_order = (lin.at(tau, Vec3(b0 + d)).inverse() * exact.at(tau)).log().norm();
    const double zeroth = (lin.at(tau).inverse() * exact.at(tau)).log().norm();
    EXPECT_LT(first_order, 1e-7) << "tau " << tau;
    EXPECT_GT(zeroth, 1e-4) << "tau " << tau;
  }
}

TEST(IntervalGyroRotation, RejectsBadInput) {
  const auto imu = gyroSamples(100 * kMs, 200 * kMs, Vec3::Zero());
  EXPECT_THROW(IntervalGyroRotation(imu, 150 * kMs, 150 * kMs, Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(IntervalGyroRotation(imu, 90 * kMs, 150 * kMs, Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(IntervalGyroRotation(imu, 150 * kMs, 210 * kMs, Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(IntervalGyroRotation({}, 150 * kMs, 160 * kMs, Vec3::Zero()), std::invalid_argument);
  EXPECT_NO_THROW(IntervalGyroRotation(imu, 100 * kMs, 200 * kMs, Vec3::Zero()));
}

}  // namespace
}  // namespace gpeio

// GyroRateFactor / gyroRateAt (gpeio/inertial/gyro_rate_factor.h): the fitted rate reproduces
// the analytic angular rate at the knot, off-centre windows included; its sigma is the white
// noise of the fit; the factor's Jacobians match numeric differentiation.
#include <gtest/gtest.h>

#include <ceres/gradient_checker.h>

#include <stdexcept>

#include "gpeio/inertial/gyro_rate_factor.h"
#include "test_motion.h"

namespace gpeio {
namespace {

using test::TestMotion;
constexpr Timestamp kMs = 1'000'000;

TEST(GyroRateAt, FitsTheRateAtTheKnotTimeOffTheSampleGrid) {
  const TestMotion m(3.0);
  const Vec3 b_g(0.01, -0.02, 0.005);
  const auto imu = m.imuSamples(0, 400 * kMs, 1000.0, Vec3::Zero(), b_g);
  ImuNoise noise;
  noise.gyro_noise_density = 8.7e-5;
  for (Timestamp t : {Timestamp(200 * kMs), Timestamp(200 * kMs + 400'000)}) {
    const GyroRateMeasurement g = gyroRateAt(imu, t, 2 * kMs, noise);
    const Vec3 truth = m.omegaBody(toSeconds(t)) + b_g;
    // A line through 4-5 samples: the error is the rate's curvature, ~h^2 |omega''| / 6.
    EXPECT_LT((g.omega - truth).norm(), 2e-4) << "t " << t;
    // A plain mean of an off-centre window would be off by omega' * offset.
    EXPECT_GE(g.samples, 4);
    const double white = 8.7e-5 * std::sqrt(1000.0);
    EXPECT_GE(g.sigma[0], white / std::sqrt(double(g.samples)) * (1 - 1e-12));
    EXPECT_LT(g.sigma[0], white);
  }
  EXPECT_THROW(gyroRateAt(imu, 900 * kMs, 2 * kMs, noise), std::invalid_argument);
  EXPECT_THROW(gyroRateAt(imu, 200 * kMs, -1, noise), std::invalid_argument);
  const GyroRateMeasurement one = gyroRateAt(imu, 200 * kMs, 0, noise);
  EXPECT_EQ(one.samples, 1);
  EXPECT_NEAR(one.sigma[2], 8.7e-5 * std::sqrt(1000.0), 1e-12);
}

TEST(GyroRateAt, TheSigmaCoversTheRatesCurvature) {
  // A rate bending like poster_6dof's fast half (omega = 2e4 t^2 rad/s about the knot, t in
  // s: 0.08 rad/s at +-2 ms) and no noise: the line misses the knot value by ~1e-2 rad/s;
  // the curvature term of sigma covers it, where the white-noise sigma alone would not.
  std::vector<ImuSample> imu;
  const Timestamp t_knot = 100 * kMs + 300'000;  // off the 1 kHz grid
  for (Timestamp t = 90 * kMs; t <= 110 * kMs; t += kMs) {
    const double dt = toSeconds(t - t_knot);
    imu.push_back({t, Vec3(2e4 * dt * dt, 0.0, 1.0), Vec3(0, 0, 9.81)});
  }
  ImuNoise noise;
  noise.gyro_noise_density = 8.7e-5;
  const GyroRateMeasurement g = gyroRateAt(imu, t_knot, 2 * kMs, noise);
  const double err = std::abs(g.omega[0] - 0.0);
  const double white = 8.7e-5 * std::sqrt(1000.0) / std::sqrt(double(g.samples));
  EXPECT_GT(err, 3 * white) << "the case must need the curvature term";
  EXPECT_GT(g.sigma[0], 0.5 * err);
  EXPECT_LT(g.sigma[0], 5.0 * err);
  EXPECT_NEAR(g.omega[2], 1.0, 1e-12);       // a constant rate: exact ...
  EXPECT_LT(g.sigma[2], 1.0001 * white * 2);  // ... and only the white-noise sigma
}

TEST(GyroRateFactor, ResidualAndJacobians) {
  GyroRateMeasurement g;
  g.omega = Vec3(0.3, -1.2, 2.0);
  g.sigma = Vec3(0.01, 0.02, 0.005);
  GyroRateFactor f(g);
  Vec6 varpi, bias;
  varpi << 0.5, 0.1, -0.2, 0.29, -1.17, 1.99;
  bias << 0.01, 0.02, 0.03, 0.002, -0.001, 0.004;
  const double* p[2] = {varpi.data(), bias.data()};
  double r[3];
  ASSERT_TRUE(f.Evaluate(p, r, nullptr));
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(r[i], (varpi[3 + i] + bias[3 + i] - g.omega[i]) / g.sigma[i], 1e-12);
  const std::vector<const ceres::Manifold*> none = {nullptr, nullptr};
  ceres::GradientChecker checker(&f, &none, ceres::NumericDiffOptions());
  ceres::GradientChecker::ProbeResults res;
  EXPECT_TRUE(checker.Probe(p, 1e-9, &res)) << res.error_log;
}

}  // namespace
}  // namespace gpeio

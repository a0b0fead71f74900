// The IMU spread of an interval (the static test of the initializer and of the outage report):
// mean and largest per-axis standard deviation over the samples with t in [from, to].
#include <gtest/gtest.h>

#include <vector>

#include "gpeio/core/types.h"

namespace gpeio {
namespace {

std::vector<ImuSample> alternating(int n, double gyro_amp, double accel_amp) {
  std::vector<ImuSample> v;
  for (int i = 0; i < n; ++i) {
    ImuSample s;
    s.t_ns = i * 1'000'000;  // 1 kHz
    const double sign = i % 2 == 0 ? 1.0 : -1.0;
    s.gyro = Vec3(0.01, sign * gyro_amp, 0.0);
    s.accel = Vec3(0.0, 0.0, 9.81) + Vec3(sign * accel_amp, 0.0, 0.0);
    v.push_back(s);
  }
  return v;
}

TEST(ImuSpread, GivesTheMeanAndTheLargestAxisDeviationOverTheInterval) {
  const ImuSpread s = imuSpread(alternating(100, 0.03, 0.2), 0, 99'000'000);
  EXPECT_EQ(s.n, 100);
  EXPECT_NEAR(s.gyro_mean.x(), 0.01, 1e-12);
  EXPECT_NEAR(s.gyro_mean.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.accel_mean.z(), 9.81, 1e-12);
  EXPECT_NEAR(s.gyro_std, 0.03, 1e-9);   // +-a alternating: standard deviation a
  EXPECT_NEAR(s.accel_std, 0.2, 1e-9);
}

TEST(ImuSpread, CountsBothEndsOfTheIntervalAndNothingOutsideIt) {
  const std::vector<ImuSample> imu = alternating(100, 0.03, 0.2);
  EXPECT_EQ(imuSpread(imu, 10'000'000, 19'000'000).n, 10);
  EXPECT_EQ(imuSpread(imu, 10'000'001, 18'999'999).n, 8);
  EXPECT_EQ(imuSpread(imu, 200'000'000, 300'000'000).n, 0);
}

TEST(ImuSpread, ConstantReadingsHaveNoSpreadAndAnEmptyIntervalReportsNothing) {
  const std::vector<ImuSample> imu = alternating(50, 0.0, 0.0);
  const ImuSpread s = imuSpread(imu, 0, 49'000'000);
  EXPECT_LT(s.gyro_std, 1e-6);  // E[x^2] - E[x]^2 of 9.81: rounding only
  EXPECT_LT(s.accel_std, 1e-6);
  const ImuSpread none = imuSpread({}, 0, 1'000'000'000);
  EXPECT_EQ(none.n, 0);
  EXPECT_EQ(none.gyro_std, 0.0);
  EXPECT_TRUE(none.accel_mean.isZero());
}

}  // namespace
}  // namespace gpeio

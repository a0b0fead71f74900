// wnoaQcFromImu (gpeio/inertial/wnoa_qc.h) against the analytic body twist of TestMotion: the
// strapdown-reconstructed twist's PSD matches the exact twist's, biases and the reference
// sample do not matter, the noise model's share is removed, static data give the floor.
#include <gtest/gtest.h>

#include <stdexcept>

#include "gpeio/inertial/wnoa_qc.h"
#include "test_motion.h"

namespace gpeio {
namespace {

using test::TestMotion;

constexpr Timestamp kMs = 1'000'000;

/// The definition evaluated on the exact twist at the same 1 kHz sample times.
Vec6 exactPsd(const TestMotion& m, Timestamp t0, Timestamp t1, Timestamp lag) {
  Vec6 sum = Vec6::Zero();
  double lag_sum = 0.0;
  for (Timestamp t = t0; t + lag <= t1; t += kMs) {
    const Vec6 d = m.bodyTwist(toSeconds(t + lag)) - m.bodyTwist(toSeconds(t));
    sum += d.cwiseProduct(d);
    lag_sum += toSeconds(lag);
  }
  return sum / lag_sum;
}

ImuNoise noNoise() {
  ImuNoise n;
  n.accel_noise_density = 0.0;
  n.gyro_noise_density = 0.0;
  return n;
}

const Mat6 kTinyFloor = 1e-9 * Mat6::Identity();

TEST(WnoaQcFromImu, MatchesTheExactTwistPsdOnAggressiveMotion) {
  const TestMotion m(3.0);  // ~3-6 rad/s, 6-15 m/s^2
  const Timestamp t0 = 1000 * kMs, t1 = 1250 * kMs, lag = 50 * kMs;
  const auto imu = m.imuSamples(900 * kMs, 1300 * kMs, 1000.0);
  const Mat6 Qc = wnoaQcFromImu(imu, t0, t1, lag, m.state(1200 * kMs), TestMotion::gravity(),
                                noNoise(), kTinyFloor);
  const Vec6 ref = exactPsd(m, t0, t1, lag);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GT(ref[i], 0.05) << "axis " << i << ": the test motion must excite every axis";
    EXPECT_NEAR(Qc(i, i), ref[i], 2e-3 * ref[i]) << "axis " << i;
  }
  EXPECT_EQ((Qc - Mat6(Qc.diagonal().asDiagonal())).norm(), 0.0) << "diagonal by definition";
}

TEST(WnoaQcFromImu, BiasesAndTheReferenceTimeDoNotChangeTheEstimate) {
  const TestMotion m(2.0);
  const Timestamp t0 = 500 * kMs, t1 = 750 * kMs, lag = 50 * kMs;
  const Vec3 b_a(0.2, -0.1, 0.15), b_g(0.01, 0.02, -0.015);
  const auto clean = m.imuSamples(400 * kMs, 800 * kMs, 1000.0);
  const auto biased = m.imuSamples(400 * kMs, 800 * kMs, 1000.0, b_a, b_g);
  const Mat6 a = wnoaQcFromImu(clean, t0, t1, lag, m.state(700 * kMs), TestMotion::gravity(),
                               noNoise(), kTinyFloor);
  NavState ref = m.state(t0 + 37 * kMs + 400'000);  // between samples, at another time
  ref.b_a = b_a;
  ref.b_g = b_g;
  const Mat6 b = wnoaQcFromImu(biased, t0, t1, lag, ref, TestMotion::gravity(), noNoise(),
                               kTinyFloor);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(b(i, i), a(i, i), 5e-3 * a(i, i)) << "axis " << i;
}

TEST(WnoaQcFromImu, StaticDataGiveTheFloorAndTheScaleMultiplies) {
  const ImuNoise noise;  // defaults: DAVIS Kalibr densities
  std::vector<ImuSample> still;
  for (Timestamp t = 0; t <= 400 * kMs; t += kMs)
    still.push_back({t, Vec3::Zero(), Vec3(0.0, 0.0, 9.81)});
  NavState ref;
  ref.t_ns = 200 * kMs;
  const Mat6 floor = 0.05 * Mat6::Identity();
  EXPECT_EQ(wnoaQcFromImu(still, 100 * kMs, 400 * kMs, 50 * kMs, ref, TestMotion::gravity(),
                          noise, floor),
            floor);
  const TestMotion m(3.0);
  const auto imu = m.imuSamples(0, 400 * kMs, 1000.0);
  const Mat6 one = wnoaQcFromImu(imu, 100 * kMs, 350 * kMs, 50 * kMs, m.state(300 * kMs),
                                 TestMotion::gravity(), noNoise(), kTinyFloor);
  const Mat6 two = wnoaQcFromImu(imu, 100 * kMs, 350 * kMs, 50 * kMs, m.state(300 * kMs),
                                 TestMotion::gravity(), noNoise(), kTinyFloor, 2.0);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(two(i, i), 2.0 * one(i, i), 1e-12 * one(i, i));
}

TEST(WnoaQcFromImu, RemovesTheImuWhiteNoiseShare) {
  // Motion-free data with white noise, one sensor at a time. Without the subtraction the gyro
  // axes would give 2 sigma_g^2 rate / lag and the velocity axes sigma_a^2; with it, about 0.
  // (With gyro noise the strapdown attitude also random-walks and leaks gravity into v_b, so
  // the velocity axes are checked with accelerometer noise alone.)
  std::vector<ImuSample> still;
  for (Timestamp t = 0; t <= 4000 * kMs; t += kMs)
    still.push_back({t, Vec3::Zero(), Vec3(0.0, 0.0, 9.81)});
  NavState ref;
  ref.t_ns = 2000 * kMs;
  ImuNoise gyro_only = noNoise();
  gyro_only.gyro_noise_density = 5e-3;
  const Mat6 Qg = wnoaQcFromImu(test::addImuNoise(still, gyro_only, 7), 0, 4000 * kMs, 50 * kMs,
                                ref, TestMotion::gravity(), gyro_only, kTinyFloor);
  const double raw_w = 2.0 * 5e-3 * 5e-3 * 1000.0 / 0.05;
  for (int i = 3; i < 6; ++i) EXPECT_LT(Qg(i, i), 0.05 * raw_w) << "omega axis " << i;
  ImuNoise accel_only = noNoise();
  accel_only.accel_noise_density = 0.05;
  const Mat6 Qa = wnoaQcFromImu(test::addImuNoise(still, accel_only, 8), 0, 4000 * kMs,
                                50 * kMs, ref, TestMotion::gravity(), accel_only, kTinyFloor);
  const double raw_v = 0.05 * 0.05;
  for (int i = 0; i < 3; ++i) EXPECT_LT(Qa(i, i), 0.1 * raw_v) << "v axis " << i;
  for (int i = 3; i < 6; ++i) EXPECT_EQ(Qa(i, i), kTinyFloor(i, i)) << "no gyro signal";
}

TEST(WnoaQcFromImu, RejectsBadArgumentsAndReturnsTheFloorWithoutData) {
  const std::vector<ImuSample> imu = {{0, Vec3::Zero(), Vec3(0, 0, 9.81)},
                                      {kMs, Vec3::Zero(), Vec3(0, 0, 9.81)}};
  const Mat6 floor = 0.05 * Mat6::Identity();
  const NavState ref;
  const Vec3 g = TestMotion::gravity();
  EXPECT_THROW(wnoaQcFromImu(imu, 0, kMs, 0, ref, g, ImuNoise{}, floor), std::invalid_argument);
  EXPECT_THROW(wnoaQcFromImu(imu, kMs, kMs, kMs, ref, g, ImuNoise{}, floor),
               std::invalid_argument);
  EXPECT_THROW(wnoaQcFromImu(imu, 0, kMs, kMs, ref, g, ImuNoise{}, Mat6::Zero()),
               std::invalid_argument);
  EXPECT_THROW(wnoaQcFromImu(imu, 0, kMs, kMs, ref, g, ImuNoise{}, floor, -1.0),
               std::invalid_argument);
  EXPECT_EQ(wnoaQcFromImu({}, 0, kMs, kMs, ref, g, ImuNoise{}, floor), floor);
  EXPECT_EQ(wnoaQcFromImu(imu, 0, kMs, 50 * kMs, ref, g, ImuNoise{}, floor), floor)
      << "no pair of samples 50 ms apart";
}

}  // namespace
}  // namespace gpeio

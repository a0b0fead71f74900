// Measurement and state types shared by the estimator and the simulator.
// Time is always int64_t nanoseconds (t_ns); convert to seconds only inside arithmetic.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "gpeio/core/se3.h"

namespace gpeio {

using Timestamp = std::int64_t;  ///< nanoseconds

constexpr double kNsToS = 1e-9;
constexpr std::int64_t kSToNs = 1000000000LL;

inline double toSeconds(Timestamp t_ns) { return static_cast<double>(t_ns) * kNsToS; }

/// Largest |t_s| fromSecondsChecked accepts: int64 nanoseconds end at 9.22e9 s (292 years).
constexpr double kMaxAbsSeconds = 9.2e9;

/// Rounds to the nearest nanosecond, for values the program computed itself. Never undefined:
/// beyond the int64 range it saturates at INT64_MIN / INT64_MAX (and -inf / +inf with it);
/// NaN gives 0. Convert numbers a user gave with fromSecondsChecked instead.
inline Timestamp fromSeconds(double t_s) {
  const double x = t_s * 1e9 + (t_s >= 0 ? 0.5 : -0.5);
  if (!(x == x)) return 0;
  // 2^63 is exact in double; the cast is defined only strictly inside (-2^63 - 1, 2^63).
  if (x >= 9223372036854775808.0) return std::numeric_limits<Timestamp>::max();
  if (x <= -9223372036854775808.0) return std::numeric_limits<Timestamp>::min();
  return static_cast<Timestamp>(x);
}

/// fromSeconds for a number a user gave: throws std::invalid_argument naming `what` and the
/// value if t_s is NaN, infinite or beyond +-kMaxAbsSeconds.
Timestamp fromSecondsChecked(double t_s, const std::string& what);

/// One event of an event camera. polarity is +1 (ON, brightness up) or -1 (OFF).
struct Event {
  Timestamp t_ns = 0;
  std::uint16_t x = 0;
  std::uint16_t y = 0;
  std::int8_t polarity = 1;
};

/// One IMU sample in the IMU (body) frame b: gyro in rad/s, accel (specific force) in m/s^2.
struct ImuSample {
  Timestamp t_ns = 0;
  Vec3 gyro = Vec3::Zero();
  Vec3 accel = Vec3::Zero();
};

/// Mean and spread of the IMU samples with t_ns in [from_ns, to_ns]: the static test of the
/// initializer (a static start) and of the pipeline's outage report (an event camera at rest).
struct ImuSpread {
  int n = 0;                         ///< samples in the interval
  Vec3 gyro_mean = Vec3::Zero();     ///< rad/s
  Vec3 accel_mean = Vec3::Zero();    ///< m/s^2
  double gyro_std = 0;               ///< largest per-axis standard deviation, rad/s
  double accel_std = 0;              ///< largest per-axis standard deviation, m/s^2
};
ImuSpread imuSpread(const std::vector<ImuSample>& imu, Timestamp from_ns, Timestamp to_ns);

/// A stamped pose T_w_b (body/IMU frame b in world frame w).
struct StampedPose {
  Timestamp t_ns = 0;
  SE3d T_w_b;
};

/// Full inertial navigation state at time t_ns. v_w is the world-frame velocity of the body origin.
struct NavState {
  Timestamp t_ns = 0;
  SE3d T_w_b;
  Vec3 v_w = Vec3::Zero();
  Vec3 b_a = Vec3::Zero();  ///< accelerometer bias, m/s^2
  Vec3 b_g = Vec3::Zero();  ///< gyroscope bias, rad/s
};

/// Continuous-time IMU noise model in Kalibr units.
struct ImuNoise {
  double accel_noise_density = 0.1;    ///< m/s^2/sqrt(Hz)
  double accel_random_walk = 0.002;    ///< m/s^3/sqrt(Hz)
  double gyro_noise_density = 0.05;    ///< rad/s/sqrt(Hz)
  double gyro_random_walk = 4e-6;      ///< rad/s^2/sqrt(Hz)
  double rate_hz = 1000.0;             ///< nominal sample rate
};

/// A feature observation: feature id, time, and the undistorted normalised image
/// coordinates (x/z, y/z) in the camera frame. The pixel it came from is kept for reports.
struct FeatureObservation {
  std::int64_t feature_id = 0;
  Timestamp t_ns = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();      ///< distorted pixel as measured
  Eigen::Vector2d normalized = Eigen::Vector2d::Zero(); ///< undistorted, z = 1 plane
};

}  // namespace gpeio

// IMU synthesis from a trajectory (Kalibr noise model).
//
// For IMU sample n at t_n = t0 + n * dt (dt = round(1e9 / rate_hz) ns):
//   accel_n = R_w_b(t_n)^T (a_w(t_n) + (0, 0, gravity)) + b_a,n + sigma_a,d * N(0, I)
//   gyro_n  = omega_b(t_n)                              + b_g,n + sigma_g,d * N(0, I)
// White noise (Kalibr discretisation): sigma_d = sigma_c / sqrt(dt) = sigma_c * sqrt(rate),
// sigma_c = *_noise_density. Biases: b_0 = b_a0 / b_g0, b_{n+1} = b_n + sigma_b sqrt(dt) N(0, I),
// sigma_b = *_random_walk. With initial_*_bias_sigma > 0 (and add_noise), b_0 is drawn once
// per seed: b_0 = b_a0 + initial_accel_bias_sigma N(0, I) (gyro likewise), so that over a
// Monte-Carlo study the true initial bias is a draw from a stated prior and not one fixed
// value. The rate used is ImuSimConfig::rate_hz (ImuNoise::rate_hz is ignored
// here; callers keep the two equal). Accel noise, gyro noise, accel bias walk and gyro bias
// walk use four separate std::mt19937_64 streams seeded by deriveSeed(seed, 1..4); the initial
// accel and gyro bias draws use streams 5 and 6.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "gpeio/core/types.h"
#include "gpeio/sim/trajectory.h"

namespace gpeio::sim {

/// Deterministic, well-mixed seed of sub-stream `stream` of a master seed (splitmix64 of both).
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

struct ImuSimConfig {
  ImuNoise noise;                    ///< Kalibr continuous-time densities
  Vec3 b_a0 = Vec3::Zero();          ///< initial accelerometer bias, m/s^2
  Vec3 b_g0 = Vec3::Zero();          ///< initial gyroscope bias, rad/s
  double b_a0_sigma = 0;             ///< per-seed spread of the initial accel bias, m/s^2 (0: b_a0)
  double b_g0_sigma = 0;             ///< per-seed spread of the initial gyro bias, rad/s (0: b_g0)
  double rate_hz = 1000;             ///< sample rate, Hz (> 0)
  std::uint64_t seed = 1;            ///< master seed of the four noise streams
  double gravity = 9.81;             ///< m/s^2, along -z of the world
  bool add_noise = true;             ///< false: exact measurements, constant biases b_a0, b_g0
};

struct ImuGroundTruth {
  Timestamp t_ns = 0;
  Vec3 b_a = Vec3::Zero();
  Vec3 b_g = Vec3::Zero();
};

/// Streaming generator (constant memory, for long runs).
class ImuSimulator {
 public:
  /// Samples at t0, t0 + dt, ... up to and including the last one <= t1. Throws on a bad rate
  /// or a range outside the trajectory.
  ImuSimulator(const Trajectory& traj, const ImuSimConfig& cfg, Timestamp t0, Timestamp t1);
  /// False when past t1. Otherwise fills the next sample and (optionally) its true biases.
  bool next(ImuSample* sample, ImuGroundTruth* truth = nullptr);
  Timestamp period() const { return dt_ns_; }

 private:
  const Trajectory& traj_;
  ImuSimConfig cfg_;
  Timestamp t1_, dt_ns_, t_next_;
  double sigma_a_, sigma_g_, sigma_ba_, sigma_bg_;
  Vec3 b_a_, b_g_;
  std::mt19937_64 rng_a_, rng_g_, rng_ba_, rng_bg_;
  // One distribution per stream: std::normal_distribution caches a second variate, so
  // sharing one object between engines would mix the streams.
  std::normal_distribution<double> n_a_{0.0, 1.0}, n_g_{0.0, 1.0}, n_ba_{0.0, 1.0}, n_bg_{0.0, 1.0};
};

/// Whole-range convenience wrapper around ImuSimulator.
std::vector<ImuSample> simulateImu(const Trajectory& traj, const ImuSimConfig& cfg, Timestamp t0,
                                   Timestamp t1, std::vector<ImuGroundTruth>* biases = nullptr);

/// Exact (noise-free, bias-free) specific force and angular rate of a trajectory sample.
void idealImu(const TrajectorySample& s, double gravity, Vec3* accel, Vec3* gyro);

}  // namespace gpeio::sim

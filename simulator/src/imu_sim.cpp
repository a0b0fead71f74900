// IMU synthesis (see imu_sim.h).
#include "gpeio/sim/imu_sim.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gpeio::sim {

std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) {
  auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  return mix(mix(seed) ^ (stream * 0xd1b54a32d192ed03ULL + 0x8cb92ba72f3d8dd7ULL));
}

void idealImu(const TrajectorySample& s, double gravity, Vec3* accel, Vec3* gyro) {
  *accel = s.T_w_b.so3().inverse() * (s.a_w + Vec3(0, 0, gravity));
  *gyro = s.omega_b;
}

ImuSimulator::ImuSimulator(const Trajectory& traj, const ImuSimConfig& cfg, Timestamp t0,
                           Timestamp t1)
    : traj_(traj), cfg_(cfg), t1_(t1), t_next_(t0) {
  if (!(cfg.rate_hz > 0) || cfg.rate_hz > 1e9) {
    throw std::invalid_argument("ImuSimulator: rate_hz must be in (0, 1e9]");
  }
  const ImuNoise& n = cfg.noise;
  if (!(n.accel_noise_density >= 0) || !(n.gyro_noise_density >= 0) ||
      !(n.accel_random_walk >= 0) || !(n.gyro_random_walk >= 0)) {
    throw std::invalid_argument("ImuSimulator: noise densities must be >= 0");
  }
  if (t0 < traj.startTime() || t1 > traj.endTime() || t1 < t0) {
    std::ostringstream os;
    os << "ImuSimulator: range [" << t0 << ", " << t1 << "] ns is not inside the trajectory ["
       << traj.startTime() << ", " << traj.endTime() << "] ns";
    throw std::invalid_argument(os.str());
  }
  dt_ns_ = static_cast<Timestamp>(std::llround(1e9 / cfg.rate_hz));
  const double dt = toSeconds(dt_ns_);
  sigma_a_ = n.accel_noise_density / std::sqrt(dt);
  sigma_g_ = n.gyro_noise_density / std::sqrt(dt);
  sigma_ba_ = n.accel_random_walk * std::sqrt(dt);
  sigma_bg_ = n.gyro_random_walk * std::sqrt(dt);
  if (!(cfg.b_a0_sigma >= 0) || !(cfg.b_g0_sigma >= 0))
    throw std::invalid_argument("ImuSimulator: initial bias sigmas must be >= 0");
  b_a_ = cfg.b_a0;
  b_g_ = cfg.b_g0;
  if (cfg.add_noise) {
    std::mt19937_64 rng_a0(deriveSeed(cfg.seed, 5)), rng_g0(deriveSeed(cfg.seed, 6));
    std::normal_distribution<double> n01;
    if (cfg.b_a0_sigma > 0)
      for (int i = 0; i < 3; ++i) b_a_[i] += cfg.b_a0_sigma * n01(rng_a0);
    if (cfg.b_g0_sigma > 0)
      for (int i = 0; i < 3; ++i) b_g_[i] += cfg.b_g0_sigma * n01(rng_g0);
  }
  rng_a_.seed(deriveSeed(cfg.seed, 1));
  rng_g_.seed(deriveSeed(cfg.seed, 2));
  rng_ba_.seed(deriveSeed(cfg.seed, 3));
  rng_bg_.seed(deriveSeed(cfg.seed, 4));
}

bool ImuSimulator::next(ImuSample* sample, ImuGroundTruth* truth) {
  if (t_next_ > t1_) return false;
  const TrajectorySample s = traj_.sample(t_next_);
  Vec3 acc, gyr;
  idealImu(s, cfg_.gravity, &acc, &gyr);
  sample->t_ns = t_next_;
  sample->accel = acc + b_a_;
  sample->gyro = gyr + b_g_;
  if (truth) {
    truth->t_ns = t_next_;
    truth->b_a = b_a_;
    truth->b_g = b_g_;
  }
  if (cfg_.add_noise) {
    for (int i = 0; i < 3; ++i) sample->accel[i] += sigma_a_ * n_a_(rng_a_);
    for (int i = 0; i < 3; ++i) sample->gyro[i] += sigma_g_ * n_g_(rng_g_);
    for (int i = 0; i < 3; ++i) b_a_[i] += sigma_ba_ * n_ba_(rng_ba_);
    for (int i = 0; i < 3; ++i) b_g_[i] += sigma_bg_ * n_bg_(rng_bg_);
  }
  t_next_ += dt_ns_;
  return true;
}

std::vector<ImuSample> simulateImu(const Trajectory& traj, const ImuSimConfig& cfg, Timestamp t0,
                                   Timestamp t1, std::vector<ImuGroundTruth>* biases) {
  ImuSimulator sim(traj, cfg, t0, t1);
  std::vector<ImuSample> out;
  out.reserve(static_cast<size_t>((t1 - t0) / sim.period() + 1));
  if (biases) biases->clear();
  ImuSample s;
  ImuGroundTruth g;
  while (sim.next(&s, biases ? &g : nullptr)) {
    out.push_back(s);
    if (biases) biases->push_back(g);
  }
  return out;
}

}  // namespace gpeio::sim

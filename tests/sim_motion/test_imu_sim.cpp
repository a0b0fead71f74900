// IMU synthesis: exactness (integration returns to the ground-truth pose), noise statistics
// (Allan deviation against the Kalibr white-noise + random-walk model), determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "gpeio/sim/imu_sim.h"
#include "motion_test_utils.h"

namespace gpeio::sim {
namespace {

using test::randomSpline;

struct NavRk {
  Eigen::Quaterniond q;
  Vec3 v, p;
};

/// Classical RK4 on (q, v, p) with q_dot = 0.5 q (0, w), v_dot = R f + g, p_dot = v.
/// Step h = 2 dt_imu: samples k (start), k+1 (midpoint), k+2 (end).
NavRk rk4Step(const NavRk& x, const ImuSample& s0, const ImuSample& s1, const ImuSample& s2,
              double h, double gravity) {
  const Vec3 g(0, 0, -gravity);
  struct D {
    Eigen::Vector4d dq;
    Vec3 dv, dp;
  };
  auto f = [&](const NavRk& y, const ImuSample& s) {
    D d;
    Eigen::Quaterniond w(0, s.gyro.x(), s.gyro.y(), s.gyro.z());
    Eigen::Quaterniond qd = y.q * w;
    d.dq = 0.5 * qd.coeffs();
    d.dv = y.q.normalized().toRotationMatrix() * s.accel + g;
    d.dp = y.v;
    return d;
  };
  auto add = [](const NavRk& y, const D& d, double a) {
    NavRk r;
    r.q.coeffs() = y.q.coeffs() + a * d.dq;
    r.v = y.v + a * d.dv;
    r.p = y.p + a * d.dp;
    return r;
  };
  const D k1 = f(x, s0);
  const D k2 = f(add(x, k1, h / 2), s1);
  const D k3 = f(add(x, k2, h / 2), s1);
  const D k4 = f(add(x, k3, h), s2);
  NavRk r;
  r.q.coeffs() = x.q.coeffs() + h / 6 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq);
  r.q.normalize();
  r.v = x.v + h / 6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
  r.p = x.p + h / 6 * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
  return r;
}

TEST(ImuSim, NoiseFreeIntegrationReturnsToGroundTruth) {
  // 10 s of a random quintic spline (rates ~1-3 rad/s, accelerations of a few m/s^2).
  const SplineSE3 traj = randomSpline(6, 30, 400'000'000, 99);
  ASSERT_EQ(traj.endTime(), 10 * kSToNs);
  ImuSimConfig cfg;
  cfg.add_noise = false;
  cfg.rate_hz = 1000;
  cfg.b_a0 = Vec3(0.1, -0.2, 0.05);
  cfg.b_g0 = Vec3(0.01, 0.02, -0.03);
  std::vector<ImuGroundTruth> biases;
  std::vector<ImuSample> imu = simulateImu(traj, cfg, 0, traj.endTime(), &biases);
  ASSERT_EQ(imu.size(), 10001u);
  ASSERT_EQ(biases.size(), imu.size());
  for (size_t i = 0; i < imu.size(); ++i) {  // known constant biases, removed exactly
    EXPECT_EQ(biases[i].b_a, cfg.b_a0);
    imu[i].accel -= biases[i].b_a;
    imu[i].gyro -= biases[i].b_g;
  }
  const TrajectorySample s0 = traj.sample(0);
  NavRk x{s0.T_w_b.quat(), s0.v_w, s0.T_w_b.translation()};
  double max_omega = 0;
  for (size_t k = 0; k + 2 < imu.size(); k += 2) {
    x = rk4Step(x, imu[k], imu[k + 1], imu[k + 2], 0.002, cfg.gravity);
    max_omega = std::max(max_omega, imu[k].gyro.norm());
  }
  const TrajectorySample s1 = traj.sample(traj.endTime());
  EXPECT_GT(max_omega, 1.0);  // the motion is not trivial
  EXPECT_LT((x.p - s1.T_w_b.translation()).norm(), 1e-3);
  EXPECT_LT((x.v - s1.v_w).norm(), 1e-3);
  EXPECT_LT((SO3d(x.q).inverse() * s1.T_w_b.so3()).log().norm(), 1e-5);
}

TEST(ImuSim, StaticSpecificForceIsGravityInBody) {
  const SE3d T(SO3d::exp(Vec3(0.4, -0.3, 1.0)), Vec3(1, 2, 3));
  const StaticTrajectory traj(T, 0, kSToNs);
  ImuSimConfig cfg;
  cfg.add_noise = false;
  const auto imu = simulateImu(traj, cfg, 0, kSToNs / 10);
  ASSERT_FALSE(imu.empty());
  const Vec3 expect = T.so3().inverse() * Vec3(0, 0, 9.81);
  EXPECT_LT((imu.front().accel - expect).norm(), 1e-12);
  EXPECT_LT(imu.front().gyro.norm(), 1e-15);
  EXPECT_EQ(imu[1].t_ns - imu[0].t_ns, 1'000'000);
}

/// Overlapping Allan deviation of x (sample period dt) at cluster size m.
double allanDeviation(const std::vector<double>& x, double dt, size_t m) {
  std::vector<double> theta(x.size() + 1, 0.0);
  for (size_t i = 0; i < x.size(); ++i) theta[i + 1] = theta[i] + x[i] * dt;
  const double tau = m * dt;
  double sum = 0;
  const size_t n = theta.size() - 2 * m;
  for (size_t k = 0; k < n; ++k) {
    const double d = theta[k + 2 * m] - 2 * theta[k + m] + theta[k];
    sum += d * d;
  }
  return std::sqrt(sum / (2 * tau * tau * n));
}

TEST(ImuSim, AllanDeviationMatchesKalibrModel) {
  // 1000 s static at 1 kHz. Accelerometer white-noise dominated, gyroscope random-walk
  // dominated at tau = 1 s, so both terms of the model are exercised.
  ImuSimConfig cfg;
  cfg.rate_hz = 1000;
  cfg.seed = 2024;
  cfg.noise.accel_noise_density = 0.02;
  cfg.noise.accel_random_walk = 0.01;
  cfg.noise.gyro_noise_density = 0.001;
  cfg.noise.gyro_random_walk = 0.003;
  const Timestamp T = 1000 * kSToNs;
  const StaticTrajectory traj(SE3d(SO3d::exp(Vec3(0.1, 0.2, 0.3)), Vec3::Zero()), 0, T);
  ImuSimulator sim(traj, cfg, 0, T - 1);
  std::vector<std::vector<double>> ch(6);
  for (auto& c : ch) c.reserve(1000000);
  ImuSample s;
  while (sim.next(&s)) {
    for (int i = 0; i < 3; ++i) ch[i].push_back(s.accel[i]);
    for (int i = 0; i < 3; ++i) ch[3 + i].push_back(s.gyro[i]);
  }
  ASSERT_EQ(ch[0].size(), 1000000u);
  const double dt = 1e-3;
  for (int c = 0; c < 6; ++c) {
    const double sw = c < 3 ? cfg.noise.accel_noise_density : cfg.noise.gyro_noise_density;
    const double sb = c < 3 ? cfg.noise.accel_random_walk : cfg.noise.gyro_random_walk;
    for (size_t m : {100u, 1000u}) {
      const double tau = m * dt;
      const double model = std::sqrt(sw * sw / tau + sb * sb * tau / 3);
      const double meas = allanDeviation(ch[c], dt, m);
      EXPECT_NEAR(meas / model, 1.0, 0.10) << "channel " << c << " tau " << tau;
    }
  }
}

TEST(ImuSim, SameSeedSameSamplesDifferentSeedDifferent) {
  const SplineSE3 traj = randomSpline(6, 12, 200'000'000, 4);
  ImuSimConfig cfg;
  cfg.seed = 17;
  std::vector<ImuGroundTruth> ba, bb;
  const auto a = simulateImu(traj, cfg, 0, kSToNs, &ba);
  const auto b = simulateImu(traj, cfg, 0, kSToNs, &bb);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t_ns, b[i].t_ns);
    EXPECT_EQ(a[i].accel, b[i].accel);
    EXPECT_EQ(a[i].gyro, b[i].gyro);
    EXPECT_EQ(ba[i].b_g, bb[i].b_g);
  }
  cfg.seed = 18;
  const auto c = simulateImu(traj, cfg, 0, kSToNs);
  int differ = 0;
  for (size_t i = 0; i < a.size(); ++i) differ += (a[i].accel != c[i].accel) ? 1 : 0;
  EXPECT_EQ(differ, static_cast<int>(a.size()));
  // The four streams are distinct: accel and gyro noise are not the same numbers rescaled.
  cfg.seed = 17;
  cfg.noise.accel_noise_density = cfg.noise.gyro_noise_density;
  cfg.noise.accel_random_walk = cfg.noise.gyro_random_walk = 0;
  ImuSimConfig clean = cfg;
  clean.add_noise = false;
  const auto n = simulateImu(traj, cfg, 0, kSToNs / 10);
  const auto z = simulateImu(traj, clean, 0, kSToNs / 10);
  EXPECT_NE((n[3].accel - z[3].accel).x(), (n[3].gyro - z[3].gyro).x());
  EXPECT_NE(deriveSeed(1, 1), deriveSeed(1, 2));
  EXPECT_NE(deriveSeed(1, 1), deriveSeed(2, 1));
}

TEST(ImuSim, InitialBiasIsDrawnPerSeedFromItsSigma) {
  // Over a Monte-Carlo study the true initial bias must be a draw from the prior the
  // estimator states, not one fixed value: b_0 = b_a0 + sigma N(0, I), one draw per seed, the
  // same for the same seed, and the noise streams untouched by it.
  const SplineSE3 traj = randomSpline(6, 12, 200'000'000, 4);
  ImuSimConfig cfg;
  cfg.b_a0 = Vec3(0.05, -0.03, 0.08);
  cfg.b_g0 = Vec3(0.002, -0.003, 0.001);
  cfg.noise.accel_random_walk = cfg.noise.gyro_random_walk = 0;
  auto first_bias = [&](const ImuSimConfig& c) {
    std::vector<ImuGroundTruth> b;
    simulateImu(traj, c, 0, kSToNs / 100, &b);
    return b.front();
  };
  // sigma 0 keeps b_a0 / b_g0 exactly (the scenes' default).
  EXPECT_EQ(first_bias(cfg).b_a, cfg.b_a0);
  EXPECT_EQ(first_bias(cfg).b_g, cfg.b_g0);
  ImuSimConfig drawn = cfg;
  drawn.b_a0_sigma = 0.2;
  drawn.b_g0_sigma = 0.005;
  // The same seed gives the same draw; the white noise is the same as without the draw.
  drawn.seed = cfg.seed = 7;
  std::vector<ImuGroundTruth> b1, b2;
  const auto s1 = simulateImu(traj, drawn, 0, kSToNs / 100, &b1);
  const auto s2 = simulateImu(traj, drawn, 0, kSToNs / 100, &b2);
  const auto s0 = simulateImu(traj, cfg, 0, kSToNs / 100);
  EXPECT_EQ(b1.front().b_a, b2.front().b_a);
  for (size_t i = 0; i < s1.size(); ++i) {
    EXPECT_EQ(s1[i].accel, s2[i].accel);
    EXPECT_NEAR((s1[i].accel - s0[i].accel - (b1.front().b_a - cfg.b_a0)).norm(), 0, 1e-12);
    EXPECT_NEAR((s1[i].gyro - s0[i].gyro - (b1.front().b_g - cfg.b_g0)).norm(), 0, 1e-12);
  }
  // Over 600 seeds the draws have mean b_a0 and the stated spread (each axis), and the accel
  // and gyro draws are independent of each other.
  const int n = 600;
  Vec3 ma = Vec3::Zero(), va = Vec3::Zero(), mg = Vec3::Zero(), vg = Vec3::Zero();
  double cross = 0;
  for (int k = 1; k <= n; ++k) {
    drawn.seed = static_cast<std::uint64_t>(k);
    const ImuGroundTruth b = first_bias(drawn);
    const Vec3 za = (b.b_a - cfg.b_a0) / drawn.b_a0_sigma, zg = (b.b_g - cfg.b_g0) / drawn.b_g0_sigma;
    ma += za, va += za.cwiseAbs2(), mg += zg, vg += zg.cwiseAbs2();
    cross += za.x() * zg.x();
  }
  for (int i = 0; i < 3; ++i) {
    // Standard errors: mean 1/sqrt(600) = 0.041, variance sqrt(2/600) = 0.058; 4 sigma.
    EXPECT_NEAR(ma[i] / n, 0, 0.17) << "axis " << i;
    EXPECT_NEAR(mg[i] / n, 0, 0.17) << "axis " << i;
    EXPECT_NEAR(va[i] / n, 1, 0.23) << "axis " << i;
    EXPECT_NEAR(vg[i] / n, 1, 0.23) << "axis " << i;
  }
  EXPECT_NEAR(cross / n, 0, 0.17);
  drawn.b_a0_sigma = -1;
  EXPECT_THROW(first_bias(drawn), std::invalid_argument);
}

}  // namespace
}  // namespace gpeio::sim

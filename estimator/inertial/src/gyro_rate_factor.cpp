#include "gpeio/inertial/gyro_rate_factor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gpeio {

GyroRateMeasurement gyroRateAt(const std::vector<ImuSample>& imu, Timestamp t_ns,
                               Timestamp half_window_ns, const ImuNoise& noise) {
  if (half_window_ns < 0) throw std::invalid_argument("gyroRateAt: negative half window");
  const auto byTime = [](const ImuSample& s, Timestamp t) { return s.t_ns < t; };
  const auto lo = std::lower_bound(imu.begin(), imu.end(), t_ns - half_window_ns, byTime);
  const auto hi = std::lower_bound(imu.begin(), imu.end(), t_ns + half_window_ns + 1, byTime);
  if (lo == hi)
    throw std::invalid_argument("gyroRateAt: no gyro sample within " +
                                std::to_string(half_window_ns) + " ns of t = " +
                                std::to_string(t_ns) + " ns");
  GyroRateMeasurement m;
  m.samples = static_cast<int>(hi - lo);
  const double var = noise.gyro_noise_density * noise.gyro_noise_density * noise.rate_hz;
  double tbar = 0;
  Vec3 wbar = Vec3::Zero();
  for (auto it = lo; it != hi; ++it) {
    tbar += toSeconds(it->t_ns - t_ns);
    wbar += it->gyro;
  }
  tbar /= m.samples;
  wbar /= m.samples;
  double stt = 0;
  Vec3 stw = Vec3::Zero();
  for (auto it = lo; it != hi; ++it) {
    const double dt = toSeconds(it->t_ns - t_ns) - tbar;
    stt += dt * dt;
    stw += dt * (it->gyro - wbar);
  }
  // Intercept at the knot time (t = 0): wbar - slope * tbar; a single sample (or samples at
  // one time) has no slope.
  const bool line = stt > 0.0;
  const Vec3 slope = line ? Vec3(stw / stt) : Vec3::Zero();
  m.omega = wbar - slope * tbar;
  const double v = var * (1.0 / m.samples + (line ? tbar * tbar / stt : 0.0));
  // The rate's curvature inside the window: the spread of the samples about the line beyond
  // the white noise (n > 2; a fast motion's rate bends by ~1e-2 rad/s within +-2 ms).
  Vec3 bend = Vec3::Zero();
  if (line && m.samples > 2) {
    for (auto it = lo; it != hi; ++it) {
      const double dt = toSeconds(it->t_ns - t_ns);
      bend += (it->gyro - (m.omega + slope * dt)).cwiseAbs2();
    }
    bend /= (m.samples - 2);
    bend = (bend.array() - var).max(0.0).matrix();
  }
  // A noise-free model (tests) still gets a finite weight: 1e-6 rad/s.
  for (int i = 0; i < 3; ++i) m.sigma[i] = std::max(std::sqrt(v + bend[i]), 1e-6);
  return m;
}

bool GyroRateFactor::Evaluate(double const* const* p, double* residuals,
                              double** jacobians) const {
  for (int i = 0; i < 3; ++i)
    residuals[i] = (p[0][3 + i] + p[1][3 + i] - m_.omega[i]) / m_.sigma[i];
  if (!jacobians) return true;
  // omega_b (varpi[3..5]) and b_g (bias[3..5]) enter the same way: identical Jacobians.
  for (int k = 0; k < 2; ++k) {
    if (!jacobians[k]) continue;
    Eigen::Map<Eigen::Matrix<double, 3, 6, Eigen::RowMajor>> J(jacobians[k]);
    J.setZero();
    for (int i = 0; i < 3; ++i) J(i, 3 + i) = 1.0 / m_.sigma[i];
  }
  return true;
}

}  // namespace gpeio

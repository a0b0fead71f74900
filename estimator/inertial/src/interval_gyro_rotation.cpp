#include "gpeio/inertial/interval_gyro_rotation.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gpeio {

IntervalGyroRotation::IntervalGyroRotation(const std::vector<ImuSample>& imu, Timestamp t1_ns,
                                           Timestamp t2_ns, const Vec3& b_g)
    : b_g_(b_g) {
  if (t2_ns <= t1_ns) throw std::invalid_argument("IntervalGyroRotation: t2 <= t1");
  const auto byTime = [](const ImuSample& s, Timestamp t) { return s.t_ns < t; };
  // First sample at or after each end; a sample before it must exist unless it is the end.
  const auto lo = std::lower_bound(imu.begin(), imu.end(), t1_ns, byTime);
  const auto hi = std::lower_bound(imu.begin(), imu.end(), t2_ns, byTime);
  if (lo == imu.end() || hi == imu.end() || (lo == imu.begin() && lo->t_ns != t1_ns))
    throw std::invalid_argument("IntervalGyroRotation: the IMU samples do not cover [" +
                                std::to_string(t1_ns) + ", " + std::to_string(t2_ns) + "] ns");
  // Rate at t from the first sample at or after it (it) and the one before.
  const auto rate = [&](std::vector<ImuSample>::const_iterator it, Timestamp t) -> Vec3 {
    if (it->t_ns == t) return it->gyro - b_g;
    const ImuSample& a = *(it - 1);
    const double s = static_cast<double>(t - a.t_ns) / static_cast<double>(it->t_ns - a.t_ns);
    return (1 - s) * a.gyro + s * it->gyro - b_g;
  };
  t_.push_back(t1_ns);
  w_.push_back(rate(lo, t1_ns));
  for (auto it = lo; it != hi; ++it)
    if (it->t_ns > t1_ns) {
      t_.push_back(it->t_ns);
      w_.push_back(it->gyro - b_g);
    }
  t_.push_back(t2_ns);
  w_.push_back(rate(hi, t2_ns));
  R_.reserve(t_.size());
  J_.reserve(t_.size());
  R_.push_back(SO3d::Identity());
  J_.push_back(Mat3::Zero());
  for (size_t k = 1; k < t_.size(); ++k) {
    const double h = toSeconds(t_[k] - t_[k - 1]);
    const Vec3 theta = 0.5 * (w_[k - 1] + w_[k]) * h;
    const SO3d step = SO3d::exp(theta);
    R_.push_back(R_[k - 1] * step);
    // dR_k Exp(J_k d) Exp(theta - h d) ~= dR_k+1 Exp((step^T J_k - J_r(theta) h) d).
    J_.push_back(step.matrix().transpose() * J_[k - 1] - SO3d::rightJacobian(theta) * h);
  }
}

SO3d IntervalGyroRotation::at(Timestamp tau_ns, Mat3* J_bg) const {
  const Timestamp tau = std::clamp(tau_ns, t_.front(), t_.back());
  const size_t k = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), tau) - t_.begin());
  if (k >= t_.size()) {
    if (J_bg) *J_bg = J_.back();
    return R_.back();
  }
  // Between t_[k-1] and t_[k] the rate is linear: the midpoint rule up to tau.
  const double h = toSeconds(t_[k] - t_[k - 1]);
  const double s = toSeconds(tau - t_[k - 1]);
  const Vec3 w_tau = w_[k - 1] + (s / h) * (w_[k] - w_[k - 1]);
  const Vec3 theta = 0.5 * (w_[k - 1] + w_tau) * s;
  const SO3d step = SO3d::exp(theta);
  if (J_bg) *J_bg = step.matrix().transpose() * J_[k - 1] - SO3d::rightJacobian(theta) * s;
  return R_[k - 1] * step;
}

SO3d IntervalGyroRotation::at(Timestamp tau_ns, const Vec3& b_g) const {
  Mat3 J;
  const SO3d R = at(tau_ns, &J);
  return R * SO3d::exp(J * (b_g - b_g_));
}

}  // namespace gpeio

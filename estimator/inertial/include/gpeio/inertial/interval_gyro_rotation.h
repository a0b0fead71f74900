// The gyroscope's rotation over one knot interval, for CT-IMU observations inside it.
//
// CT-IMU takes the pose at an observation's time from the WNOA interpolation of the two knots
// (wnoa.h). Its rotation is a cubic in the local variable, exact only while the body rate
// changes slowly against the knot spacing. On the ECD poster_6dof trajectory at Dt = 0.05 s
// the cubic through the TRUE knot states misses the true rotation by 1.1e-2 rad RMS (2.2 px at
// f = 200 px, 0.1 rad at worst) over the whole sequence; the simulated ideal tracks of a 10 s
// stretch reproject with 1.39 px RMS per axis from those poses against 0.505 px from the true
// ones (pixel noise 0.5 px). Boxes and room give below 1e-6 rad
// (reports/backend/ct_gyro_rotation.md).
//
// The gyro samples the interval at the IMU rate, so the rotation of b(tau) in b(t1),
//   dR(tau) = prod_k Exp((omega_k + omega_k+1)/2 h_k),   omega = gyro - b_g,
// (midpoint rule, the rate linear between samples and interpolated at t1, tau and t2) follows
// that motion to the integration error. With BackendConfig::ct_gyro_rotation the CT-IMU
// projection factor takes the observation's rotation as R_w_b(t1) dR(tau) and keeps the WNOA
// interpolation for its position.
#pragma once

#include <vector>

#include "gpeio/core/types.h"

namespace gpeio {

class IntervalGyroRotation {
 public:
  /// Integrates gyro - b_g over [t1_ns, t2_ns]. Throws std::invalid_argument if t2 <= t1 or
  /// the samples (time-sorted) do not bracket both ends.
  IntervalGyroRotation(const std::vector<ImuSample>& imu, Timestamp t1_ns, Timestamp t2_ns,
                       const Vec3& b_g);
  /// dR(tau), the rotation of b(tau) in b(t1); tau is clamped to [t1, t2]. J_bg (optional)
  /// receives d dR / d b_g in the right tangent: dR(b_g + d) ~= dR(b_g) Exp(J_bg d).
  SO3d at(Timestamp tau_ns, Mat3* J_bg = nullptr) const;
  /// dR(tau) for a gyro bias b_g other than the one integrated with, to first order.
  SO3d at(Timestamp tau_ns, const Vec3& b_g) const;
  const Vec3& biasLin() const { return b_g_; }
  Timestamp t1() const { return t_.front(); }
  Timestamp t2() const { return t_.back(); }

 private:
  Vec3 b_g_;                  ///< the bias integrated with
  std::vector<Timestamp> t_;  ///< t1, the samples strictly inside, t2
  std::vector<Vec3> w_;       ///< bias-corrected rate at t_
  std::vector<SO3d> R_;       ///< dR(t_)
  std::vector<Mat3> J_;       ///< d dR(t_) / d b_g
};

}  // namespace gpeio

// The gyroscope's reading at a CT-IMU knot ties the knot's angular rate: the WNOA state's
// twist varpi = [v_b; omega_b] is the body's, and the gyro measures omega_b + b_g + noise.
// The discrete IMU factor between knots constrains the velocity v_w = R v_b but not omega;
// without this factor omega is held only by the WNOA prior (through the pose increment,
// sigma ~ sqrt(Dt Qc / 3)), which leaves the interpolation between knots free once Qc is as
// large as a fast motion needs (wnoa_qc.h).
//
// Measurement: a straight line fitted (least squares, per axis) to the n gyro samples within
// +-half_window of the knot time and evaluated there (a window off-centre on the sample grid
// would bias a plain mean by the angular acceleration times the offset),
//   r = S (omega_b + b_g - omega_meas),  S = I / sigma,
// sigma^2 = sigma_g^2 rate (1/n + tbar^2 / sum (t_i - tbar)^2) + bend^2: the intercept's
// variance under the white-noise model (sigma_g^2 rate is the per-sample variance; one
// sample: its variance), plus the rate's curvature inside the window, estimated per axis as
// the samples' mean squared residual about the line (n - 2 dof) minus the white-noise share.
// Without the curvature term the factor is inconsistent in fast motion: on poster_6dof's fast
// half the rate bends by ~1e-2 rad/s within +-2 ms, ten times the DAVIS noise of the fit,
// and CT-IMU lost vision 3 times per minute (reports/backend/adaptive_qc.md).
#pragma once

#include <vector>

#include <ceres/sized_cost_function.h>

#include "gpeio/core/types.h"

namespace gpeio {

/// A gyro rate measurement at a knot: the fitted rate and its standard deviation per axis.
struct GyroRateMeasurement {
  Vec3 omega = Vec3::Zero();   ///< gyro reading at the knot time (bias included), rad/s
  Vec3 sigma = Vec3::Ones();   ///< rad/s
  int samples = 0;
};

/// The measurement at t_ns from the samples in [t_ns - half_window_ns, t_ns + half_window_ns]
/// (time-sorted). Throws std::invalid_argument if there is none or half_window_ns < 0.
GyroRateMeasurement gyroRateAt(const std::vector<ImuSample>& imu, Timestamp t_ns,
                               Timestamp half_window_ns, const ImuNoise& noise);

/// Blocks varpi (6, [v_b; omega_b]) and bias (6, [b_a; b_g]); residual 3.
class GyroRateFactor final : public ceres::SizedCostFunction<3, 6, 6> {
 public:
  explicit GyroRateFactor(const GyroRateMeasurement& m) : m_(m) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  GyroRateMeasurement m_;
};

}  // namespace gpeio

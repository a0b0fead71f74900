// Discrete on-manifold IMU preintegration (Forster, Carlone, Dellaert, Scaramuzza, "On-Manifold
// Preintegration for Real-Time Visual-Inertial Odometry", T-RO 2016).
//
// Between t_i and t the preintegrated quantities (for a fixed linearisation bias b_a, b_g) are
//   dR = prod Exp((w_k - b_g) dt_k),  dv = sum dR_k (a_k - b_a) dt_k,  dp = double sum,
// so that, with gravity g_w and Dt = t - t_i,
//   R_j = R_i dR,  v_j = v_i + g_w Dt + R_i dv,  p_j = p_i + v_i Dt + 1/2 g_w Dt^2 + R_i dp.
//
// Integration knots are t_i, every sample time strictly inside (t_i, t_j), and t_j; the IMU
// values at t_i and t_j are linearly interpolated between the neighbouring samples, so a
// window may start and end anywhere between samples. Per step [t_k, t_k+1] (length d):
//   Rectangle: w = w_k - b_g,              a_mid = dR_k (a_k - b_a)
//   Midpoint : w = (w_k + w_k+1)/2 - b_g,  a_mid = (dR_k (a_k - b_a) + dR_k+1 (a_k+1 - b_a))/2
//   dR_k+1 = dR_k Exp(w d),  dv_k+1 = dv_k + a_mid d,  dp_k+1 = dp_k + dv_k d + a_mid d^2/2.
//
// Errors and covariance. The measured increments are the true ones perturbed on the right:
//   dR_meas = dR_true Exp(e_R), dv_meas = dv_true + e_v, dp_meas = dp_true + e_p,
// and `cov` is the 9x9 covariance of [e_R; e_v; e_p] (this order). It is propagated exactly
// through the linearised discrete step (the same linearisation gives the bias Jacobians),
// with one white-noise draw per step for gyro and accelerometer of covariance
// sigma_c^2 / d * I (Kalibr continuous density sigma_c discretised over the step d).
// The bias Jacobians are the exact derivatives of the discrete scheme, d(dR)/db_g being with
// respect to the right perturbation of dR: dR(b_g + db) ~= dR Exp(dR_dbg db).
#pragma once

#include <vector>

#include "gpeio/core/types.h"
#include "gpeio/inertial/inertial_config.h"

namespace gpeio {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat96 = Eigen::Matrix<double, 9, 6>;

/// Preintegrated IMU increments from t_i_ns to t_ns for the linearisation bias (b_a_lin,
/// b_g_lin), with first-order bias Jacobians and covariance.
struct PreintegratedImu {
  Timestamp t_i_ns = 0;  ///< start of the window
  Timestamp t_ns = 0;    ///< time the increments refer to
  double dt = 0.0;       ///< t_ns - t_i_ns in seconds
  SO3d dR;               ///< rotation increment R_bi_bt
  Vec3 dv = Vec3::Zero();
  Vec3 dp = Vec3::Zero();
  /// d[dR (right tangent); dv; dp] / d[b_a; b_g] (9x6).
  Mat96 bias_jacobian = Mat96::Zero();
  Mat9 cov = Mat9::Zero();  ///< covariance of [e_R; e_v; e_p]
  Vec3 b_a_lin = Vec3::Zero();
  Vec3 b_g_lin = Vec3::Zero();

  Mat3 dR_dbg() const { return bias_jacobian.block<3, 3>(0, 3); }
  Mat3 dv_dba() const { return bias_jacobian.block<3, 3>(3, 0); }
  Mat3 dv_dbg() const { return bias_jacobian.block<3, 3>(3, 3); }
  Mat3 dp_dba() const { return bias_jacobian.block<3, 3>(6, 0); }
  Mat3 dp_dbg() const { return bias_jacobian.block<3, 3>(6, 3); }

  /// First-order bias-corrected increments for a new bias (Forster eq. 44).
  SO3d correctedRotation(const Vec3& b_g) const {
    return correctRotation(dR, dR_dbg(), b_g_lin, b_g);
  }
  /// The rotation correction alone, for a caller that keeps only these three quantities of a
  /// PreintegratedImu: dR Exp(dR_dbg (b_g - b_g_lin)).
  static SO3d correctRotation(const SO3d& dR, const Mat3& dR_dbg, const Vec3& b_g_lin,
                              const Vec3& b_g) {
    return dR * SO3d::exp(dR_dbg * (b_g - b_g_lin));
  }
  Vec3 correctedVelocity(const Vec3& b_a, const Vec3& b_g) const {
    return dv + dv_dba() * (b_a - b_a_lin) + dv_dbg() * (b_g - b_g_lin);
  }
  Vec3 correctedPosition(const Vec3& b_a, const Vec3& b_g) const {
    return dp + dp_dba() * (b_a - b_a_lin) + dp_dbg() * (b_g - b_g_lin);
  }

  /// Predicts the state at t_ns from the state at t_i_ns with the bias-corrected increments:
  /// R_j = R_i dR, v_j = v_i + g Dt + R_i dv, p_j = p_i + v_i Dt + g Dt^2/2 + R_i dp.
  /// The biases of `state_i` are used for the correction; t_ns of the result is set.
  NavState predict(const NavState& state_i, const Vec3& gravity_w) const;
};

/// Accumulates PreintegratedImu over one window [t_i, t_j] and keeps the value at every
/// integration knot so that at(t) can return the increments at any t in the window.
class Preintegrator {
 public:
  Preintegrator(const PreintegrationConfig& config, const Vec3& b_a_lin, const Vec3& b_g_lin);

  /// Integrates over [t_i_ns, t_j_ns] (t_j_ns > t_i_ns). `samples` must be sorted with strictly
  /// increasing t_ns and contain a sample at or before t_i_ns and one at or after t_j_ns (only
  /// the samples needed are read). Replaces any previous window. Throws std::runtime_error
  /// naming the offending times on bad input (unsorted, not covering, non-finite).
  void integrate(const std::vector<ImuSample>& samples, Timestamp t_i_ns, Timestamp t_j_ns);
  void integrate(const ImuSample* samples, std::size_t count, Timestamp t_i_ns, Timestamp t_j_ns);

  /// Re-integrates the stored window with a new linearisation bias (no new IMU data needed).
  void reintegrate(const Vec3& b_a_lin, const Vec3& b_g_lin);

  /// Increments over the whole window [t_i, t_j]. Throws if nothing was integrated.
  const PreintegratedImu& result() const;
  /// Increments over [t_i, t] for any t in [t_i, t_j]: the stored knot before t followed by
  /// one partial step to t with the IMU interpolated at t. Identical (to rounding) to
  /// integrating a window that ends at t. Throws if t is outside the window.
  PreintegratedImu at(Timestamp t_ns) const;

  bool empty() const { return states_.empty(); }
  Timestamp startTime() const;
  Timestamp endTime() const;
  const PreintegrationConfig& config() const { return config_; }
  /// Number of integration knots (steps + 1).
  std::size_t numKnots() const { return knots_.size(); }

 private:
  struct Knot {
    Timestamp t_ns;
    Vec3 gyro;
    Vec3 accel;
  };
  void propagateAll();
  void step(const PreintegratedImu& s, const Knot& k0, const Knot& k1, PreintegratedImu* out) const;
  static Knot lerp(const Knot& a, const Knot& b, Timestamp t_ns);

  PreintegrationConfig config_;
  Vec3 b_a_lin_, b_g_lin_;
  std::vector<Knot> knots_;
  std::vector<PreintegratedImu> states_;
};

}  // namespace gpeio

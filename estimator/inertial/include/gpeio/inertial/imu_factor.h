// IMU preintegration factor (Forster et al. 2016) between two IMU states i and j.
//
// Residual (15) = [r_R; r_v; r_p; r_ba; r_bg] with d = b_i - b_lin (first-order correction)
//   r_R  = Log( (dR Exp(dR_dbg d_g))^T R_i^T R_j )
//   r_v  = R_i^T (v_j - v_i - g Dt)              - (dv + dv_dba d_a + dv_dbg d_g)
//   r_p  = R_i^T (p_j - p_i - v_i Dt - g Dt^2/2) - (dp + dp_dba d_a + dp_dbg d_g)
//   r_ba = b_a,j - b_a,i,   r_bg = b_g,j - b_g,i
// whitened by the square-root information of blockdiag(cov_9 (preintegration),
// sigma_ba^2 Dt I, sigma_bg^2 Dt I) (Kalibr random-walk densities).
//
// Parameter blocks. ImuFactor: T_w_b_i (7, SE3Manifold), v_w_i (3), bias_i (6), T_w_b_j (7),
// v_w_j (3), bias_j (6). The bias is ONE block of 6 ordered [b_a; b_g] (fewer blocks, and
// the two biases are always estimated together). ImuTwistFactor replaces each world velocity
// by the WNOA body twist varpi_b = [v_b; omega_b] (6) through v_w = R_w_b v_b (CT-IMU).
// Jacobians are analytic, taken with respect to the right tangent [rho; phi] of each pose and
// handed to Ceres in ambient form (J_tangent * MinusJacobian); Evaluate() does not allocate.
// The preintegration is linearised once: if |b_i - b_lin| grows large, re-integrate
// (Preintegrator::reintegrate) and build a new factor.
#pragma once

#include <ceres/sized_cost_function.h>

#include "gpeio/inertial/preintegration.h"

namespace gpeio {

using Vec15 = Eigen::Matrix<double, 15, 1>;
using Mat15 = Eigen::Matrix<double, 15, 15>;

/// The whitened IMU residual and its tangent Jacobians, usable outside Ceres.
class ImuResidual {
 public:
  struct Jacobians {
    Eigen::Matrix<double, 15, 6> T_i, b_i, T_j, b_j;  ///< T: right tangent [rho; phi]
    Eigen::Matrix<double, 15, 3> v_i, v_j;
  };

  /// Throws std::runtime_error if the covariance is not positive definite (e.g. zero
  /// random-walk densities) or pim.dt <= 0.
  ImuResidual(const PreintegratedImu& pim, const ImuNoise& noise, const Vec3& gravity_w);

  /// Whitened residual (and whitened Jacobians if J != nullptr). Biases are [b_a; b_g].
  void evaluate(const SE3d& T_i, const Vec3& v_i, const Vec6& bias_i, const SE3d& T_j,
                const Vec3& v_j, const Vec6& bias_j, Vec15* residual, Jacobians* J) const;
  /// Unwhitened residual (for reports and tests).
  Vec15 rawResidual(const SE3d& T_i, const Vec3& v_i, const Vec6& bias_i, const SE3d& T_j,
                    const Vec3& v_j, const Vec6& bias_j) const;

  const PreintegratedImu& preintegrated() const { return pim_; }
  const Vec3& gravity() const { return g_; }
  /// Full 15x15 covariance and square-root information (S^T S = covariance^-1).
  Mat15 covariance() const;
  Mat15 sqrtInformation() const;

 private:
  void unwhitened(const SE3d& T_i, const Vec3& v_i, const Vec6& bias_i, const SE3d& T_j,
                  const Vec3& v_j, const Vec6& bias_j, Vec15* r, Jacobians* J) const;

  PreintegratedImu pim_;
  Vec3 g_;
  Mat9 sqrt_info9_;  ///< lower-triangular L^-1 with cov_9 = L L^T
  Vec6 bias_weight_; ///< 1 / (sigma_b sqrt(Dt)) for [b_a; b_g]
};

/// What ImuFactor and ImuTwistFactor share: blocks T_w_b_i (7), velocity_i (kVelocity),
/// bias_i (6), T_w_b_j (7), velocity_j (kVelocity), bias_j (6), and the residual they evaluate.
template <int kVelocity>
class ImuFactorBase : public ceres::SizedCostFunction<15, 7, kVelocity, 6, 7, kVelocity, 6> {
 public:
  ImuFactorBase(const PreintegratedImu& pim, const ImuNoise& noise,
                const Vec3& gravity_w = Vec3(0, 0, -9.81))
      : res_(pim, noise, gravity_w) {}
  const ImuResidual& residual() const { return res_; }

 protected:
  ImuResidual res_;
};

/// Ceres factor: blocks T_w_b_i (7), v_w_i (3), bias_i (6), T_w_b_j (7), v_w_j (3), bias_j (6).
class ImuFactor final : public ImuFactorBase<3> {
 public:
  using ImuFactorBase<3>::ImuFactorBase;
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
};

/// Ceres factor for WNOA states: blocks T_w_b_i (7), varpi_i (6), bias_i (6), T_w_b_j (7),
/// varpi_j (6), bias_j (6), with v_w = R_w_b * varpi.head<3>() (see worldVelocityFromTwist).
class ImuTwistFactor final : public ImuFactorBase<6> {
 public:
  using ImuFactorBase<6>::ImuFactorBase;
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
};

}  // namespace gpeio

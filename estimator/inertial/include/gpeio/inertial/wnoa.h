// White-noise-on-acceleration (WNOA, "constant velocity") Gaussian-process prior on SE(3),
// as used by the CT-IMU twin (paper eq. GPprior / PriorRes; Anderson & Barfoot 2015).
//
// State at a knot: T = T_w_b (body in world, right perturbation T Exp(xi), xi = [rho; phi])
// and varpi = [v_b; omega_b], the BODY twist (translation first) with dT/dt = T varpi^.
// Note v_b = R_w_b^T v_w (the body-frame velocity of the body origin, not its negative as
// with STEAM's T_b_w convention, see estimator_anchors.md 3.5): v_w = R_w_b v_b.
//
// Local variable on [t1, t2]: T(t) = T1 Exp(xi(t)), xi(t1) = 0, and from dT/dt = T varpi^,
//   varpi(t) = J_r(xi(t)) dxi/dt   <=>   dxi/dt = J_r(xi)^-1 varpi.
// The local state gamma = [xi; dxi/dt] is a linear WNOA process, d^2 xi/dt^2 = w(t),
// w ~ GP(0, Qc delta(t - t')), so gamma1 = [0; varpi1], gamma2 = [xi21; J_r^-1(xi21) varpi2]
// with xi21 = Log(T1^-1 T2), Dt = t2 - t1, and the prior residual gamma2 - Phi(Dt) gamma1 is
//
//     e = [ xi21 - Dt varpi1 ;  J_r^-1(xi21) varpi2 - varpi1 ]            (12)
//     Q(Dt) = [ Dt^3/3 Qc   Dt^2/2 Qc ;  Dt^2/2 Qc   Dt Qc ]
//
// This is the paper's eq. (PriorRes) with right perturbation; the paper writes the NEGATED
// residual ([Dt varpi_k - Log(T_k^-1 T_k+1) ; varpi_k - J_r^-1 varpi_k+1]), which has the
// same cost. Jacobians (right tangent of T, plain vectors for varpi):
//   d xi21 / d T1 = -J_l^-1(xi21),   d xi21 / d T2 = J_r^-1(xi21),
// and the derivative D = d(J_r^-1(xi) varpi2)/d xi at xi21 is computed EXACTLY (to rounding) by
// forward-mode automatic differentiation (ceres::Jet<double, 6>, fixed size, no allocation) of
// the closed-form product J_r^-1(xi) w written with cross products only (Barfoot's Q block),
// not with the first-order approximation -1/2 varpi2^curlyhat (which is off by O(|xi|)).
// Cost (gpeio bench-inertial): WnoaPriorFactor::Evaluate with Jacobians ~4 us CPU, 0.12x
// an autodiff version of the same residual. For many interpolation queries on one segment,
// build a WnoaSegment once (xi21, J^-1, D) and query it (~0.5 us per pose + Jacobians).
//
// Interpolation at tau in [t1, t2] (Qc cancels; s = (tau - t1)/Dt, tau' = tau - t1):
//   psi11 = 3s^2 - 2s^3, psi12 = tau'(s^2 - s), psi21 = 6(s - s^2)/Dt, psi22 = 3s^2 - 2s,
//   lambda11 = 1 - psi11, lambda12 = tau' - Dt psi11 - psi12, lambda21 = -psi21,
//   lambda22 = 1 - Dt psi21 - psi22;
//   xi_tau  = lambda12 varpi1 + psi11 xi21 + psi12 J_r^-1(xi21) varpi2,    T(tau) = T1 Exp(xi_tau)
//   dxi_tau = lambda22 varpi1 + psi21 xi21 + psi22 J_r^-1(xi21) varpi2,    varpi(tau) = J_r(xi_tau) dxi_tau
#pragma once

#include "gpeio/core/types.h"

namespace gpeio {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using Mat36 = Eigen::Matrix<double, 3, 6>;
using Mat12x6 = Eigen::Matrix<double, 12, 6>;

/// One WNOA knot: pose T_w_b and body twist [v_b; omega_b].
struct WnoaState {
  Timestamp t_ns = 0;
  SE3d T_w_b;
  Vec6 varpi_b = Vec6::Zero();
};

/// Q(Dt) of the WNOA prior (12x12, blocks of Qc). Throws if dt <= 0.
Mat12 wnoaCovariance(double dt, const Mat6& Qc);
/// Upper-triangular S with S^T S = Q(Dt)^-1. Throws if dt <= 0 or Qc is not positive definite.
Mat12 wnoaSqrtInformation(double dt, const Mat6& Qc);

/// Exact d(J_r^-1(xi) w)/d xi (6x6); optionally also the value J_r^-1(xi) w.
Mat6 dJrInvTimesVec(const Vec6& xi, const Vec6& w, Vec6* value = nullptr);
/// Exact d(J_r(xi) w)/d xi (6x6); optionally also the value J_r(xi) w.
Mat6 dJrTimesVec(const Vec6& xi, const Vec6& w, Vec6* value = nullptr);

/// Tangent Jacobians of the (unwhitened) prior residual.
struct WnoaPriorJacobians {
  Mat12x6 T1, w1, T2, w2;
};
/// Unwhitened prior residual e (see the header comment) with optional Jacobians.
Vec12 wnoaPriorResidual(const SE3d& T1, const Vec6& w1, const SE3d& T2, const Vec6& w2, double dt,
                        WnoaPriorJacobians* J = nullptr);

/// The scalar Lambda/Psi blocks for tau' = tau - t1 in [0, dt].
struct WnoaInterpCoeffs {
  double lambda11 = 1, lambda12 = 0, lambda21 = 0, lambda22 = 1;
  double psi11 = 0, psi12 = 0, psi21 = 0, psi22 = 0;
  static WnoaInterpCoeffs compute(double tau_from_t1, double dt);
};

/// Covariance of the local pose variable xi(tau) between two knots GIVEN both knots' states
/// (the WNOA posterior of the interpolation, Barfoot 2014 sec. 3.4):
///   P(tau) = [Q(tau') - Q(tau') Phi(t2, tau)^T Q(Dt)^-1 Phi(t2, tau) Q(tau')]_xi
///          = tau'^3 (Dt - tau')^3 / (3 Dt^3) Qc,
/// zero at the knots and Dt^3/192 Qc at mid-interval. The interpolated pose is the posterior
/// mean; this is how far the true pose may lie from it when the motion follows the prior
/// with this Qc. Throws if dt <= 0 or tau' is outside [0, dt].
Mat6 wnoaInterpolationCovariance(double tau_from_t1, double dt, const Mat6& Qc);

/// Jacobians of the interpolated pose T(tau) (its right tangent) with respect to the two
/// knots (right tangent of T1, T2; plain varpi1, varpi2).
struct WnoaPoseJacobians {
  Mat6 T1, w1, T2, w2;
};
/// Jacobians of the interpolated twist varpi(tau) with respect to the two knots.
struct WnoaTwistJacobians {
  Mat6 T1, w1, T2, w2;
};

/// Everything of an interpolation that depends on the two knots only (xi21, J_r^-1(xi21), D,
/// J_l^-1(xi21)); build it once per segment and query many times.
class WnoaSegment {
 public:
  WnoaSegment(const SE3d& T1, const Vec6& w1, const SE3d& T2, const Vec6& w2,
              bool with_jacobians = true);
  /// Pose and twist at the time encoded by `c`; every output may be nullptr (ask only for
  /// what you need: the twist Jacobians cost about as much as the pose ones). Jacobians
  /// require with_jacobians = true at construction (throws otherwise).
  void interpolate(const WnoaInterpCoeffs& c, SE3d* T_tau, Vec6* varpi_tau,
                   WnoaPoseJacobians* J_pose = nullptr,
                   WnoaTwistJacobians* J_twist = nullptr) const;
  const Vec6& xi21() const { return xi21_; }

 private:
  SE3d T1_;
  Vec6 w1_, xi21_, g2_;  ///< g2 = J_r^-1(xi21) varpi2
  Mat6 Jrinv21_, Jlinv21_, D_;
  bool with_jacobians_;
};

/// Interpolator for one segment [t1, t2] (nanoseconds).
class WnoaInterpolator {
 public:
  WnoaInterpolator(Timestamp t1_ns, Timestamp t2_ns);  ///< throws unless t2 > t1
  /// Throws if tau is outside [t1, t2].
  WnoaInterpCoeffs coefficients(Timestamp tau_ns) const;
  void interpolate(Timestamp tau_ns, const SE3d& T1, const Vec6& w1, const SE3d& T2,
                   const Vec6& w2, SE3d* T_tau, Vec6* varpi_tau,
                   WnoaPoseJacobians* J_pose = nullptr,
                   WnoaTwistJacobians* J_twist = nullptr) const;
  Timestamp t1() const { return t1_; }
  Timestamp t2() const { return t2_; }

 private:
  Timestamp t1_, t2_;
};

/// World velocity of the body origin from a WNOA state: v_w = R_w_b v_b, with the Jacobians
/// w.r.t. the right tangent of T_w_b ([0, -R hat(v_b)]) and w.r.t. varpi ([R, 0]).
Vec3 worldVelocityFromTwist(const SE3d& T_w_b, const Vec6& varpi_b, Mat36* J_T = nullptr,
                            Mat36* J_varpi = nullptr);

}  // namespace gpeio

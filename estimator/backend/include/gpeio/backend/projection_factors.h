// The two projection factors of the back-end (analytic Jacobians, ambient form via the
// SE3 manifold's MinusJacobian):
//   * CtProjectionFactor (CT-IMU): pose at the observation time by WNOA GP interpolation of
//     the two neighbouring knots; blocks T_a (7), varpi_a (6), T_b (7), varpi_b (6), l_w (3).
//   * PreintProjectionFactor (GP-IMU): pose at the observation time from the earlier knot and
//     the preintegrated increments at that time (GP preintegration, or discrete);
//     blocks T_a (7), v_a (3), bias_a (6), l_w (3):
//       R(t) = R_a dR_c,  p(t) = p_a + v_a Dt + g Dt^2/2 + R_a dp_c,
//     with dR_c, dp_c the first-order bias-corrected increments.
//     The pose at t inherits the uncertainty of the increments over [t_a, t] (gyro noise alone
//     moves the DAVIS-grade pose by ~0.6 deg = 2 px in 50 ms). The factor can therefore carry
//     a 2x2 whitening W (residual W r) with W^T W = (I + J Sigma J^T)^-1, J the whitened
//     projection Jacobian w.r.t. the pose at t and Sigma that pose's 6x6 covariance, evaluated
//     once when the factor is made (poseUncertaintyWhitening); W = I gives pixel noise only.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>

#include <ceres/sized_cost_function.h>

#include "gpeio/backend/projection.h"
#include "gpeio/inertial/preintegration.h"
#include "gpeio/inertial/wnoa.h"

namespace gpeio::backend {

/// The WnoaSegment (xi21, J_r^-1, D, J_l^-1) of one interval at the knot values last asked
/// for. Every CtProjectionFactor of an interval shares one cache, so an evaluation pass over
/// the window builds each segment once, not once per observation (building it was 14 % of a
/// CT-IMU run's CPU). Keyed on the 26 parameter values themselves (not pointers: Ceres also
/// evaluates at candidate points in its own buffers), so results are bit-identical to
/// building the segment every time. It holds the two segments last built. Thread-safe.
class WnoaSegmentCache {
 public:
  /// The segment of p[0] = T_a, p[1] = varpi_a, p[2] = T_b, p[3] = varpi_b.
  WnoaSegment get(double const* const* p, bool with_jacobians);

 private:
  struct Entry {
    std::array<double, 26> key{};
    bool with_jacobians = false;
    std::optional<WnoaSegment> segment;
  };
  std::mutex mutex_;
  std::array<Entry, 2> entries_;
  int oldest_ = 0;  // the entry the next miss replaces
};

class CtProjectionFactor final : public ceres::SizedCostFunction<2, 7, 6, 7, 6, 3> {
 public:
  /// `cache` (optional) is shared by the factors of one interval (see WnoaSegmentCache).
  /// `W` whitens the residual (W r, e.g. the observation's distortion whitening). The pose
  /// at the observation is the WNOA interpolation T(tau).
  CtProjectionFactor(const ProjectionModel& model, const WnoaInterpCoeffs& coeffs,
                     const Eigen::Vector2d& xn, std::shared_ptr<WnoaSegmentCache> cache = nullptr,
                     const Eigen::Matrix2d& W = Eigen::Matrix2d::Identity())
      : model_(model), c_(coeffs), xn_(xn), W_(W), cache_(std::move(cache)) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  ProjectionModel model_;
  WnoaInterpCoeffs c_;
  Eigen::Vector2d xn_;
  Eigen::Matrix2d W_;
  std::shared_ptr<WnoaSegmentCache> cache_;
};

/// The parts of preintPose that depend on the bias alone: the bias-corrected increments
/// dR_c = dR Exp(dR_dbg (b_g - b_g_lin)) (with dbg = dR_dbg (b_g - b_g_lin) and dR_c^T) and
/// dp_c, for `bias` = [b_a; b_g].
struct PreintBiasTerms {
  Vec6 bias = Vec6::Zero();  ///< the bias they were computed for
  Vec3 dbg = Vec3::Zero();   ///< dR_dbg (b_g - b_g_lin)
  SO3d dRc;                  ///< bias-corrected rotation increment
  Vec3 dpc = Vec3::Zero();   ///< bias-corrected position increment
  Mat3 dRcT = Mat3::Identity();  ///< dRc as a matrix, transposed
};
PreintBiasTerms preintBiasTerms(const PreintegratedImu& pim, const Vec6& bias_a);

/// preintPose from bias terms computed before (the same arithmetic as from the bias).
SE3d preintPose(const PreintegratedImu& pim, const PreintBiasTerms& bias_terms,
                const Vec3& gravity_w, const SE3d& T_a, const Vec3& v_a, Mat6* J_T,
                Eigen::Matrix<double, 6, 3>* J_v, Mat6* J_b);

/// Pose at the query time from a knot state and preintegrated increments, with the tangent
/// Jacobians of T(t) with respect to T_a (6x6), v_a (6x3) and bias [b_a; b_g] (6x6).
SE3d preintPose(const PreintegratedImu& pim, const Vec3& gravity_w, const SE3d& T_a,
                const Vec3& v_a, const Vec6& bias_a, Mat6* J_T = nullptr,
                Eigen::Matrix<double, 6, 3>* J_v = nullptr, Mat6* J_b = nullptr);

/// Right-perturbation covariance [rho; phi] of the pose at pim.t_ns relative to the knot, from
/// the increments' covariance [e_R; e_v; e_p] (rho = dR^T e_p, phi = e_R).
Mat6 preintPoseCovariance(const PreintegratedImu& pim);

/// W with W^T W = (I + J_T Sigma J_T^T)^-1 (J_T: whitened 2x6 projection Jacobian).
Eigen::Matrix2d poseUncertaintyWhitening(const Mat26& J_T, const Mat6& Sigma);

/// The whitening of an observation whose pose T_w_b is uncertain by Sigma (right tangent):
/// poseUncertaintyWhitening(W J_T, Sigma) W, J_T the projection Jacobian of l_w at T_w_b and
/// W the observation's own whitening (pixel noise -> I). W alone if l_w is behind the camera.
Eigen::Matrix2d observationWhitening(const ProjectionModel& model, const SE3d& T_w_b,
                                     const Vec3& l_w, const Eigen::Vector2d& xn,
                                     const Eigen::Matrix2d& W, const Mat6& Sigma);

class PreintProjectionFactor final : public ceres::SizedCostFunction<2, 7, 3, 6, 3> {
 public:
  PreintProjectionFactor(const ProjectionModel& model, const PreintegratedImu& pim,
                         const Vec3& gravity_w, const Eigen::Vector2d& xn,
                         const Eigen::Matrix2d& W = Eigen::Matrix2d::Identity())
      : model_(model), pim_(pim), g_(gravity_w), xn_(xn), W_(W) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  ProjectionModel model_;
  PreintegratedImu pim_;
  Vec3 g_;
  Eigen::Vector2d xn_;
  Eigen::Matrix2d W_;
  // The bias terms of the last bias evaluated at, reused while the bias is bit-identical:
  // the fixed-bias factor reads one bias through a whole solve, and Ceres evaluates an
  // accepted point twice (its cost, then its Jacobians). Results are bit-identical.
  mutable std::mutex bias_mutex_;
  mutable std::optional<PreintBiasTerms> bias_terms_;
};

/// PreintProjectionFactor with the knot's bias read, not optimised: blocks T_a (7), v_a (3),
/// l_w (3). The bias only corrects the increments over [t_a, t] (at most one grid interval),
/// where a bias error moves the pose by Dt * db_g and Dt^2/2 * db_a (0.05 s: 5e-4 rad per
/// 0.01 rad/s); the bias is estimated from the motion factors between knots, which vision
/// constrains through the knot poses. Dropping the visual factor's bias block shrinks the
/// state each landmark couples from 15 to 9 per knot (the Schur complement and the
/// marginalization prior cost about a third). `bias_a` points at the knot's [b_a; b_g]; it is
/// read at each evaluation, so inside one Ceres solve it holds the value from before the solve.
class PreintProjectionFactorFixedBias final : public ceres::SizedCostFunction<2, 7, 3, 3> {
 public:
  PreintProjectionFactorFixedBias(const ProjectionModel& model, const PreintegratedImu& pim,
                                  const Vec3& gravity_w, const Eigen::Vector2d& xn,
                                  const double* bias_a,
                                  const Eigen::Matrix2d& W = Eigen::Matrix2d::Identity())
      : inner_(model, pim, gravity_w, xn, W), bias_(bias_a) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  PreintProjectionFactor inner_;
  const double* bias_;
};

/// A projection factor whose track carries a pixel offset beta over its life in the window
/// (BackendConfig::obs_offset_share): residual W r + M beta, with W r the inner factor's
/// residual and M the whitening the inner factor applies on top of the observation's pixel
/// scale (its row-sum share and pose uncertainty), so beta is in pixel sigmas of the distorted
/// image, where the tracker errs. The inner factor's last block is the landmark (3); here it
/// is the landmark block [p_w (3); beta (2)], of which the inner factor reads the first 3.
class TrackOffsetFactor final : public ceres::CostFunction {
 public:
  /// Takes ownership of `inner`.
  TrackOffsetFactor(ceres::CostFunction* inner, const Eigen::Matrix2d& M);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  Eigen::Matrix2d M_;
};

/// The prior of a track's offset: beta / sqrt(share), beta ~ N(0, share I) in pixel sigmas, on
/// the landmark block [p_w (3); beta (2)].
class TrackOffsetPrior final : public ceres::SizedCostFunction<2, 5> {
 public:
  explicit TrackOffsetPrior(double share) : inv_sd_(1 / std::sqrt(share)) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double inv_sd_;
};

}  // namespace gpeio::backend

// World-anchored inverse-depth landmarks (BackendConfig::landmark_inverse_depth, opt-in).
//
// Parametrisation. A landmark's 3-vector block holds u = (a, b, rho) instead of its world point:
// the point in a fixed anchor camera frame (R_w_a, p_w_a: the camera of its first observation
// at the time it was triangulated, a constant, not a state) is (a, b, 1) / rho, so
//
//     p_w = p_w_a + R_w_a (a, b, 1) / rho.
//
// (a, b) is the anchor's normalised image point and rho the inverse depth. For a landmark with
// little parallax the projections are nearly linear in rho (Civera, Davison & Montiel 2008),
// so a prior linearised at an early, poorly known depth stays valid when the depth moves.
// The block is Euclidean: the solver's perturbation is u + delta.
#pragma once

#include <ceres/ceres.h>

#include <cstddef>
#include <memory>

#include "gpeio/core/types.h"

namespace gpeio::backend {

struct LandmarkAnchor {
  Vec3 p_w_a = Vec3::Zero();
  Mat3 R_w_a = Mat3::Identity();

  /// p_w of u (see above) and, if given, d p_w / d u.
  Vec3 point(const double* u, Mat3* dp_du = nullptr) const;
  /// u of a world point; false when it is not in front of the anchor (depth <= 0).
  bool parameters(const Vec3& p_w, double* u) const;
};

/// Wraps a cost function one of whose blocks is a landmark's world point: that block becomes
/// the landmark's inverse-depth parameters u, the inner cost is evaluated at p_w(u) and its
/// Jacobian is carried by d p_w / d u.
class InverseDepthCost final : public ceres::CostFunction {
 public:
  static constexpr std::size_t kMaxBlocks = 8;  ///< of the inner cost (projection factors: 3-5)
  static constexpr int kMaxResiduals = 4;       ///< of the inner cost (projection factors: 2)
  /// Throws std::invalid_argument for an inner cost beyond those sizes.
  InverseDepthCost(std::unique_ptr<ceres::CostFunction> inner, int landmark_block,
                   const LandmarkAnchor& anchor);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  int block_;
  LandmarkAnchor anchor_;
};

}  // namespace gpeio::backend

// First-estimate Jacobians (FEJ) for the blocks a marginalization prior touches.
//
// Why. The prior left by marginalization is linear, with its Jacobian fixed at the point x_fe
// where it was made. Its null space holds the gauge (yaw and position) only at x_fe. A factor
// that touches the same block but is linearised at the current estimate x has the gauge null
// space at x instead; where x_fe != x the sum of the two has information along the gauge, which
// it cannot have (the estimator becomes overconfident in yaw, and the gyro bias about the
// vertical loses its freedom to follow the data). FEJ (Huang, Mourikis & Roumeliotis 2009)
// evaluates every Jacobian with respect to such a block at x_fe, so every factor and the prior
// share one null space.
//
// Convention. A block with a first estimate is handled in the chart u = x ⊟ x_fe (the
// project's right perturbation: x = x_fe ⊞ u). Every factor gives d r / d u at u = 0, i.e. its
// Jacobian at x_fe, and the prior is a linear function of u (MarginalizationPrior::rebased).
// In the solver's own coordinates (x ⊞ delta) both carry the same factor du/d delta =
// Jr^-1(u), so the window's Gauss-Newton matrix is D^T H_u D with one null space. The residual
// itself is always evaluated at the current estimate x (as OKVIS and OpenVINS do), so the
// cost the solver minimises is the true one; only its linearisation is fixed.
//
// Which blocks. Only those whose gauge action depends on their value need it: the pose T_w_b
// (both twins) and the world-frame velocity v_w (GP-IMU). Biases and CT-IMU's body twist are
// invariant under the gauge and stay linearised at x (BackendConfig::fej = 1). fej = 2 fixes
// every block the prior touches, for comparison.
#pragma once

#include <ceres/ceres.h>

#include <memory>
#include <vector>

#include "gpeio/backend/marginalization.h"

namespace gpeio::backend {

/// Where the first estimate of one parameter block lives (owned elsewhere, e.g. by its Knot).
/// `value` is read only when `*is_set`; a null `is_set` means the block never has one.
struct FirstEstimateSlot {
  const double* value = nullptr;
  const bool* is_set = nullptr;
  BlockKind kind = BlockKind::Euclidean;
  int ambient_size = 0;
  bool active() const { return is_set && *is_set; }
};

/// Wraps a cost function: residuals at the current parameters, Jacobians with respect to every
/// block that has a first estimate at that estimate (the other blocks at their current
/// values), in the chart above. Without any first estimate set it is the inner cost exactly.
class FirstEstimateCost final : public ceres::CostFunction {
 public:
  FirstEstimateCost(std::unique_ptr<ceres::CostFunction> inner,
                    std::vector<FirstEstimateSlot> slots);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  std::vector<FirstEstimateSlot> slots_;
};

}  // namespace gpeio::backend

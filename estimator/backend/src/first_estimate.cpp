#include "gpeio/backend/first_estimate.h"

#include <stdexcept>

namespace gpeio::backend {

namespace {
using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}

FirstEstimateCost::FirstEstimateCost(std::unique_ptr<ceres::CostFunction> inner,
                                     std::vector<FirstEstimateSlot> slots)
    : inner_(std::move(inner)), slots_(std::move(slots)) {
  if (!inner_) throw std::invalid_argument("FirstEstimateCost: no inner cost function");
  const auto& sizes = inner_->parameter_block_sizes();
  if (slots_.size() != sizes.size())
    throw std::invalid_argument("FirstEstimateCost: one slot per parameter block is needed");
  for (size_t i = 0; i < sizes.size(); ++i)
    if (slots_[i].is_set && slots_[i].ambient_size != sizes[i])
      throw std::invalid_argument("FirstEstimateCost: a slot's size differs from its block's");
  *mutable_parameter_block_sizes() = sizes;
  set_num_residuals(inner_->num_residuals());
}

bool FirstEstimateCost::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  bool any = false;
  for (const FirstEstimateSlot& s : slots_) any = any || s.active();
  if (!jacobians || !any) return inner_->Evaluate(parameters, residuals, jacobians);

  // The residual at the current estimate.
  if (!inner_->Evaluate(parameters, residuals, nullptr)) return false;
  // The Jacobians at the first estimates (other blocks at their current values). A manifold
  // block's ambient Jacobian at x_fe goes to a scratch buffer: its tangent form at x_fe is
  // carried into the solver's tangent at x below.
  const int m = num_residuals();
  const size_t n = slots_.size();
  std::vector<const double*> at(parameters, parameters + n);
  std::vector<double*> jac(n, nullptr);
  std::vector<RowMatX> scratch(n);
  for (size_t i = 0; i < n; ++i) {
    const bool fe = slots_[i].active();
    if (fe) at[i] = slots_[i].value;
    if (!jacobians[i]) continue;
    if (fe && slots_[i].kind != BlockKind::Euclidean) {
      scratch[i].resize(m, slots_[i].ambient_size);
      jac[i] = scratch[i].data();
    } else {
      jac[i] = jacobians[i];
    }
  }
  Eigen::VectorXd r_fe(m);  // the residual at the first estimates: not used, Ceres needs room
  if (!inner_->Evaluate(at.data(), r_fe.data(), jac.data())) return false;
  for (size_t i = 0; i < n; ++i) {
    if (!jacobians[i] || !slots_[i].active() || slots_[i].kind == BlockKind::Euclidean) continue;
    const FirstEstimateSlot& s = slots_[i];
    const BlockSpec spec{const_cast<double*>(s.value), s.ambient_size, s.kind};
    // d r / d u at u = 0 (tangent at x_fe), times du/d delta at x, u = x ⊟ x_fe.
    const Eigen::MatrixXd J_u = scratch[i] * blockPlusJacobian(spec, s.value);
    Eigen::VectorXd u(spec.tangentSize());
    Eigen::MatrixXd du_ddelta;
    blockMinus(spec, parameters[i], s.value, u.data(), &du_ddelta);
    Eigen::Map<RowMatX> out(jacobians[i], m, s.ambient_size);
    out = (J_u * du_ddelta) * blockMinusJacobian(spec, parameters[i]);
  }
  return true;
}

}  // namespace gpeio::backend

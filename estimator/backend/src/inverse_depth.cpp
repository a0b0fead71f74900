#include "gpeio/backend/inverse_depth.h"

#include <array>
#include <stdexcept>

namespace gpeio::backend {

Vec3 LandmarkAnchor::point(const double* u, Mat3* dp_du) const {
  const double rho = u[2];
  const Vec3 m(u[0], u[1], 1.0);
  if (dp_du) {
    dp_du->col(0) = R_w_a.col(0) / rho;
    dp_du->col(1) = R_w_a.col(1) / rho;
    dp_du->col(2) = -R_w_a * m / (rho * rho);
  }
  return p_w_a + R_w_a * m / rho;
}

bool LandmarkAnchor::parameters(const Vec3& p_w, double* u) const {
  const Vec3 p_a = R_w_a.transpose() * (p_w - p_w_a);
  if (!(p_a.z() > 0)) return false;
  u[0] = p_a.x() / p_a.z();
  u[1] = p_a.y() / p_a.z();
  u[2] = 1.0 / p_a.z();
  return true;
}

InverseDepthCost::InverseDepthCost(std::unique_ptr<ceres::CostFunction> inner, int landmark_block,
                                   const LandmarkAnchor& anchor)
    : inner_(std::move(inner)), block_(landmark_block), anchor_(anchor) {
  *mutable_parameter_block_sizes() = inner_->parameter_block_sizes();
  set_num_residuals(inner_->num_residuals());
  if (parameter_block_sizes().size() > kMaxBlocks || num_residuals() > kMaxResiduals ||
      landmark_block < 0 || landmark_block >= static_cast<int>(parameter_block_sizes().size()))
    throw std::invalid_argument("InverseDepthCost: unsupported inner cost shape");
}

bool InverseDepthCost::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  const auto& sizes = inner_->parameter_block_sizes();
  const int nr = num_residuals();
  if (!(parameters[block_][2] != 0.0)) return false;  // a point at infinity has no p_w
  Mat3 dp_du;
  const Vec3 p_w = anchor_.point(parameters[block_], jacobians && jacobians[block_] ? &dp_du : nullptr);
  // Fixed-size scratch (no allocation per evaluation): the inner Jacobian of the landmark
  // block goes to J_p, then through d p_w / d u.
  std::array<const double*, kMaxBlocks> params;
  std::copy(parameters, parameters + sizes.size(), params.begin());
  params[block_] = p_w.data();
  std::array<double, 3 * kMaxResiduals> J_p;
  std::array<double*, kMaxBlocks> jac;
  if (jacobians) {
    std::copy(jacobians, jacobians + sizes.size(), jac.begin());
    if (jacobians[block_]) jac[block_] = J_p.data();
  }
  if (!inner_->Evaluate(params.data(), residuals, jacobians ? jac.data() : nullptr)) return false;
  if (jacobians && jacobians[block_]) {
    using RowMat = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
    Eigen::Map<RowMat>(jacobians[block_], nr, 3) = Eigen::Map<const RowMat>(J_p.data(), nr, 3) * dp_du;
  }
  return true;
}

}  // namespace gpeio::backend

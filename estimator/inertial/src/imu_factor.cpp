#include "gpeio/inertial/imu_factor.h"

#include <Eigen/Cholesky>
#include <stdexcept>
#include <string>

#include "ambient_jacobian.h"
#include "gpeio/inertial/wnoa.h"

namespace gpeio {

ImuResidual::ImuResidual(const PreintegratedImu& pim, const ImuNoise& noise,
                         const Vec3& gravity_w)
    : pim_(pim), g_(gravity_w) {
  if (!(pim.dt > 0)) {
    throw std::runtime_error("ImuResidual: preintegration interval must be > 0 (got " +
                             std::to_string(pim.dt) + " s, t_i " + std::to_string(pim.t_i_ns) +
                             " ns)");
  }
  const Eigen::LLT<Mat9> llt(pim.cov);
  if (llt.info() != Eigen::Success || !pim.cov.allFinite()) {
    throw std::runtime_error("ImuResidual: preintegration covariance not positive definite (t_i " +
                             std::to_string(pim.t_i_ns) + " ns)");
  }
  sqrt_info9_ = llt.matrixL().solve(Mat9::Identity());
  const double sa = noise.accel_random_walk * std::sqrt(pim.dt);
  const double sg = noise.gyro_random_walk * std::sqrt(pim.dt);
  if (!(sa > 0) || !(sg > 0)) {
    throw std::runtime_error("ImuResidual: bias random-walk densities must be > 0 (accel " +
                             std::to_string(noise.accel_random_walk) + ", gyro " +
                             std::to_string(noise.gyro_random_walk) + ")");
  }
  bias_weight_ << Vec3::Constant(1.0 / sa), Vec3::Constant(1.0 / sg);
}

Mat15 ImuResidual::covariance() const {
  Mat15 C = Mat15::Zero();
  C.topLeftCorner<9, 9>() = pim_.cov;
  for (int k = 0; k < 6; ++k) C(9 + k, 9 + k) = 1.0 / (bias_weight_[k] * bias_weight_[k]);
  return C;
}

Mat15 ImuResidual::sqrtInformation() const {
  Mat15 S = Mat15::Zero();
  S.topLeftCorner<9, 9>() = sqrt_info9_;
  S.bottomRightCorner<6, 6>() = bias_weight_.asDiagonal();
  return S;
}

void ImuResidual::unwhitened(const SE3d& T_i, const Vec3& v_i, const Vec6& bias_i,
                             const SE3d& T_j, const Vec3& v_j, const Vec6& bias_j, Vec15* r,
                             Jacobians* J) const {
  const double dt = pim_.dt;
  const Vec3 d_a = bias_i.head<3>() - pim_.b_a_lin;
  const Vec3 d_g = bias_i.tail<3>() - pim_.b_g_lin;
  const Vec3 phi_b = pim_.dR_dbg() * d_g;
  const SO3d dR_c = pim_.dR * SO3d::exp(phi_b);
  const SO3d& R_i = T_i.so3();
  const SO3d& R_j = T_j.so3();
  const SO3d E = dR_c.inverse() * R_i.inverse() * R_j;
  const Vec3 r_R = E.log();
  const Mat3 Ri_t = R_i.matrix().transpose();
  const Vec3 dv_w = v_j - v_i - g_ * dt;
  const Vec3 dp_w = T_j.translation() - T_i.translation() - v_i * dt - 0.5 * g_ * dt * dt;
  const Vec3 dv_b = Ri_t * dv_w;
  const Vec3 dp_b = Ri_t * dp_w;
  const Vec3 dv_c = pim_.dv + pim_.dv_dba() * d_a + pim_.dv_dbg() * d_g;
  const Vec3 dp_c = pim_.dp + pim_.dp_dba() * d_a + pim_.dp_dbg() * d_g;
  r->segment<3>(0) = r_R;
  r->segment<3>(3) = dv_b - dv_c;
  r->segment<3>(6) = dp_b - dp_c;
  r->segment<3>(9) = bias_j.head<3>() - bias_i.head<3>();
  r->segment<3>(12) = bias_j.tail<3>() - bias_i.tail<3>();
  if (J == nullptr) return;

  const Mat3 Jrinv = SO3d::rightJacobianInverse(r_R);
  const Mat3 Rij = Ri_t * R_j.matrix();  // R_i^T R_j
  const Mat3 I = Mat3::Identity();
  J->T_i.setZero();
  J->T_i.block<3, 3>(0, 3) = -Jrinv * Rij.transpose();
  J->T_i.block<3, 3>(3, 3) = hat<double>(dv_b);
  J->T_i.block<3, 3>(6, 0) = -I;
  J->T_i.block<3, 3>(6, 3) = hat<double>(dp_b);

  J->v_i.setZero();
  J->v_i.block<3, 3>(3, 0) = -Ri_t;
  J->v_i.block<3, 3>(6, 0) = -dt * Ri_t;

  J->b_i.setZero();
  J->b_i.block<3, 3>(0, 3) =
      -Jrinv * E.matrix().transpose() * SO3d::rightJacobian(phi_b) * pim_.dR_dbg();
  J->b_i.block<6, 6>(3, 0) = -pim_.bias_jacobian.bottomRows<6>();
  J->b_i.block<6, 6>(9, 0) = -Eigen::Matrix<double, 6, 6>::Identity();

  J->T_j.setZero();
  J->T_j.block<3, 3>(0, 3) = Jrinv;
  J->T_j.block<3, 3>(6, 0) = Rij;

  J->v_j.setZero();
  J->v_j.block<3, 3>(3, 0) = Ri_t;

  J->b_j.setZero();
  J->b_j.block<6, 6>(9, 0) = Eigen::Matrix<double, 6, 6>::Identity();
}

namespace {
template <int C>
void whiten(const Mat9& L, const Vec6& w, Eigen::Matrix<double, 15, C>* M) {
  M->template topRows<9>() = (L * M->template topRows<9>()).eval();
  M->template bottomRows<6>() = w.asDiagonal() * M->template bottomRows<6>();
}
}  // namespace

void ImuResidual::evaluate(const SE3d& T_i, const Vec3& v_i, const Vec6& bias_i, const SE3d& T_j,
                           const Vec3& v_j, const Vec6& bias_j, Vec15* residual,
                           Jacobians* J) const {
  unwhitened(T_i, v_i, bias_i, T_j, v_j, bias_j, residual, J);
  whiten<1>(sqrt_info9_, bias_weight_, residual);
  if (J == nullptr) return;
  whiten<6>(sqrt_info9_, bias_weight_, &J->T_i);
  whiten<3>(sqrt_info9_, bias_weight_, &J->v_i);
  whiten<6>(sqrt_info9_, bias_weight_, &J->b_i);
  whiten<6>(sqrt_info9_, bias_weight_, &J->T_j);
  whiten<3>(sqrt_info9_, bias_weight_, &J->v_j);
  whiten<6>(sqrt_info9_, bias_weight_, &J->b_j);
}

Vec15 ImuResidual::rawResidual(const SE3d& T_i, const Vec3& v_i, const Vec6& bias_i,
                               const SE3d& T_j, const Vec3& v_j, const Vec6& bias_j) const {
  Vec15 r;
  unwhitened(T_i, v_i, bias_i, T_j, v_j, bias_j, &r, nullptr);
  return r;
}

namespace {
/// Writes the whitened residual to `residuals`; fills *J when it is given.
void evaluateInto(const ImuResidual& res, const SE3d& T_i, const Vec3& v_i, const Vec6& b_i,
                  const SE3d& T_j, const Vec3& v_j, const Vec6& b_j, double* residuals,
                  ImuResidual::Jacobians* J) {
  Vec15 r;
  res.evaluate(T_i, v_i, b_i, T_j, v_j, b_j, &r, J);
  Eigen::Map<Vec15> r_out(residuals);
  r_out = r;
}
}  // namespace

bool ImuFactor::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  const SE3d T_i = se3FromParams(p[0]);
  const SE3d T_j = se3FromParams(p[3]);
  const Eigen::Map<const Vec3> v_i(p[1]), v_j(p[4]);
  const Eigen::Map<const Vec6> b_i(p[2]), b_j(p[5]);
  ImuResidual::Jacobians J;
  evaluateInto(res_, T_i, v_i, b_i, T_j, v_j, b_j, residuals, jacobians ? &J : nullptr);
  if (jacobians == nullptr) return true;
  if (jacobians[0]) detail::se3TangentToAmbient<15>(J.T_i, p[0], jacobians[0]);
  if (jacobians[1]) detail::copyToRowMajor<15, 3>(J.v_i, jacobians[1]);
  if (jacobians[2]) detail::copyToRowMajor<15, 6>(J.b_i, jacobians[2]);
  if (jacobians[3]) detail::se3TangentToAmbient<15>(J.T_j, p[3], jacobians[3]);
  if (jacobians[4]) detail::copyToRowMajor<15, 3>(J.v_j, jacobians[4]);
  if (jacobians[5]) detail::copyToRowMajor<15, 6>(J.b_j, jacobians[5]);
  return true;
}

bool ImuTwistFactor::Evaluate(double const* const* p, double* residuals,
                              double** jacobians) const {
  const SE3d T_i = se3FromParams(p[0]);
  const SE3d T_j = se3FromParams(p[3]);
  const Eigen::Map<const Vec6> w_i(p[1]), w_j(p[4]);
  const Eigen::Map<const Vec6> b_i(p[2]), b_j(p[5]);
  Mat36 dv_dT_i, dv_dw_i, dv_dT_j, dv_dw_j;
  const bool want = jacobians != nullptr;
  const Vec3 v_i = worldVelocityFromTwist(T_i, w_i, want ? &dv_dT_i : nullptr,
                                          want ? &dv_dw_i : nullptr);
  const Vec3 v_j = worldVelocityFromTwist(T_j, w_j, want ? &dv_dT_j : nullptr,
                                          want ? &dv_dw_j : nullptr);
  ImuResidual::Jacobians J;
  evaluateInto(res_, T_i, v_i, b_i, T_j, v_j, b_j, residuals, want ? &J : nullptr);
  if (!want) return true;
  // Blocks k..k+2 = T, varpi, bias of one knot; v_w depends on T and varpi (chain rule).
  const auto writeKnot = [&](int k, const Eigen::Matrix<double, 15, 6>& J_T,
                             const Eigen::Matrix<double, 15, 3>& J_v, const Mat36& dv_dT,
                             const Mat36& dv_dw, const Eigen::Matrix<double, 15, 6>& J_b) {
    if (jacobians[k]) {
      const Eigen::Matrix<double, 15, 6> JT = J_T + J_v * dv_dT;
      detail::se3TangentToAmbient<15>(JT, p[k], jacobians[k]);
    }
    if (jacobians[k + 1]) {
      const Eigen::Matrix<double, 15, 6> Jw = J_v * dv_dw;
      detail::copyToRowMajor<15, 6>(Jw, jacobians[k + 1]);
    }
    if (jacobians[k + 2]) detail::copyToRowMajor<15, 6>(J_b, jacobians[k + 2]);
  };
  writeKnot(0, J.T_i, J.v_i, dv_dT_i, dv_dw_i, J.b_i);
  writeKnot(3, J.T_j, J.v_j, dv_dT_j, dv_dw_j, J.b_j);
  return true;
}

}  // namespace gpeio

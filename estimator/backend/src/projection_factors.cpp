#include "gpeio/backend/projection_factors.h"

#include <cstring>

#include "gpeio/core/manifolds.h"

namespace gpeio::backend {

namespace {
using RowMat23 = Eigen::Matrix<double, 2, 3, Eigen::RowMajor>;
using RowMat26 = Eigen::Matrix<double, 2, 6, Eigen::RowMajor>;
using RowMat27 = Eigen::Matrix<double, 2, 7, Eigen::RowMajor>;

/// Copies a fixed-size matrix into a Ceres row-major Jacobian buffer.
template <typename RowMat, typename M>
void put(double* out, const M& m) {
  Eigen::Map<RowMat> J(out);
  J = m;
}

void writeSe3(const Mat26& J_tan, const double* x, double* out) {
  Eigen::Map<RowMat27> J(out);
  J = J_tan * se3MinusJacobian(x);
}

WnoaSegment makeSegment(double const* const* p, bool with_jacobians) {
  return WnoaSegment(se3FromParams(p[0]), Eigen::Map<const Vec6>(p[1]), se3FromParams(p[2]),
                     Eigen::Map<const Vec6>(p[3]), with_jacobians);
}

/// Writes W r of l_w seen at T_obs to residuals[0..1] and, if J_T is given, whitens the
/// Jacobians to W J_T, W J_l; false if l_w is behind the camera (residuals untouched).
bool whitenedProjection(const ProjectionModel& model, const SE3d& T_obs, const Vec3& l_w,
                        const Eigen::Vector2d& xn, const Eigen::Matrix2d& W, double* residuals,
                        Mat26* J_T, Mat23* J_l) {
  Eigen::Vector2d r;
  if (!projectLandmark(model, T_obs, l_w, xn, &r, J_T, J_l)) return false;
  r = W * r;
  residuals[0] = r[0];
  residuals[1] = r[1];
  if (!J_T) return true;
  *J_T = W * *J_T;
  *J_l = W * *J_l;
  return true;
}
}  // namespace

WnoaSegment WnoaSegmentCache::get(double const* const* p, bool with_jacobians) {
  std::array<double, 26> key;
  std::copy(p[0], p[0] + 7, key.begin());
  std::copy(p[1], p[1] + 6, key.begin() + 7);
  std::copy(p[2], p[2] + 7, key.begin() + 13);
  std::copy(p[3], p[3] + 6, key.begin() + 20);
  std::lock_guard<std::mutex> lock(mutex_);
  for (int i = 0; i < 2; ++i) {
    const Entry& e = entries_[i];
    if (e.segment && e.key == key && e.with_jacobians == with_jacobians) {
      oldest_ = 1 - i;
      return *e.segment;
    }
  }
  Entry& e = entries_[oldest_];
  e.segment.emplace(makeSegment(p, with_jacobians));
  e.key = key;
  e.with_jacobians = with_jacobians;
  oldest_ = 1 - oldest_;
  return *e.segment;
}

bool CtProjectionFactor::Evaluate(double const* const* p, double* residuals,
                                  double** jacobians) const {
  const Vec3 l(p[4][0], p[4][1], p[4][2]);
  const bool want = jacobians != nullptr;
  const WnoaSegment seg = cache_ ? cache_->get(p, want) : makeSegment(p, want);
  SE3d T_tau;
  WnoaPoseJacobians Ji;
  seg.interpolate(c_, &T_tau, nullptr, want ? &Ji : nullptr);
  Mat26 J_T;
  Mat23 J_l;
  if (!whitenedProjection(model_, T_tau, l, xn_, W_, residuals, want ? &J_T : nullptr,
                          want ? &J_l : nullptr))
    return false;
  if (!want) return true;
  if (jacobians[0]) writeSe3(J_T * Ji.T1, p[0], jacobians[0]);
  if (jacobians[1]) put<RowMat26>(jacobians[1], J_T * Ji.w1);
  if (jacobians[2]) writeSe3(J_T * Ji.T2, p[2], jacobians[2]);
  if (jacobians[3]) put<RowMat26>(jacobians[3], J_T * Ji.w2);
  if (jacobians[4]) put<RowMat23>(jacobians[4], J_l);
  return true;
}

PreintBiasTerms preintBiasTerms(const PreintegratedImu& pim, const Vec6& bias_a) {
  const Vec3 b_a = bias_a.head<3>(), b_g = bias_a.tail<3>();
  PreintBiasTerms t;
  t.bias = bias_a;
  t.dbg = pim.dR_dbg() * (b_g - pim.b_g_lin);
  t.dRc = pim.dR * SO3d::exp(t.dbg);
  t.dpc = pim.correctedPosition(b_a, b_g);
  t.dRcT = t.dRc.matrix().transpose();
  return t;
}

SE3d preintPose(const PreintegratedImu& pim, const PreintBiasTerms& bt, const Vec3& g,
                const SE3d& T_a, const Vec3& v_a, Mat6* J_T, Eigen::Matrix<double, 6, 3>* J_v,
                Mat6* J_b) {
  const SO3d& dRc = bt.dRc;
  const Vec3& dpc = bt.dpc;
  const double dt = pim.dt;
  const SO3d R_t = T_a.so3() * dRc;
  const Vec3 p_t = T_a.translation() + v_a * dt + 0.5 * dt * dt * g + T_a.so3() * dpc;
  const Mat3& dRcT = bt.dRcT;
  if (J_T) {
    J_T->setZero();
    J_T->topLeftCorner<3, 3>() = dRcT;
    J_T->topRightCorner<3, 3>() = -dRcT * hat<double>(dpc);
    J_T->bottomRightCorner<3, 3>() = dRcT;
  }
  if (J_v) {
    J_v->setZero();
    J_v->topRows<3>() = R_t.matrix().transpose() * dt;
  }
  if (J_b) {
    J_b->setZero();
    J_b->topLeftCorner<3, 3>() = dRcT * pim.dp_dba();
    J_b->topRightCorner<3, 3>() = dRcT * pim.dp_dbg();
    J_b->bottomRightCorner<3, 3>() = SO3d::rightJacobian(bt.dbg) * pim.dR_dbg();
  }
  return SE3d(R_t, p_t);
}

SE3d preintPose(const PreintegratedImu& pim, const Vec3& g, const SE3d& T_a, const Vec3& v_a,
                const Vec6& bias_a, Mat6* J_T, Eigen::Matrix<double, 6, 3>* J_v, Mat6* J_b) {
  return preintPose(pim, preintBiasTerms(pim, bias_a), g, T_a, v_a, J_T, J_v, J_b);
}

Mat6 preintPoseCovariance(const PreintegratedImu& pim) {
  const Mat3 RT = pim.dR.matrix().transpose();
  Mat6 S;
  S.topLeftCorner<3, 3>() = RT * pim.cov.block<3, 3>(6, 6) * RT.transpose();
  S.topRightCorner<3, 3>() = RT * pim.cov.block<3, 3>(6, 0);
  S.bottomLeftCorner<3, 3>() = S.topRightCorner<3, 3>().transpose();
  S.bottomRightCorner<3, 3>() = pim.cov.block<3, 3>(0, 0);
  return S;
}

Eigen::Matrix2d poseUncertaintyWhitening(const Mat26& J_T, const Mat6& Sigma) {
  const Eigen::Matrix2d M = Eigen::Matrix2d::Identity() + J_T * Sigma * J_T.transpose();
  const Eigen::LLT<Eigen::Matrix2d> llt(M);
  if (llt.info() != Eigen::Success) return Eigen::Matrix2d::Identity();
  // M = L L^T, W = L^-1: W^T W = L^-T L^-1 = M^-1.
  return llt.matrixL().solve(Eigen::Matrix2d::Identity());
}

Eigen::Matrix2d observationWhitening(const ProjectionModel& model, const SE3d& T_w_b,
                                     const Vec3& l_w, const Eigen::Vector2d& xn,
                                     const Eigen::Matrix2d& W, const Mat6& Sigma) {
  Eigen::Vector2d r;
  Mat26 J_T;
  Mat23 J_l;
  if (!projectLandmark(model, T_w_b, l_w, xn, &r, &J_T, &J_l)) return W;
  return poseUncertaintyWhitening(W * J_T, Sigma) * W;
}

bool PreintProjectionFactor::Evaluate(double const* const* p, double* residuals,
                                      double** jacobians) const {
  const SE3d T_a = se3FromParams(p[0]);
  const Vec3 v_a(p[1][0], p[1][1], p[1][2]);
  const Vec6 b = Eigen::Map<const Vec6>(p[2]);
  const Vec3 l(p[3][0], p[3][1], p[3][2]);
  const bool want = jacobians != nullptr;
  Mat6 JT, Jb;
  Eigen::Matrix<double, 6, 3> Jv;
  PreintBiasTerms bt;
  {
    // The bias-corrected increments of the last bias seen, bit for bit (see the header).
    std::lock_guard<std::mutex> lock(bias_mutex_);
    if (!bias_terms_ || std::memcmp(bias_terms_->bias.data(), b.data(), sizeof(double) * 6) != 0)
      bias_terms_ = preintBiasTerms(pim_, b);
    bt = *bias_terms_;
  }
  // Only the Jacobians asked for (a fixed bias block, or the fixed-bias factor, asks none).
  const SE3d T_t = preintPose(pim_, bt, g_, T_a, v_a, want && jacobians[0] ? &JT : nullptr,
                              want && jacobians[1] ? &Jv : nullptr,
                              want && jacobians[2] ? &Jb : nullptr);
  Mat26 J_T;
  Mat23 J_l;
  if (!whitenedProjection(model_, T_t, l, xn_, W_, residuals, want ? &J_T : nullptr,
                          want ? &J_l : nullptr))
    return false;
  if (!want) return true;
  if (jacobians[0]) writeSe3(J_T * JT, p[0], jacobians[0]);
  if (jacobians[1]) put<RowMat23>(jacobians[1], J_T * Jv);
  if (jacobians[2]) put<RowMat26>(jacobians[2], J_T * Jb);
  if (jacobians[3]) put<RowMat23>(jacobians[3], J_l);
  return true;
}

bool PreintProjectionFactorFixedBias::Evaluate(double const* const* p, double* residuals,
                                               double** jacobians) const {
  const double* params[4] = {p[0], p[1], bias_, p[2]};
  if (!jacobians) return inner_.Evaluate(params, residuals, nullptr);
  double* jac[4] = {jacobians[0], jacobians[1], nullptr, jacobians[2]};
  return inner_.Evaluate(params, residuals, jac);
}

TrackOffsetFactor::TrackOffsetFactor(ceres::CostFunction* inner, const Eigen::Matrix2d& M)
    : inner_(inner), M_(M) {
  set_num_residuals(2);
  std::vector<int32_t> sizes = inner_->parameter_block_sizes();
  sizes.back() = 5;
  *mutable_parameter_block_sizes() = sizes;
}

bool TrackOffsetFactor::Evaluate(double const* const* p, double* residuals,
                                 double** jacobians) const {
  const int last = static_cast<int>(parameter_block_sizes().size()) - 1;
  double J_l[6];
  double* inner_jac[8];
  if (jacobians) {
    for (int i = 0; i < last; ++i) inner_jac[i] = jacobians[i];
    inner_jac[last] = jacobians[last] ? J_l : nullptr;
  }
  if (!inner_->Evaluate(p, residuals, jacobians ? inner_jac : nullptr)) return false;
  const Eigen::Map<const Eigen::Vector2d> beta(p[last] + 3);
  Eigen::Map<Eigen::Vector2d>(residuals) += M_ * beta;
  if (jacobians && jacobians[last]) {
    Eigen::Map<Eigen::Matrix<double, 2, 5, Eigen::RowMajor>> J(jacobians[last]);
    J.leftCols<3>() = Eigen::Map<const RowMat23>(J_l);
    J.rightCols<2>() = M_;
  }
  return true;
}

bool TrackOffsetPrior::Evaluate(double const* const* p, double* residuals,
                                double** jacobians) const {
  residuals[0] = inv_sd_ * p[0][3];
  residuals[1] = inv_sd_ * p[0][4];
  if (jacobians && jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 2, 5, Eigen::RowMajor>> J(jacobians[0]);
    J.setZero();
    J(0, 3) = J(1, 4) = inv_sd_;
  }
  return true;
}

}  // namespace gpeio::backend


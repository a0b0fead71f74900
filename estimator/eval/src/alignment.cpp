#include "gpeio/eval/alignment.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gpeio::eval {

AlignMethod parseAlignMethod(const std::string& name) {
  if (name == "none") return AlignMethod::None;
  if (name == "se3") return AlignMethod::SE3;
  if (name == "sim3") return AlignMethod::Sim3;
  if (name == "posyaw") return AlignMethod::PosYaw;
  if (name == "se3-first") return AlignMethod::SE3FirstPose;
  if (name == "posyaw-first") return AlignMethod::PosYawFirstPose;
  throw std::runtime_error("unknown alignment '" + name +
                           "' (none|se3|sim3|posyaw|se3-first|posyaw-first)");
}

const char* toString(AlignMethod m) {
  switch (m) {
    case AlignMethod::None: return "none";
    case AlignMethod::SE3: return "se3";
    case AlignMethod::Sim3: return "sim3";
    case AlignMethod::PosYaw: return "posyaw";
    case AlignMethod::SE3FirstPose: return "se3-first";
    case AlignMethod::PosYawFirstPose: return "posyaw-first";
  }
  return "?";
}

Vec3 AlignmentResult::applyToPoint(const Vec3& p_est) const {
  return scale * (T_gt_est.so3() * p_est) + T_gt_est.translation();
}

SE3d AlignmentResult::applyToPose(const SE3d& T) const {
  return SE3d(T_gt_est.so3() * T.so3(), applyToPoint(T.translation()));
}

SE3d AlignmentResult::gtToEstimateFrame(const SE3d& T) const {
  const SO3<double> Rt = T_gt_est.so3().inverse();
  return SE3d(Rt * T.so3(), (Rt * (T.translation() - T_gt_est.translation())) / scale);
}

Mat3 rotZ(double yaw) {
  return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
}

double bestYaw(const Mat3& M) { return std::atan2(M(1, 0) - M(0, 1), M(0, 0) + M(1, 1)); }

namespace {

/// Closest rotation to M in the Frobenius sense (maximises trace(R^T M)).
Mat3 projectToSO3(const Mat3& M) {
  Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 S = Mat3::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;
  return svd.matrixU() * S * svd.matrixV().transpose();
}

/// The rotation the first n orientations give: the chordal mean of R_gt,k R_est,k^T,
/// projected to SO(3), or to its best yaw.
Mat3 orientationRotation(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est,
                         std::size_t n, bool yaw_only) {
  Mat3 M = Mat3::Zero();
  for (std::size_t k = 0; k < n; ++k)
    M += gt[k].T_w_b.rotationMatrix() * est[k].T_w_b.rotationMatrix().transpose();
  return yaw_only ? rotZ(bestYaw(M)) : projectToSO3(M);
}

}  // namespace

Similarity umeyama(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, bool with_scale,
                   bool yaw_only) {
  if (src.empty() || src.size() != dst.size())
    throw std::invalid_argument("umeyama: empty or mismatched point sets");
  const double n = static_cast<double>(src.size());
  Vec3 mx = Vec3::Zero(), my = Vec3::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) mx += src[i], my += dst[i];
  mx /= n;
  my /= n;
  Mat3 C = Mat3::Zero();  // (1/n) sum (y - my)(x - mx)^T
  double var_x = 0.0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    const Vec3 xc = src[i] - mx, yc = dst[i] - my;
    C += yc * xc.transpose();
    var_x += xc.squaredNorm();
  }
  C /= n;
  var_x /= n;
  Similarity out;
  if (yaw_only) {
    out.R = rotZ(bestYaw(C));
  } else {
    Eigen::JacobiSVD<Mat3> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 S = Mat3::Identity();
    if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;
    out.R = svd.matrixU() * S * svd.matrixV().transpose();
    if (with_scale && var_x > 0) out.s = (svd.singularValues().asDiagonal() * S).trace() / var_x;
  }
  out.t = my - out.s * out.R * mx;
  return out;
}

AlignmentResult alignTrajectory(const std::vector<StampedPose>& gt,
                                const std::vector<StampedPose>& est, const AlignmentConfig& cfg) {
  if (gt.empty() || gt.size() != est.size())
    throw std::invalid_argument("alignTrajectory: empty or mismatched matched-pose lists");
  AlignmentResult r;
  r.requested = cfg.method;
  // Window.
  const Timestamp t0 = gt.front().t_ns;
  std::size_t n = gt.size();
  if (cfg.window_ns > 0) {
    n = 0;
    while (n < gt.size() && gt[n].t_ns - t0 <= cfg.window_ns) ++n;
  }
  r.t_begin_ns = t0;
  r.t_end_ns = gt[n - 1].t_ns;
  // Conditioning of the window's ground-truth positions.
  Vec3 mean = Vec3::Zero();
  for (std::size_t k = 0; k < n; ++k) mean += gt[k].T_w_b.translation();
  mean /= static_cast<double>(n);
  Mat3 cov = Mat3::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 d = gt[k].T_w_b.translation() - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(n);
  Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
  const Vec3 ev = es.eigenvalues().cwiseMax(0.0);  // ascending
  r.principal_std_m = Vec3(std::sqrt(ev(2)), std::sqrt(ev(1)), std::sqrt(ev(0)));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es2(cov.topLeftCorner<2, 2>());
  r.horizontal_std_m = std::sqrt(std::max(0.0, es2.eigenvalues()(1)));

  if (cfg.method == AlignMethod::None) {
    r.method_used = "none";
    r.n_used = 0;
    return r;
  }
  const Mat3 R_gt0 = gt[0].T_w_b.rotationMatrix(), R_es0 = est[0].T_w_b.rotationMatrix();
  const Vec3 p_gt0 = gt[0].T_w_b.translation(), p_es0 = est[0].T_w_b.translation();
  auto finish = [&](const Mat3& R, const Vec3& t, double s, std::size_t used, const char* name) {
    r.T_gt_est = SE3d(SO3<double>::fromMatrix(R), t);
    r.scale = s;
    r.n_used = used;
    r.method_used = name;
    if (used == 1) r.t_end_ns = r.t_begin_ns;
    return r;
  };
  if (cfg.method == AlignMethod::SE3FirstPose) {
    const Mat3 R = R_gt0 * R_es0.transpose();
    return finish(R, p_gt0 - R * p_es0, 1.0, 1, "se3-first-pose");
  }
  if (cfg.method == AlignMethod::PosYawFirstPose) {
    const Mat3 R = rotZ(bestYaw(R_gt0 * R_es0.transpose()));
    return finish(R, p_gt0 - R * p_es0, 1.0, 1, "posyaw-first-pose");
  }
  const bool yaw = cfg.method == AlignMethod::PosYaw;
  std::ostringstream why;
  if (yaw) {
    if (n < 2) why << "only " << n << " pose(s) in the window";
    else if (r.horizontal_std_m < cfg.min_extent_m)
      why << "horizontal position spread " << r.horizontal_std_m << " m < " << cfg.min_extent_m
          << " m in the window";
  } else {
    if (n < 3) why << "only " << n << " pose(s) in the window";
    else if (r.principal_std_m(1) < cfg.min_extent_m)
      why << "second principal position spread " << r.principal_std_m(1) << " m < "
          << cfg.min_extent_m << " m in the window (near-static or straight-line motion)";
  }
  if (!why.str().empty()) {
    if (!cfg.allow_fallback)
      throw std::invalid_argument("alignTrajectory: ill-conditioned " +
                                  std::string(toString(cfg.method)) + " fit: " + why.str());
    // Pose-based fallback: rotation from the orientations, translation from the centroids.
    Vec3 mg = Vec3::Zero(), me = Vec3::Zero();
    for (std::size_t k = 0; k < n; ++k) {
      mg += gt[k].T_w_b.translation();
      me += est[k].T_w_b.translation();
    }
    mg /= static_cast<double>(n);
    me /= static_cast<double>(n);
    const Mat3 R = orientationRotation(gt, est, n, yaw);
    r.fallback = true;
    r.note = why.str() + "; used orientation+centroid fit" +
             (cfg.method == AlignMethod::Sim3 ? " with scale fixed to 1" : "");
    return finish(R, mg - R * me, 1.0, n,
                  yaw ? "posyaw-orientation-fallback" : "se3-orientation-fallback");
  }
  std::vector<Vec3> src(n), dst(n);
  for (std::size_t k = 0; k < n; ++k) {
    src[k] = est[k].T_w_b.translation();
    dst[k] = gt[k].T_w_b.translation();
  }
  const bool sim = cfg.method == AlignMethod::Sim3;
  const Similarity S = umeyama(src, dst, sim, yaw);
  double ss = 0;
  for (std::size_t k = 0; k < n; ++k) ss += (dst[k] - (S.s * S.R * src[k] + S.t)).squaredNorm();
  r.fit_residual_m = std::sqrt(ss / static_cast<double>(n));
  // The rotation the window's orientations give (see the header).
  const Mat3 R_orient = orientationRotation(gt, est, n, yaw);
  r.rotation_vs_orientations_deg =
      SO3<double>::fromMatrix(R_orient.transpose() * S.R).log().norm() * 180.0 / M_PI;
  return finish(S.R, S.t, S.s, n, yaw ? "posyaw-umeyama" : (sim ? "sim3-umeyama" : "se3-umeyama"));
}

std::vector<StampedPose> applyAlignment(const AlignmentResult& a,
                                        const std::vector<StampedPose>& est) {
  std::vector<StampedPose> out(est.size());
  for (std::size_t k = 0; k < est.size(); ++k) {
    out[k].t_ns = est[k].t_ns;
    out[k].T_w_b = a.applyToPose(est[k].T_w_b);
  }
  return out;
}

}  // namespace gpeio::eval

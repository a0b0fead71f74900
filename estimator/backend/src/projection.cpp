#include "gpeio/backend/projection.h"

namespace gpeio::backend {

Eigen::Matrix2d distortionWhitening(const CameraModel& cam, const Eigen::Vector2d& xn,
                                    double focal_px) {
  Eigen::Matrix2d J;
  cam.distortNormalized(xn, &J);
  J.row(0) *= cam.fx / focal_px;
  J.row(1) *= cam.fy / focal_px;
  return J.allFinite() ? J : Eigen::Matrix2d::Identity();
}

bool projectLandmark(const ProjectionModel& model, const SE3d& T_w_b, const Vec3& l_w,
                     const Eigen::Vector2d& xn_meas, Eigen::Vector2d* residual, Mat26* J_T,
                     Mat23* J_l) {
  const Mat3 R_w_b = T_w_b.rotationMatrix();
  const Vec3 p_b = R_w_b.transpose() * (l_w - T_w_b.translation());
  const Mat3 R_c_b = model.T_b_c.rotationMatrix().transpose();
  const Vec3 p_c = R_c_b * (p_b - model.T_b_c.translation());
  if (!(p_c.z() > model.min_depth)) return false;
  const double iz = 1.0 / p_c.z();
  const double w = model.focal_px / model.sigma_px;
  *residual = w * Eigen::Vector2d(p_c.x() * iz - xn_meas.x(), p_c.y() * iz - xn_meas.y());
  if (!J_T && !J_l) return true;
  Mat23 J_pi;
  J_pi << iz, 0, -p_c.x() * iz * iz, 0, iz, -p_c.y() * iz * iz;
  const Mat23 J_pb = w * J_pi * R_c_b;  // d r / d p_b
  if (J_T) {
    // T (+) d = T Exp(d): p_b(d) = Exp(d)^-1 p_b ~= p_b - rho - phi x p_b.
    J_T->leftCols<3>() = -J_pb;
    J_T->rightCols<3>() = J_pb * hat<double>(p_b);
  }
  if (J_l) *J_l = J_pb * R_w_b.transpose();
  return true;
}

}  // namespace gpeio::backend

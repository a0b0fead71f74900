// Projection of a world landmark into the camera at an interpolated body pose, and its
// Jacobians. This is the part shared by the CT-IMU and GP-IMU projection factors; each twin
// supplies T_w_b(tau) and d T_w_b(tau) / d(its state blocks) and chains the Jacobians.
//
// Residual (2): r = (f / sigma_px) * (pi(p_c) - xn_meas), with p_c = T_c_b * T_w_b(tau)^-1 * l_w,
// pi(p) = (p.x/p.z, p.y/p.z), xn_meas the undistorted normalised measurement and f the mean
// focal length, so r is in units of pixel standard deviations of an undistorted camera. The
// factors apply each observation's distortion whitening W (distortionWhitening) on top, so
// that W r is in pixel standard deviations of the distorted image, where the noise is.
#pragma once

#include "gpeio/core/camera.h"
#include "gpeio/core/se3.h"

namespace gpeio::backend {

using Mat26 = Eigen::Matrix<double, 2, 6>;
using Mat23 = Eigen::Matrix<double, 2, 3>;

struct ProjectionModel {
  SE3d T_b_c;               ///< camera in body
  double focal_px = 200.0;  ///< mean focal length, converts normalised units to pixels
  double sigma_px = 0.5;    ///< measurement standard deviation in pixels
  double min_depth = 1e-3;  ///< points closer than this (camera z) are invalid
};

/// W with W r the residual in pixel standard deviations of the distorted image, to first
/// order: W = diag(fx, fy) * d(distort)/d(xn) at xn, divided by focal_px (the scale that
/// projectLandmark already applies). Identity for an undistorted camera with fx = fy.
Eigen::Matrix2d distortionWhitening(const CameraModel& cam, const Eigen::Vector2d& xn,
                                    double focal_px);

/// Evaluates the whitened residual. J_T (right tangent of T_w_b(tau)) and J_l (landmark) may
/// be null. Returns false if the point is behind the camera (residual left unchanged).
bool projectLandmark(const ProjectionModel& model, const SE3d& T_w_b, const Vec3& l_w,
                     const Eigen::Vector2d& xn_meas, Eigen::Vector2d* residual, Mat26* J_T,
                     Mat23* J_l);

}  // namespace gpeio::backend

// Pinhole camera with radial-tangential (OpenCV/Kalibr "radtan", 5 coefficients) or
// equidistant (Kannala-Brandt, Kalibr "equidistant" / OpenCV fisheye, 4 coefficients)
// distortion.
//
// Conventions:
//   * Camera frame c: x right, y down, z forward (optical frame).
//   * Normalised coordinates xn = (x/z, y/z); distorted normalised xd = d(xn);
//     pixel u = fx * xd + cx, v = fy * yd + cy.
//   * Pixel centres are at integer coordinates: pixel (0,0) has its centre at uv = (0,0) and
//     covers [-0.5, 0.5]^2 (same as image.h).
//   * RadTan:      r2 = x^2 + y^2, radial = 1 + k1 r2 + k2 r2^2 + k3 r2^3,
//                  xd = x radial + 2 p1 x y + p2 (r2 + 2 x^2),
//                  yd = y radial + p1 (r2 + 2 y^2) + 2 p2 x y.          dist = {k1,k2,p1,p2,k3}
//   * Equidistant: r = |xn|, theta = atan(r), theta_d = theta (1 + k1 t2 + k2 t2^2 + k3 t2^3
//                  + k4 t2^4) with t2 = theta^2, xd = (theta_d / r) xn.  dist = {k1,k2,k3,k4,0}
//
// Everything here is deterministic and allocation-free. Bad parameters (fx <= 0, size <= 0)
// are reported by validate(); undistortion that fails to converge throws std::runtime_error.
#pragma once

#include <array>
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "gpeio/core/se3.h"

namespace gpeio {

enum class Distortion { None, RadTan, Equidistant };

/// "none", "radtan", "equidistant" (the Kalibr distortion_model names).
const char* distortionName(Distortion d);
/// Parses Kalibr/ROS names: "none"/"pinhole", "radtan"/"radial-tangential"/"plumb_bob",
/// "equidistant"/"fisheye"/"kannala_brandt". Throws std::runtime_error naming the value.
Distortion distortionFromName(const std::string& name);

struct CameraModel {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Distortion distortion = Distortion::None;
  /// radtan: k1 k2 p1 p2 k3; equidistant: k1 k2 k3 k4 (5th unused).
  std::array<double, 5> dist{};

  /// Projects a point in the camera frame to pixels. Returns false (uv untouched) if
  /// z <= 1e-6. J_uv_p (optional) is d uv / d p_c, analytic.
  bool project(const Vec3& p_c, Eigen::Vector2d* uv,
               Eigen::Matrix<double, 2, 3>* J_uv_p = nullptr) const;

  /// Same projection for any scalar (ceres::Jet). The caller checks z > 0 itself.
  template <typename T>
  Eigen::Matrix<T, 2, 1> projectT(const Vec3T<T>& p_c) const;

  /// Distortion applied to normalised coordinates, d(xn); J (optional) = d xd / d xn.
  Eigen::Vector2d distortNormalized(const Eigen::Vector2d& xn, Eigen::Matrix2d* J = nullptr) const;

  /// Templated distortion (for ceres::Jet), same formulas as distortNormalized.
  template <typename T>
  Eigen::Matrix<T, 2, 1> distortNormalizedT(const Eigen::Matrix<T, 2, 1>& xn) const;

  /// Inverse of the distortion + intrinsics: returns xn with d(xn) = K^-1 uv to 1e-10 in the
  /// normalised plane (in practice ~1e-15). Newton (equidistant: 1-D on theta; radtan: 2-D
  /// damped Gauss-Newton). Throws std::runtime_error naming uv if it does not converge.
  Eigen::Vector2d undistortToNormalized(const Eigen::Vector2d& uv) const;

  /// Unit bearing vector in the camera frame for the pixel uv.
  Vec3 unprojectBearing(const Eigen::Vector2d& uv) const;

  /// True if uv lies inside the image area shrunk by border pixels, i.e.
  /// border - 0.5 <= u < width - 0.5 - border (same for v, height).
  bool inImage(const Eigen::Vector2d& uv, double border = 0) const;

  /// Throws std::runtime_error if the parameters are unusable (non-positive focal length or
  /// size, non-finite values). The message starts with `what` (e.g. "calib.txt:1").
  void validate(const std::string& what = "camera") const;

  /// Every parameter equal (exact doubles: the same model, not a close one).
  bool operator==(const CameraModel& o) const {
    return width == o.width && height == o.height && fx == o.fx && fy == o.fy && cx == o.cx &&
           cy == o.cy && distortion == o.distortion && dist == o.dist;
  }
  bool operator!=(const CameraModel& o) const { return !(*this == o); }
};

/// Camera plus its extrinsics to the IMU/body frame and the time offset.
struct CameraImuCalib {
  CameraModel camera;
  SE3d T_b_c;               ///< camera frame c in body (IMU) frame b
  double time_shift_s = 0;  ///< t_imu = t_cam + time_shift_s
};

// ----------------------------------------------------------------------------------------
// Template implementations.

template <typename T>
Eigen::Matrix<T, 2, 1> CameraModel::distortNormalizedT(const Eigen::Matrix<T, 2, 1>& xn) const {
  using std::atan;
  using std::sqrt;
  const T x = xn[0], y = xn[1];
  const T r2 = x * x + y * y;
  switch (distortion) {
    case Distortion::None:
      return xn;
    case Distortion::RadTan: {
      const T radial = T(1) + r2 * (T(dist[0]) + r2 * (T(dist[1]) + r2 * T(dist[4])));
      const T p1(dist[2]), p2(dist[3]);
      return Eigen::Matrix<T, 2, 1>(x * radial + T(2) * p1 * x * y + p2 * (r2 + T(2) * x * x),
                                    y * radial + p1 * (r2 + T(2) * y * y) + T(2) * p2 * x * y);
    }
    case Distortion::Equidistant: {
      T s;
      if (r2 < T(1e-16)) {
        // theta_d / r = 1 + (k1 - 1/3) r^2 + O(r^4): exact value and first derivative at 0.
        s = T(1) + (T(dist[0]) - T(1.0 / 3.0)) * r2;
      } else {
        const T r = sqrt(r2);
        const T th = atan(r);
        const T t2 = th * th;
        const T thd =
            th * (T(1) + t2 * (T(dist[0]) + t2 * (T(dist[1]) + t2 * (T(dist[2]) + t2 * T(dist[3])))));
        s = thd / r;
      }
      return Eigen::Matrix<T, 2, 1>(s * x, s * y);
    }
  }
  return xn;
}

template <typename T>
Eigen::Matrix<T, 2, 1> CameraModel::projectT(const Vec3T<T>& p_c) const {
  const Eigen::Matrix<T, 2, 1> xn(p_c[0] / p_c[2], p_c[1] / p_c[2]);
  const Eigen::Matrix<T, 2, 1> xd = distortNormalizedT<T>(xn);
  return Eigen::Matrix<T, 2, 1>(T(fx) * xd[0] + T(cx), T(fy) * xd[1] + T(cy));
}

}  // namespace gpeio

// SE(3): rigid transforms T_a_b = (R_a_b, p_a_b), p_a = R_a_b p_b + p_a_b.
//
// Conventions (see also so3.h and the README "Conventions" section):
//   * Tangent vector xi = [rho; phi] in R^6: translation part first, rotation part last.
//     hat(xi) = [hat(phi) rho; 0 0]; Exp(xi) = (Exp(phi), J_l(phi) rho).
//   * Perturbations are on the RIGHT: T (+) xi = T * Exp(xi), T2 (-) T1 = Log(T1^-1 T2).
//   * Adjoint (for [rho; phi]): Ad(T) = [R, hat(p) R; 0, R], so T Exp(xi) T^-1 = Exp(Ad(T) xi).
//   * curlyhat(xi) = [hat(phi) hat(rho); 0 hat(phi)] is the adjoint of se(3) (ad_xi).
//   * J_r(xi) = J_l(-xi); J_l is the closed form of Barfoot, "State Estimation for
//     Robotics", eq. 7.83 (the Q(rho, phi) block), with Taylor series at small angles.
// Templated on the scalar for ceres::Jet.
#pragma once

#include "gpeio/core/so3.h"

namespace gpeio {

template <typename T>
using Vec6T = Eigen::Matrix<T, 6, 1>;
template <typename T>
using Mat6T = Eigen::Matrix<T, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

template <typename T>
class SE3 {
 public:
  using Vec3 = Vec3T<T>;
  using Mat3 = Mat3T<T>;
  using Tangent = Vec6T<T>;
  using Mat6 = Mat6T<T>;

  SE3() : t_(Vec3::Zero()) {}
  SE3(const SO3<T>& R, const Vec3& t) : R_(R), t_(t) {}
  SE3(const Eigen::Quaternion<T>& q, const Vec3& t) : R_(q), t_(t) {}
  static SE3 Identity() { return SE3(); }

  const SO3<T>& so3() const { return R_; }
  SO3<T>& so3() { return R_; }
  const Vec3& translation() const { return t_; }
  Vec3& translation() { return t_; }
  Mat3 rotationMatrix() const { return R_.matrix(); }
  const Eigen::Quaternion<T>& quat() const { return R_.quat(); }
  Eigen::Matrix<T, 4, 4> matrix() const {
    Eigen::Matrix<T, 4, 4> M = Eigen::Matrix<T, 4, 4>::Identity();
    M.template topLeftCorner<3, 3>() = R_.matrix();
    M.template topRightCorner<3, 1>() = t_;
    return M;
  }

  SE3 inverse() const {
    const SO3<T> Ri = R_.inverse();
    return SE3(Ri, -(Ri * t_));
  }
  SE3 operator*(const SE3& o) const { return SE3(R_ * o.R_, R_ * o.t_ + t_); }
  Vec3 operator*(const Vec3& p) const { return R_ * p + t_; }

  template <typename U>
  SE3<U> cast() const {
    return SE3<U>(R_.template cast<U>(), t_.template cast<U>());
  }

  static SE3 exp(const Tangent& xi) {
    const Vec3 rho = xi.template head<3>();
    const Vec3 phi = xi.template tail<3>();
    return SE3(SO3<T>::exp(phi), SO3<T>::leftJacobian(phi) * rho);
  }
  Tangent log() const {
    Tangent xi;
    const Vec3 phi = R_.log();
    xi.template head<3>() = SO3<T>::leftJacobianInverse(phi) * t_;
    xi.template tail<3>() = phi;
    return xi;
  }

  /// Ad(T) for the [rho; phi] ordering.
  Mat6 Adj() const {
    Mat6 A;
    const Mat3 R = R_.matrix();
    A.template topLeftCorner<3, 3>() = R;
    A.template topRightCorner<3, 3>() = hat(t_) * R;
    A.template bottomLeftCorner<3, 3>().setZero();
    A.template bottomRightCorner<3, 3>() = R;
    return A;
  }

  static Eigen::Matrix<T, 4, 4> hat6(const Tangent& xi) {
    Eigen::Matrix<T, 4, 4> M = Eigen::Matrix<T, 4, 4>::Zero();
    M.template topLeftCorner<3, 3>() = hat<T>(xi.template tail<3>());
    M.template topRightCorner<3, 1>() = xi.template head<3>();
    return M;
  }
  static Tangent vee6(const Eigen::Matrix<T, 4, 4>& M) {
    Tangent xi;
    xi.template head<3>() = M.template topRightCorner<3, 1>();
    xi.template tail<3>() = vee<T>(M.template topLeftCorner<3, 3>());
    return xi;
  }
  /// ad(xi) ("curlyhat"): [hat(phi) hat(rho); 0 hat(phi)].
  static Mat6 curlyhat(const Tangent& xi) {
    Mat6 A;
    const Mat3 Hp = hat<T>(xi.template tail<3>());
    A.template topLeftCorner<3, 3>() = Hp;
    A.template topRightCorner<3, 3>() = hat<T>(xi.template head<3>());
    A.template bottomLeftCorner<3, 3>().setZero();
    A.template bottomRightCorner<3, 3>() = Hp;
    return A;
  }

  /// The coefficients of Q(rho, phi) = hat(rho)/2 + c1 (PR + RP + PRP) + c2 (PPR + RPP - 3 PRP)
  /// + c3 (PRPP + PPRP), P = hat(phi), R = hat(rho), t = |phi|: c1 = (t - sin t)/t^3,
  /// c2 = (t^2 + 2 cos t - 2)/(2 t^4), c3 = (2t - 3 sin t + t cos t)/(2 t^5); Taylor series below
  /// t^2 = 1e-2 (the closed forms cancel badly there).
  static void coeffsQ(const Vec3& phi, T& c1, T& c2, T& c3) {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const T t2 = phi.squaredNorm();
    if (t2 < T(1e-2)) {
      c1 = T(1) / T(6) - t2 / T(120) + t2 * t2 / T(5040);
      c2 = T(1) / T(24) - t2 / T(720) + t2 * t2 / T(40320);
      c3 = T(1) / T(120) - t2 / T(2520) + t2 * t2 / T(120960);
    } else {
      const T t = sqrt(t2);
      const T s = sin(t), c = cos(t);
      c1 = (t - s) / (t2 * t);
      c2 = (t2 + T(2) * c - T(2)) / (T(2) * t2 * t2);
      c3 = (T(2) * t - T(3) * s + t * c) / (T(2) * t2 * t2 * t);
    }
  }

  /// The Q(rho, phi) block of the left Jacobian (Barfoot eq. 7.83).
  static Mat3 leftQ(const Tangent& xi) {
    const Vec3 rho = xi.template head<3>();
    const Vec3 phi = xi.template tail<3>();
    T c1, c2, c3;
    coeffsQ(phi, c1, c2, c3);
    const Mat3 P = hat<T>(phi), Rh = hat<T>(rho);
    const Mat3 PR = P * Rh, RP = Rh * P, PRP = P * Rh * P;
    return T(0.5) * Rh + c1 * (PR + RP + PRP) + c2 * (P * PR + RP * P - T(3) * PRP) +
           c3 * (PRP * P + P * PRP);
  }

  static Mat6 leftJacobian(const Tangent& xi) {
    Mat6 J;
    const Mat3 Jl = SO3<T>::leftJacobian(xi.template tail<3>());
    J.template topLeftCorner<3, 3>() = Jl;
    J.template topRightCorner<3, 3>() = leftQ(xi);
    J.template bottomLeftCorner<3, 3>().setZero();
    J.template bottomRightCorner<3, 3>() = Jl;
    return J;
  }
  static Mat6 leftJacobianInverse(const Tangent& xi) {
    Mat6 J;
    const Mat3 Jli = SO3<T>::leftJacobianInverse(xi.template tail<3>());
    J.template topLeftCorner<3, 3>() = Jli;
    J.template topRightCorner<3, 3>() = -Jli * leftQ(xi) * Jli;
    J.template bottomLeftCorner<3, 3>().setZero();
    J.template bottomRightCorner<3, 3>() = Jli;
    return J;
  }
  static Mat6 rightJacobian(const Tangent& xi) { return leftJacobian(Tangent(-xi)); }
  static Mat6 rightJacobianInverse(const Tangent& xi) {
    return leftJacobianInverse(Tangent(-xi));
  }

 private:
  SO3<T> R_;
  Vec3 t_;
};

using SE3d = SE3<double>;

}  // namespace gpeio

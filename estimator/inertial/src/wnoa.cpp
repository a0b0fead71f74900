#include "gpeio/inertial/wnoa.h"

#include <ceres/jet.h>

#include <Eigen/Cholesky>
#include <stdexcept>
#include <string>

namespace gpeio {

namespace {

void checkDt(double dt, const char* who) {
  if (!(dt > 0)) {
    throw std::runtime_error(std::string(who) + ": segment length must be > 0 (got " +
                             std::to_string(dt) + " s)");
  }
}

/// Q(rho, phi) v (the Q block of the SE(3) left Jacobian, Barfoot eq. 7.83, coefficients of
/// SE3::coeffsQ) with cross products only: no 3x3 matrices, cheap for Jets.
template <typename T>
Vec3T<T> applyQ(const Vec3T<T>& rho, const Vec3T<T>& phi, const Vec3T<T>& v) {
  T c1, c2, c3;
  SE3<T>::coeffsQ(phi, c1, c2, c3);
  const Vec3T<T> Rv = rho.cross(v), Pv = phi.cross(v);
  const Vec3T<T> PRv = phi.cross(Rv), RPv = rho.cross(Pv);
  const Vec3T<T> PRPv = phi.cross(RPv), PPRv = phi.cross(PRv);
  const Vec3T<T> RPPv = rho.cross(phi.cross(Pv));
  const Vec3T<T> PRPPv = phi.cross(RPPv), PPRPv = phi.cross(PRPv);
  return T(0.5) * Rv + c1 * (PRv + RPv + PRPv) + c2 * (PPRv + RPPv - T(3) * PRPv) +
         c3 * (PRPPv + PPRPv);
}

/// J_r^-1(xi) w = [A a - A Q(-rho,-phi) A b ; A b] with A = SO(3) J_r^-1(phi), w = [a; b];
/// J_r(xi) w = [B a + Q(-rho,-phi) b ; B b] with B = SO(3) J_r(phi). Equal to
/// SE3::rightJacobianInverse(xi) * w and SE3::rightJacobian(xi) * w (tested).
template <typename T, bool Inverse>
Vec6T<T> jrProduct(const Vec6T<T>& xi, const Vec6T<T>& w) {
  const Vec3T<T> rho = xi.template head<3>(), phi = xi.template tail<3>();
  const Vec3T<T> a = w.template head<3>(), b = w.template tail<3>();
  const Vec3T<T> mrho = -rho, mphi = -phi;
  Vec6T<T> out;
  if (Inverse) {
    const T c = SO3<T>::coeffJinv(phi);
    const auto A = [&](const Vec3T<T>& v) {
      return Vec3T<T>(v + T(0.5) * phi.cross(v) + c * phi.cross(phi.cross(v)));
    };
    const Vec3T<T> y = A(b);
    out.template head<3>() = A(Vec3T<T>(a - applyQ<T>(mrho, mphi, y)));
    out.template tail<3>() = y;
  } else {
    T c1, c2;
    SO3<T>::coeffsJ(phi, c1, c2);
    const auto B = [&](const Vec3T<T>& v) {
      return Vec3T<T>(v - c1 * phi.cross(v) + c2 * phi.cross(phi.cross(v)));
    };
    out.template head<3>() = B(a) + applyQ<T>(mrho, mphi, b);
    out.template tail<3>() = B(b);
  }
  return out;
}

/// Exact d(M(xi) w)/d xi by forward-mode AD (fixed-size Jets), M = J_r^-1 (Inverse) or J_r.
template <bool Inverse>
Mat6 jacobianOfJrProduct(const Vec6& xi, const Vec6& w, Vec6* value) {
  using Jet = ceres::Jet<double, 6>;
  Vec6T<Jet> x, wj;
  for (int i = 0; i < 6; ++i) {
    x[i] = Jet(xi[i], i);
    wj[i] = Jet(w[i]);
  }
  const Vec6T<Jet> y = jrProduct<Jet, Inverse>(x, wj);
  Mat6 D;
  for (int r = 0; r < 6; ++r) {
    D.row(r) = y[r].v.transpose();
    if (value) (*value)[r] = y[r].a;
  }
  return D;
}

}  // namespace

Mat6 dJrInvTimesVec(const Vec6& xi, const Vec6& w, Vec6* value) {
  return jacobianOfJrProduct<true>(xi, w, value);
}
Mat6 dJrTimesVec(const Vec6& xi, const Vec6& w, Vec6* value) {
  return jacobianOfJrProduct<false>(xi, w, value);
}

Mat12 wnoaCovariance(double dt, const Mat6& Qc) {
  checkDt(dt, "wnoaCovariance");
  Mat12 Q;
  Q.topLeftCorner<6, 6>() = (dt * dt * dt / 3.0) * Qc;
  Q.topRightCorner<6, 6>() = (dt * dt / 2.0) * Qc;
  Q.bottomLeftCorner<6, 6>() = (dt * dt / 2.0) * Qc;
  Q.bottomRightCorner<6, 6>() = dt * Qc;
  return Q;
}

Mat12 wnoaSqrtInformation(double dt, const Mat6& Qc) {
  checkDt(dt, "wnoaSqrtInformation");
  const Eigen::LLT<Mat6> llt_qc(Qc);
  if (llt_qc.info() != Eigen::Success || !Qc.allFinite()) {
    throw std::runtime_error("wnoaSqrtInformation: Qc is not positive definite");
  }
  const Mat6 Qci = llt_qc.solve(Mat6::Identity());
  Mat12 info;  // Q(dt)^-1 in closed form
  info.topLeftCorner<6, 6>() = (12.0 / (dt * dt * dt)) * Qci;
  info.topRightCorner<6, 6>() = (-6.0 / (dt * dt)) * Qci;
  info.bottomLeftCorner<6, 6>() = (-6.0 / (dt * dt)) * Qci;
  info.bottomRightCorner<6, 6>() = (4.0 / dt) * Qci;
  const Eigen::LLT<Mat12> llt(0.5 * (info + info.transpose()));
  if (llt.info() != Eigen::Success) {
    throw std::runtime_error("wnoaSqrtInformation: information not positive definite (dt " +
                             std::to_string(dt) + " s)");
  }
  return llt.matrixU();
}

Vec12 wnoaPriorResidual(const SE3d& T1, const Vec6& w1, const SE3d& T2, const Vec6& w2, double dt,
                        WnoaPriorJacobians* J) {
  const SE3d T21 = T1.inverse() * T2;
  const Vec6 xi21 = T21.log();
  Vec12 e;
  e.head<6>() = xi21 - dt * w1;
  if (J == nullptr) {
    e.tail<6>() = SE3d::rightJacobianInverse(xi21) * w2 - w1;
    return e;
  }
  Vec6 g2;
  const Mat6 D = dJrInvTimesVec(xi21, w2, &g2);
  e.tail<6>() = g2 - w1;
  const Mat6 Jrinv = SE3d::rightJacobianInverse(xi21);
  // J_l = Ad(Exp(xi)) J_r  =>  J_l^-1 = J_r^-1 Ad(T21^-1) (cheaper than a second Q block).
  const Mat6 Jlinv = Jrinv * T21.inverse().Adj();
  const Mat6 I = Mat6::Identity();
  J->T1.topRows<6>() = -Jlinv;
  J->T1.bottomRows<6>().noalias() = -D * Jlinv;
  J->T2.topRows<6>() = Jrinv;
  J->T2.bottomRows<6>().noalias() = D * Jrinv;
  J->w1.topRows<6>() = -dt * I;
  J->w1.bottomRows<6>() = -I;
  J->w2.topRows<6>().setZero();
  J->w2.bottomRows<6>() = Jrinv;
  return e;
}

Mat6 wnoaInterpolationCovariance(double tau, double dt, const Mat6& Qc) {
  checkDt(dt, "wnoaInterpolationCovariance");
  if (!(tau >= 0 && tau <= dt))
    throw std::runtime_error("wnoaInterpolationCovariance: tau' = " + std::to_string(tau) +
                                " s is outside [0, " + std::to_string(dt) + "] s");
  const double r = dt - tau;
  return (tau * tau * tau * r * r * r / (3.0 * dt * dt * dt)) * Qc;
}

WnoaInterpCoeffs WnoaInterpCoeffs::compute(double tau, double dt) {
  checkDt(dt, "WnoaInterpCoeffs");
  const double s = tau / dt;
  WnoaInterpCoeffs c;
  c.psi11 = 3 * s * s - 2 * s * s * s;
  c.psi12 = tau * (s * s - s);
  c.psi21 = 6 * (s - s * s) / dt;
  c.psi22 = 3 * s * s - 2 * s;
  c.lambda11 = 1 - c.psi11;
  c.lambda12 = tau - dt * c.psi11 - c.psi12;
  c.lambda21 = -c.psi21;
  c.lambda22 = 1 - dt * c.psi21 - c.psi22;
  return c;
}

WnoaSegment::WnoaSegment(const SE3d& T1, const Vec6& w1, const SE3d& T2, const Vec6& w2,
                         bool with_jacobians)
    : T1_(T1), w1_(w1), with_jacobians_(with_jacobians) {
  const SE3d T21 = T1.inverse() * T2;
  xi21_ = T21.log();
  Jrinv21_ = SE3d::rightJacobianInverse(xi21_);
  if (with_jacobians) {
    D_ = dJrInvTimesVec(xi21_, w2, &g2_);
    Jlinv21_ = Jrinv21_ * T21.inverse().Adj();
  } else {
    g2_ = Jrinv21_ * w2;
    D_.setZero();
    Jlinv21_.setZero();
  }
}

void WnoaSegment::interpolate(const WnoaInterpCoeffs& c, SE3d* T_tau, Vec6* varpi_tau,
                              WnoaPoseJacobians* JT, WnoaTwistJacobians* Jw) const {
  if ((JT != nullptr || Jw != nullptr) && !with_jacobians_) {
    throw std::runtime_error("WnoaSegment::interpolate: Jacobians requested from a segment "
                             "built with with_jacobians = false");
  }
  const Vec6 xi = c.lambda12 * w1_ + c.psi11 * xi21_ + c.psi12 * g2_;
  if (T_tau) *T_tau = T1_ * SE3d::exp(xi);
  if (varpi_tau == nullptr && JT == nullptr && Jw == nullptr) return;
  const Vec6 dxi = c.lambda22 * w1_ + c.psi21 * xi21_ + c.psi22 * g2_;
  Mat6 G;  // d(J_r(xi) dxi)/d xi, only for the twist Jacobians
  if (Jw) {
    Vec6 w_tau;
    G = dJrTimesVec(xi, dxi, &w_tau);
    if (varpi_tau) *varpi_tau = w_tau;
  } else if (varpi_tau) {
    *varpi_tau = jrProduct<double, false>(xi, dxi);
  }
  if (JT == nullptr && Jw == nullptr) return;
  const Mat6 Jr = SE3d::rightJacobian(xi);
  // d xi / d xi21 (through xi21 and g2 = J_r^-1(xi21) varpi2), then chain to the knots.
  const Mat6 A = c.psi11 * Mat6::Identity() + c.psi12 * D_;
  const Mat6 dxi_T1 = -A * Jlinv21_, dxi_T2 = A * Jrinv21_;
  if (JT) {
    JT->T1 = SE3d::exp(-xi).Adj();
    JT->T1.noalias() += Jr * dxi_T1;
    JT->T2.noalias() = Jr * dxi_T2;
    JT->w1 = c.lambda12 * Jr;
    JT->w2.noalias() = c.psi12 * Jr * Jrinv21_;
  }
  if (Jw) {
    const Mat6 B = c.psi21 * Mat6::Identity() + c.psi22 * D_;
    Jw->T1.noalias() = G * dxi_T1;
    Jw->T1.noalias() -= Jr * B * Jlinv21_;
    Jw->T2.noalias() = G * dxi_T2;
    Jw->T2.noalias() += Jr * B * Jrinv21_;
    Jw->w1 = c.lambda12 * G + c.lambda22 * Jr;
    Jw->w2.noalias() = (c.psi12 * G + c.psi22 * Jr) * Jrinv21_;
  }
}

WnoaInterpolator::WnoaInterpolator(Timestamp t1, Timestamp t2) : t1_(t1), t2_(t2) {
  if (t2 <= t1) {
    throw std::runtime_error("WnoaInterpolator: t2 " + std::to_string(t2) +
                             " ns must be after t1 " + std::to_string(t1) + " ns");
  }
}

WnoaInterpCoeffs WnoaInterpolator::coefficients(Timestamp tau) const {
  if (tau < t1_ || tau > t2_) {
    throw std::runtime_error("WnoaInterpolator: tau " + std::to_string(tau) +
                             " ns outside [" + std::to_string(t1_) + ", " + std::to_string(t2_) +
                             "] ns");
  }
  return WnoaInterpCoeffs::compute(toSeconds(tau - t1_), toSeconds(t2_ - t1_));
}

void WnoaInterpolator::interpolate(Timestamp tau, const SE3d& T1, const Vec6& w1, const SE3d& T2,
                                   const Vec6& w2, SE3d* T_tau, Vec6* varpi_tau,
                                   WnoaPoseJacobians* JT, WnoaTwistJacobians* Jw) const {
  const WnoaInterpCoeffs c = coefficients(tau);
  WnoaSegment(T1, w1, T2, w2, JT != nullptr || Jw != nullptr)
      .interpolate(c, T_tau, varpi_tau, JT, Jw);
}

Vec3 worldVelocityFromTwist(const SE3d& T_w_b, const Vec6& varpi_b, Mat36* J_T, Mat36* J_varpi) {
  const Mat3 R = T_w_b.rotationMatrix();
  const Vec3 v_b = varpi_b.head<3>();
  if (J_T) {
    J_T->leftCols<3>().setZero();
    J_T->rightCols<3>() = -R * hat<double>(v_b);
  }
  if (J_varpi) {
    J_varpi->leftCols<3>() = R;
    J_varpi->rightCols<3>().setZero();
  }
  return R * v_b;
}

}  // namespace gpeio

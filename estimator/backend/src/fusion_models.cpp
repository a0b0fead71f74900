// The CT-IMU and GP-IMU fusion modules (see fusion_model.h).
#include <stdexcept>

#include "gpeio/backend/fusion_model.h"
#include "gpeio/backend/projection_factors.h"
#include "gpeio/inertial/gp_preintegration.h"
#include "gpeio/inertial/imu_factor.h"
#include "gpeio/inertial/wnoa_factors.h"
#include "gpeio/inertial/wnoa_qc.h"

namespace gpeio::backend {

namespace {

/// Gyro reading (bias-free) at or just after t, from the buffer.
Vec3 gyroAt(const ImuBuffer& imu, Timestamp t) {
  auto it = std::lower_bound(imu.begin(), imu.end(), t,
                             [](const ImuSample& s, Timestamp v) { return s.t_ns < v; });
  if (it == imu.end()) return imu.empty() ? Vec3::Zero() : imu.back().gyro;
  return it->gyro;
}

/// The knot as a NavState (world velocity through the model's parameterisation).
NavState navState(const FusionModel& m, const Knot& k) {
  NavState s;
  s.t_ns = k.t_ns;
  s.T_w_b = k.pose();
  s.v_w = m.worldVelocity(k);
  s.b_a = k.b_a();
  s.b_g = k.b_g();
  return s;
}

// ----------------------------------------------------------------------------- CT-IMU
struct CtData final : IntervalData {
  CtData(const PreintegrationConfig& pc, const Vec3& ba, const Vec3& bg) : pre(pc, ba, bg) {}
  Preintegrator pre;
  Vec3 gyro_end = Vec3::Zero();
  Mat6 Qc = Mat6::Identity();  ///< the WNOA prior's PSD on this interval
  /// Shared by the interval's projection factors (one segment per evaluation pass).
  std::shared_ptr<WnoaSegmentCache> segments = std::make_shared<WnoaSegmentCache>();
};

class CtImuModel final : public FusionModel {
 public:
  CtImuModel(const BackendConfig& cfg, const ProjectionModel& proj) : cfg_(cfg), proj_(proj) {}
  Method method() const override { return Method::CtImu; }
  int velocitySize() const override { return 6; }
  Timestamp imuMarginNs() const override { return 5'000'000; }

  void setVelocity(Knot& k, const Vec3& v_w, const Vec3& omega_b) const override {
    const Vec3 v_b = k.pose().so3().inverse() * v_w;
    for (int i = 0; i < 3; ++i) {
      k.vel[i] = v_b[i];
      k.vel[3 + i] = omega_b[i];
    }
  }
  Vec3 worldVelocity(const Knot& k) const override {
    return k.pose().so3() * Vec3(k.vel[0], k.vel[1], k.vel[2]);
  }
  void prepareInterval(Interval& iv, const ImuBuffer& imu, const Knot& a) const override {
    auto d = std::make_unique<CtData>(cfg_.inertial.preintegration, a.b_a(), a.b_g());
    d->pre.integrate(imu, iv.t0_ns, iv.t1_ns);
    const WnoaConfig& w = cfg_.inertial.wnoa;
    d->gyro_end = gyroAt(imu, iv.t1_ns);
    d->Qc = w.Qc;
    if (w.adaptive.enabled && !imu.empty()) {
      const Timestamp history_ns = static_cast<Timestamp>(w.adaptive.window_s * 1e9);
      const Timestamp begin = std::max(imu.front().t_ns, iv.t1_ns - history_ns);
      if (begin < iv.t1_ns)
        d->Qc = wnoaQcFromImu(imu, begin, iv.t1_ns,
                              w.adaptive.lag_s > 0 ? fromSeconds(w.adaptive.lag_s)
                                                   : iv.t1_ns - iv.t0_ns,
                              navState(*this, a),
                              cfg_.inertial.gravity_w, cfg_.inertial.preintegration.noise, w.Qc,
                              w.adaptive.scale);
    }
    iv.data = std::move(d);
  }
  void predict(const Interval& iv, const Knot& a, Knot& b) const override {
    const auto& d = static_cast<const CtData&>(*iv.data);
    const NavState n = d.pre.result().predict(navState(*this, a), cfg_.inertial.gravity_w);
    b.setPose(n.T_w_b);
    b.bias = a.bias;
    setVelocity(b, n.v_w, d.gyro_end - a.b_g());
  }
  std::vector<FactorSpec> motionFactors(const Interval& iv, Knot& a, Knot& b) const override {
    const auto& d = static_cast<const CtData&>(*iv.data);
    std::vector<FactorSpec> out;
    out.push_back({new ImuTwistFactor(d.pre.result(), cfg_.inertial.preintegration.noise,
                                      cfg_.inertial.gravity_w),
                   nullptr,
                   {a.T.data(), a.vel.data(), a.bias.data(), b.T.data(), b.vel.data(),
                    b.bias.data()}});
    out.push_back({new WnoaPriorFactor(iv.t0_ns, iv.t1_ns, d.Qc),
                   nullptr,
                   {a.T.data(), a.vel.data(), b.T.data(), b.vel.data()}});
    return out;
  }
  FactorSpec projectionFactor(const Interval& iv, Knot& a, Knot& b, Landmark& l,
                              const Observation& o, const Vec3& p_w,
                              Eigen::Matrix2d* whitening) const override {
    const auto& d = static_cast<const CtData&>(*iv.data);
    const WnoaInterpolator interp(iv.t0_ns, iv.t1_ns);
    Eigen::Matrix2d W = o.W;
    if (cfg_.ct_imu.interp_uncertainty > 0) W = interpolationWhitening(iv, a, b, d, o, p_w);
    if (whitening) *whitening = W;
    return {new CtProjectionFactor(proj_, interp.coefficients(o.t_ns), o.xn,
                                   cfg_.ct_imu.segment_cache ? d.segments : nullptr, W),
            nullptr,
            {a.T.data(), a.vel.data(), b.T.data(), b.vel.data(), l.x.data()}};
  }
  SE3d poseAt(const Interval& iv, const Knot& a, const Knot& b, Timestamp t) const override {
    const WnoaInterpolator interp(iv.t0_ns, iv.t1_ns);
    SE3d T;
    interp.interpolate(t, a.pose(), Eigen::Map<const Vec6>(a.vel.data()), b.pose(),
                       Eigen::Map<const Vec6>(b.vel.data()), &T, nullptr);
    return T;
  }

 private:
  /// W = W_interp * o.W with W_interp^T W_interp = (I + J P J^T)^-1: J the distortion-whitened
  /// projection Jacobian at the interpolated pose, P the WNOA interpolation covariance of the
  /// interval's Qc carried from xi(tau) to the pose's right tangent (T1 Exp(xi + dxi) =
  /// T(tau) Exp(J_r(xi) dxi)). The current knots and landmark give J, once, as for GP-IMU.
  Eigen::Matrix2d interpolationWhitening(const Interval& iv, const Knot& a, const Knot& b,
                                         const CtData& d, const Observation& o,
                                         const Vec3& p_w) const {
    const SE3d T_tau = poseAt(iv, a, b, o.t_ns);
    const Vec6 xi = (a.pose().inverse() * T_tau).log();
    const Mat6 Jr = SE3d::rightJacobian(xi);
    const double shared = cfg_.ct_imu.interp_shared ? std::max(1, o.interval_count) : 1;
    const Mat6 P = shared * cfg_.ct_imu.interp_uncertainty * Jr *
                   wnoaInterpolationCovariance(toSeconds(o.t_ns - iv.t0_ns),
                                               toSeconds(iv.t1_ns - iv.t0_ns), d.Qc) *
                   Jr.transpose();
    return observationWhitening(proj_, T_tau, p_w, o.xn, o.W, P);
  }

  BackendConfig cfg_;
  ProjectionModel proj_;
};

// ----------------------------------------------------------------------------- GP-IMU
struct GpData final : IntervalData {
  GpPreintegration gp;
  GpPreintegratedImu end;
};

class GpImuModel final : public FusionModel {
 public:
  GpImuModel(const BackendConfig& cfg, const ProjectionModel& proj)
      : cfg_(cfg), proj_(proj), gp_(gpConfig(cfg)) {}
  Method method() const override { return Method::GpImu; }
  int velocitySize() const override { return 3; }
  Timestamp imuMarginNs() const override {
    return gp_.requiredOverlapNs(cfg_.inertial.preintegration.noise.rate_hz) + 2'000'000;
  }
  void setVelocity(Knot& k, const Vec3& v_w, const Vec3&) const override {
    for (int i = 0; i < 3; ++i) k.vel[i] = v_w[i];
  }
  Vec3 worldVelocity(const Knot& k) const override { return Vec3(k.vel[0], k.vel[1], k.vel[2]); }
  void prepareInterval(Interval& iv, const ImuBuffer& imu, const Knot& a) const override {
    auto d = std::make_unique<GpData>();
    d->gp = gp_.integrate(imu, iv.t0_ns, iv.t1_ns, a.b_a(), a.b_g());
    d->end = d->gp.end();
    iv.data = std::move(d);
  }
  void predict(const Interval& iv, const Knot& a, Knot& b) const override {
    const auto& d = static_cast<const GpData&>(*iv.data);
    const NavState n = d.end.predict(navState(*this, a), cfg_.inertial.gravity_w);
    b.setPose(n.T_w_b);
    b.bias = a.bias;
    setVelocity(b, n.v_w, Vec3::Zero());
  }
  std::vector<FactorSpec> motionFactors(const Interval& iv, Knot& a, Knot& b) const override {
    const auto& d = static_cast<const GpData&>(*iv.data);
    return {{new ImuFactor(d.end, cfg_.inertial.preintegration.noise, cfg_.inertial.gravity_w),
             nullptr,
             {a.T.data(), a.vel.data(), a.bias.data(), b.T.data(), b.vel.data(), b.bias.data()}}};
  }
  FactorSpec projectionFactor(const Interval& iv, Knot& a, Knot&, Landmark& l,
                              const Observation& o, const Vec3& p_w,
                              Eigen::Matrix2d* whitening) const override {
    const auto& d = static_cast<const GpData&>(*iv.data);
    GpQueryOptions qo;
    qo.covariance = cfg_.gp_imu.preint_pose_uncertainty;
    const GpPreintegratedImu q = d.gp.query(o.t_ns, qo);
    // W = W_pose * o.W: the distortion whitening first (pixel noise -> I), then the pose's
    // uncertainty projected through the whitened Jacobian.
    Eigen::Matrix2d W = o.W;
    if (cfg_.gp_imu.preint_pose_uncertainty && q.has_covariance) {
      const Vec6 bias = Eigen::Map<const Vec6>(a.bias.data());
      const SE3d T_t = preintPose(q, cfg_.inertial.gravity_w, a.pose(), worldVelocity(a), bias);
      W = observationWhitening(proj_, T_t, p_w, o.xn, o.W, preintPoseCovariance(q));
    }
    if (whitening) *whitening = W;
    const Vec3& g = cfg_.inertial.gravity_w;
    const bool bias_block =
        cfg_.gp_imu.visual_bias_jacobian ||
        toSeconds(o.t_ns - start_ns_) < cfg_.gp_imu.visual_bias_jacobian_start_s;
    if (bias_block)
      return {new PreintProjectionFactor(proj_, q, g, o.xn, W), nullptr,
              {a.T.data(), a.vel.data(), a.bias.data(), l.x.data()}};
    return {new PreintProjectionFactorFixedBias(proj_, q, g, o.xn, a.bias.data(), W), nullptr,
            {a.T.data(), a.vel.data(), l.x.data()}};
  }
  SE3d poseAt(const Interval& iv, const Knot& a, const Knot& b, Timestamp t) const override {
    if (t == iv.t1_ns) return b.pose();
    const auto& d = static_cast<const GpData&>(*iv.data);
    Vec6 bias = Eigen::Map<const Vec6>(a.bias.data());
    return preintPose(d.gp.query(t), cfg_.inertial.gravity_w, a.pose(), worldVelocity(a), bias);
  }

 private:
  static GpPreintConfig gpConfig(const BackendConfig& cfg) {
    GpPreintConfig g = cfg.gp_imu.preint;
    g.noise = cfg.inertial.preintegration.noise;
    return g;
  }
  BackendConfig cfg_;
  ProjectionModel proj_;
  mutable GpPreintegrator gp_;  // keeps the layout cache; not thread-safe
};

}  // namespace

std::unique_ptr<FusionModel> makeFusionModel(const BackendConfig& cfg,
                                             const ProjectionModel& projection) {
  switch (cfg.method) {
    case Method::CtImu:
      return std::make_unique<CtImuModel>(cfg, projection);
    case Method::GpImu:
      return std::make_unique<GpImuModel>(cfg, projection);
  }
  throw std::invalid_argument("unknown back-end method");
}

}  // namespace gpeio::backend

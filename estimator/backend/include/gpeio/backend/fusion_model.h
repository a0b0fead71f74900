// The two interchangeable fusion modules of the back-end. The estimator core (window,
// landmarks, solver, marginalization) is shared; a FusionModel says how the motion between
// two knots is constrained and how the body pose at an observation's own time is obtained:
//   * CT-IMU: knots {T_w_b, varpi_b (6), bias}; WNOA GP prior + discrete preintegration
//     between knots; pose at t by WNOA GP interpolation of the two neighbouring knots.
//   * GP-IMU: knots {T_w_b, v_w (3), bias}; GP (UGPM-style) preintegration between knots;
//     pose at t from the earlier knot and the GP preintegration queried at t.
#pragma once

#include <memory>

#include "gpeio/backend/backend_config.h"
#include "gpeio/backend/projection.h"
#include "gpeio/backend/window_types.h"

namespace gpeio::backend {

/// Time-sorted IMU samples kept by the estimator (trimmed as the window slides).
using ImuBuffer = std::vector<ImuSample>;

class FusionModel {
 public:
  virtual ~FusionModel() = default;
  virtual Method method() const = 0;
  virtual int velocitySize() const = 0;

  /// IMU time needed beyond an interval's end before it can be prepared (GP overlap).
  virtual Timestamp imuMarginNs() const = 0;

  /// Sets a knot's velocity block from a world velocity and a body angular rate.
  virtual void setVelocity(Knot& k, const Vec3& v_w, const Vec3& omega_b) const = 0;
  virtual Vec3 worldVelocity(const Knot& k) const = 0;

  /// Builds the interval's data (preintegration etc.) from the IMU, linearised at a's bias.
  virtual void prepareInterval(Interval& iv, const ImuBuffer& imu, const Knot& a) const = 0;
  /// Predicts knot b's pose and velocity from a through the interval (biases copied).
  virtual void predict(const Interval& iv, const Knot& a, Knot& b) const = 0;
  /// Motion factors between a and b.
  virtual std::vector<FactorSpec> motionFactors(const Interval& iv, Knot& a, Knot& b) const = 0;
  /// Projection factor of one observation at t in [a.t, b.t] of landmark l (block l.x, of
  /// which it reads p_w), whose current world point is p_w. `whitening` (if given) receives the
  /// 2x2 whitening the factor applies to the projection residual (o.W and the pose's
  /// uncertainty).
  virtual FactorSpec projectionFactor(const Interval& iv, Knot& a, Knot& b, Landmark& l,
                                      const Observation& o, const Vec3& p_w,
                                      Eigen::Matrix2d* whitening = nullptr) const = 0;
  /// Body pose at t in [a.t, b.t] with the current estimates.
  virtual SE3d poseAt(const Interval& iv, const Knot& a, const Knot& b, Timestamp t) const = 0;

  /// The time of the window's first knot after the latest (re)start.
  void setStartTime(Timestamp t0_ns) { start_ns_ = t0_ns; }

 protected:
  Timestamp start_ns_ = 0;
};

std::unique_ptr<FusionModel> makeFusionModel(const BackendConfig& cfg,
                                             const ProjectionModel& projection);

}  // namespace gpeio::backend

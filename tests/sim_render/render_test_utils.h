// Shared helpers of the renderer tests: cameras, asset paths, plane poses, ray casting.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gpeio/sim/renderer.h"
#include "test_support.h"

namespace gpeio::sim::testing {

/// The ECD DAVIS240C intrinsics (calib.txt of the dataset), with or without its radtan.
inline CameraModel ecdCamera(bool distorted) {
  CameraModel c = gpeio::test::ecdDavis240();
  if (!distorted) {
    c.distortion = Distortion::None;
    c.dist = {};
  }
  return c;
}

inline std::string asset(const std::string& name) {
  return gpeio::test::sourceDir() + "/scenes/assets/" + name;
}

/// Rotation taking the plane asset (x right, y up, normal +z) to face a camera at the origin
/// looking along +z (x right, y down): texture upright, normal towards the camera.
inline SO3d facingCamera() {
  Eigen::Matrix3d R = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return SO3d(Eigen::Quaterniond(R));
}

/// Camera-frame ray through pixel uv hits the plane instance (z_m = 0 of T_w_m, camera at
/// T_w_c): returns the plane point in (unscaled) model coordinates and the camera z.
inline bool castToPlane(const CameraModel& cam, const SE3d& T_w_c, const MeshInstance& inst,
                        const Eigen::Vector2d& uv, Eigen::Vector3d* p_m, double* z_c) {
  const Vec3 b_c = cam.unprojectBearing(uv);
  const SE3d T_m_c = inst.T_w_m.inverse() * T_w_c;
  const Vec3 o = T_m_c.translation(), d = T_m_c.rotationMatrix() * b_c;
  if (std::abs(d.z()) < 1e-12) return false;
  const double t = -o.z() / d.z();
  if (t <= 0) return false;
  *p_m = (o + t * d) / inst.scale;
  *z_c = t * b_c.z();
  return true;
}

}  // namespace gpeio::sim::testing

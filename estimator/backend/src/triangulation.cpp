#include "gpeio/backend/triangulation.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>

namespace gpeio::backend {

double maxRayAngleDeg(const std::vector<Vec3>& unit_dirs) {
  double max_cos = 1.0;
  for (size_t i = 1; i < unit_dirs.size(); ++i) {
    max_cos = std::min(max_cos, unit_dirs[0].dot(unit_dirs[i]));
    max_cos = std::min(max_cos, unit_dirs.back().dot(unit_dirs[i - 1]));
  }
  return std::acos(std::clamp(max_cos, -1.0, 1.0)) * 180.0 / M_PI;
}

std::optional<TriangulationResult> triangulate(const std::vector<RayObservation>& obs,
                                               const TriangulationConfig& cfg,
                                               std::string* why) {
  auto fail = [&](const char* reason) -> std::optional<TriangulationResult> {
    if (why) *why = reason;
    return std::nullopt;
  };
  if (obs.size() < 2) return fail("fewer than two observations");
  // Linear: sum_i (I - d_i d_i^T)(p - c_i) = 0.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  std::vector<Vec3> dirs;
  dirs.reserve(obs.size());
  for (const RayObservation& o : obs) {
    const Vec3 d = (o.T_w_c.so3() * Vec3(o.xn.x(), o.xn.y(), 1.0)).normalized();
    dirs.push_back(d);
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += P;
    b += P * o.T_w_c.translation();
  }
  const double parallax_deg = maxRayAngleDeg(dirs);
  if (parallax_deg < cfg.min_parallax_deg) return fail("insufficient parallax");
  Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success) return fail("degenerate ray geometry");
  Vec3 p = ldlt.solve(b);
  if (!p.allFinite()) return fail("non-finite point");

  // Gauss-Newton on normalised reprojection errors.
  for (int it = 0; it < cfg.gauss_newton_iterations; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const RayObservation& o : obs) {
      const Vec3 pc = o.T_w_c.inverse() * p;
      if (pc.z() < 1e-6) return fail("point behind a camera");
      const double iz = 1.0 / pc.z();
      const Eigen::Vector2d r(pc.x() * iz - o.xn.x(), pc.y() * iz - o.xn.y());
      Eigen::Matrix<double, 2, 3> J;
      J << iz, 0, -pc.x() * iz * iz, 0, iz, -pc.y() * iz * iz;
      const Eigen::Matrix<double, 2, 3> Jw = J * o.T_w_c.rotationMatrix().transpose();
      H += Jw.transpose() * Jw;
      g += Jw.transpose() * r;
    }
    const Vec3 dp = -H.ldlt().solve(g);
    if (!dp.allFinite()) return fail("non-finite refinement");
    p += dp;
    if (dp.norm() < 1e-10 * (1.0 + p.norm())) break;
  }
  double sse = 0;
  for (const RayObservation& o : obs) {
    const Vec3 pc = o.T_w_c.inverse() * p;
    if (pc.z() < cfg.min_depth_m || pc.z() > cfg.max_depth_m) return fail("depth out of range");
    const Eigen::Vector2d r(pc.x() / pc.z() - o.xn.x(), pc.y() / pc.z() - o.xn.y());
    sse += r.squaredNorm();
  }
  const double rms_px = std::sqrt(sse / obs.size()) * cfg.focal_px;
  if (rms_px > cfg.max_rms_px) return fail("reprojection error too large");
  return TriangulationResult{p, parallax_deg, rms_px};
}

}  // namespace gpeio::backend

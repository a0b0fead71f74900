// Multi-view triangulation of a world point from bearing observations at arbitrary times.
// Each observation gives a camera pose T_w_c (interpolated at the observation's own time)
// and a normalised image point (x/z, y/z). The point minimises the sum of squared
// perpendicular distances to the rays (linear, closed form), then is refined by Gauss-Newton
// on the normalised reprojection error. Checks: positive depth in every view, parallax angle
// between the most separated rays, and the RMS reprojection error.
#pragma once

#include <optional>
#include <vector>

#include "gpeio/core/se3.h"

namespace gpeio::backend {

/// The gates with a --set key are documented once, in the settings table (backend_settings.cpp,
/// `gpeio settings`: min_parallax_deg, triangulation_max_rms_px, _min_depth_m, _max_depth_m,
/// _gauss_newton_iterations).
struct TriangulationConfig {
  double min_parallax_deg = 1.0;
  double max_rms_px = 2.0;
  double focal_px = 200.0;  ///< converts normalised residuals to pixels (the estimator sets it)
  double min_depth_m = 0.05;
  double max_depth_m = 100.0;
  int gauss_newton_iterations = 5;
};

struct RayObservation {
  SE3d T_w_c;
  Eigen::Vector2d xn;  ///< normalised coordinates
};

struct TriangulationResult {
  Vec3 p_w;
  double parallax_deg = 0;
  double rms_px = 0;
};

/// Largest angle (deg) between unit rays, taken as the first and the last ray against all the
/// others (cheap and sufficient for a parallax check); 0 for fewer than two rays.
double maxRayAngleDeg(const std::vector<Vec3>& unit_dirs);

/// Returns the point, or std::nullopt when a check fails; `why` receives the reason.
std::optional<TriangulationResult> triangulate(const std::vector<RayObservation>& obs,
                                               const TriangulationConfig& cfg,
                                               std::string* why = nullptr);

}  // namespace gpeio::backend

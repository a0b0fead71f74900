#include "gpeio/backend/backend_config.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace gpeio::backend {

const char* methodName(Method m) { return m == Method::CtImu ? "ct-imu" : "gp-imu"; }

Method methodFromName(const std::string& name) {
  if (name == "ct-imu") return Method::CtImu;
  if (name == "gp-imu") return Method::GpImu;
  throw std::invalid_argument("unknown method '" + name + "' (expected ct-imu or gp-imu)");
}

namespace {
int knotsIn(double seconds, Timestamp knot_dt_ns) {
  return static_cast<int>(std::llround(seconds * 1e9 / static_cast<double>(knot_dt_ns)));
}
}  // namespace

int BackendConfig::initKnots() const { return knotsIn(init_window_s, knot_dt_ns); }
int BackendConfig::initMaxKnots() const {
  return std::max(initKnots(), knotsIn(init_max_window_s, knot_dt_ns));
}

void BackendConfig::validate() const {
  auto bad = [](const std::string& field, const std::string& why) {
    throw std::invalid_argument("back-end config: " + field + " " + why);
  };
  if (knot_dt_ns <= 0) bad("knot_dt_ns", "must be > 0");
  if (window_knots < 3) bad("window_knots", "must be >= 3");
  if (solve_every_knots < 1 || solve_every_knots >= window_knots)
    bad("solve_every_knots", "must be >= 1 and below window_knots");
  if (prior_rows_per_factor < 1) bad("prior_rows_per_factor", "must be >= 1");
  if (!(pixel_sigma > 0)) bad("pixel_sigma", "must be > 0");
  if (!(huber_px > 0)) bad("huber_px", "must be > 0");
  if (!(gp_visual_bias_jacobian_start_s >= 0))
    bad("gp_visual_bias_jacobian_start_s", "must be >= 0");
  if (max_obs_per_interval < 1) bad("max_obs_per_interval", "must be >= 1");
  if (!(ct_interp_uncertainty >= 0 && ct_interp_uncertainty <= 1e6))
    bad("ct_interp_uncertainty", "must be in [0, 1e6] (0: off, 1: the WNOA posterior)");
  if (marginalize_obs_horizon_knots < 0) bad("marginalize_obs_horizon_knots", "must be >= 0");
  if (fej < 0 || fej > 2) bad("fej", "must be 0, 1 or 2");
  if (!(marginalize_min_parallax_deg >= 0 && marginalize_min_parallax_deg < 180))
    bad("marginalize_min_parallax_deg", "must be in [0, 180)");
  if (low_parallax_into_prior && !(marginalize_min_parallax_deg > 0))
    bad("low_parallax_into_prior", "needs marginalize_min_parallax_deg > 0");
  if (landmark_truth_init && init_mode != InitMode::GroundTruth)
    bad("landmark_truth_init", "needs the ground-truth initialisation (the truth's world frame)");
  if (!(chi2_gate > 0)) bad("chi2_gate", "must be > 0");
  if (min_track_obs < 2) bad("min_track_obs", "must be >= 2");
  if (max_iterations < 1) bad("max_iterations", "must be >= 1");
  if (!(function_tolerance > 0 && function_tolerance < 1)) bad("function_tolerance", "must be in (0, 1)");
  if (!(absolute_cost_tolerance >= 0)) bad("absolute_cost_tolerance", "must be >= 0");
  if (!(init_sigma_ba > 0)) bad("init_sigma_ba", "must be > 0");
  if (!(init_sigma_position > 0)) bad("init_sigma_position", "must be > 0");
  if (!(init_sigma_yaw > 0)) bad("init_sigma_yaw", "must be > 0");
  if (!(static_sigma_accel >= 0)) bad("static_sigma_accel", "must be >= 0");
  // Ceres refuses a solve whose initial region exceeds its max_trust_region_radius (1e16).
  if (!(initial_trust_region_radius > 0 && initial_trust_region_radius <= 1e16))
    bad("initial_trust_region_radius", "must be in (0, 1e16] (Ceres' max_trust_region_radius)");
  if (!(max_imu_gap_s > 0 && max_imu_gap_s <= 10)) bad("max_imu_gap_s", "must be in (0, 10] s");
  if (!(imu_gap_sigma_accel > 0 && imu_gap_sigma_accel <= 1e3))
    bad("imu_gap_sigma_accel", "must be in (0, 1000] m/s^2");
  if (!(imu_gap_sigma_rate > 0 && imu_gap_sigma_rate <= 1e2))
    bad("imu_gap_sigma_rate", "must be in (0, 100] rad/s");
  if (!(restart_backoff_window_s >= 0 && restart_backoff_window_s <= 1e3))
    bad("restart_backoff_window_s", "must be in [0, 1000] s");
  if (!(restart_backoff_max_s > 0 && restart_backoff_max_s <= 1e3))
    bad("restart_backoff_max_s", "must be in (0, 1000] s");
  if (max_iterations_after_gating < 0) bad("max_iterations_after_gating", "must be >= 0");
  if (!(init_window_s > 0) || init_window_s > 1e3 || initKnots() < 2)
    bad("init_window_s", "must cover at least 2 knots and be at most 1000 s");
  if (!(init_max_window_s >= init_window_s) || init_max_window_s > 1e3)
    bad("init_max_window_s", "must be >= init_window_s and at most 1000 s");
  if (!(calib.camera.fx > 0 && calib.camera.fy > 0)) bad("calib.camera", "has no valid focal length");
  if (!(inertial.preintegration.noise.rate_hz > 0)) bad("inertial noise rate_hz", "must be > 0");
  if (!(inertial.wnoa.adaptive.window_s > 0)) bad("inertial.wnoa.adaptive.window_s", "must be > 0");
  if (const auto& q = inertial.wnoa.adaptive; !(q.lag_s >= 0 && q.lag_s < q.window_s))
    bad("inertial.wnoa.adaptive.lag_s", "must be >= 0 (0: the knot spacing) and below window_s");
  {
    const Mat6& Q = inertial.wnoa.Qc;
    if (!Q.allFinite() || !Q.isApprox(Q.transpose()) ||
        Eigen::LLT<Mat6>(Q).info() != Eigen::Success)
      bad("inertial.wnoa.Qc", "must be symmetric positive definite (qc_scale, qc_rotation_scale > 0)");
  }
  if (!(inertial.wnoa.adaptive.scale >= 0)) bad("inertial.wnoa.adaptive.scale", "must be >= 0");
  if (inertial.wnoa.gyro_rate_half_window_ns < 0)
    bad("inertial.wnoa.gyro_rate_half_window_ns", "must be >= 0");
}

}  // namespace gpeio::backend

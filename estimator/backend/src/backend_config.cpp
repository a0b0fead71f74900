#include "gpeio/backend/backend_config.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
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

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw std::invalid_argument("back-end config: " + field + " " + why);
}

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

/// Requires lo <= v <= hi (lo < v when lo_open), which also refuses NaN and, with finite
/// bounds, inf; the error names the field, the value and the allowed range.
void inRange(const char* field, double v, double lo, double hi, bool lo_open = false) {
  if (lo_open ? v > lo && v <= hi : v >= lo && v <= hi) return;
  bad(field, "= " + num(v) + " is out of range (allowed: " + (lo_open ? "(" : "[") + num(lo) +
                 ", " + num(hi) + "])");
}

/// Finite and > 0 (standard deviations, rates, thresholds).
void positive(const char* field, double v) { inRange(field, v, 0, 1e12, true); }
/// Finite and >= 0.
void nonNegative(const char* field, double v) { inRange(field, v, 0, 1e12); }

}  // namespace

void BackendConfig::validate() const {
  if (knot_dt_ns <= 0 || knot_dt_ns > 10 * kSToNs)
    bad("knot_dt_ns", "= " + std::to_string(knot_dt_ns) + " must be > 0 and at most 10 s");
  if (window_knots < 3 || window_knots > 100000) bad("window_knots", "must be in [3, 100000]");
  if (solve_every_knots < 1 || solve_every_knots >= window_knots)
    bad("solve_every_knots", "must be >= 1 and below window_knots");
  inRange("prior_rows_per_factor", prior_rows_per_factor, 1, 1e6);
  positive("pixel_sigma", pixel_sigma);
  positive("huber_px", huber_px);
  if (!(gp_visual_bias_jacobian_start_s >= 0) || !std::isfinite(gp_visual_bias_jacobian_start_s))
    bad("gp_visual_bias_jacobian_start_s", "must be >= 0 and finite");
  inRange("max_obs_per_interval", max_obs_per_interval, 1, 1e6);
  if (!(ct_interp_uncertainty >= 0 && ct_interp_uncertainty <= 1e6))
    bad("ct_interp_uncertainty", "must be in [0, 1e6] (0: off, 1: the WNOA posterior)");
  if (landmark_truth_init && init_mode != InitMode::GroundTruth)
    bad("landmark_truth_init", "needs the ground-truth initialisation (the truth's world frame)");
  positive("chi2_gate", chi2_gate);
  inRange("max_outliers_per_track", max_outliers_per_track, 0, 1e9);
  inRange("triangulation.min_parallax_deg", triangulation.min_parallax_deg, 0, 180);
  positive("triangulation.max_rms_px", triangulation.max_rms_px);
  positive("triangulation.focal_px", triangulation.focal_px);
  positive("triangulation.min_depth_m", triangulation.min_depth_m);
  if (!(triangulation.max_depth_m > triangulation.min_depth_m) || !std::isfinite(triangulation.max_depth_m))
    bad("triangulation.max_depth_m", "must be finite and above triangulation.min_depth_m");
  inRange("triangulation.gauss_newton_iterations", triangulation.gauss_newton_iterations, 0, 1000);
  if (min_track_obs < 2) bad("min_track_obs", "must be >= 2");
  inRange("max_landmarks", max_landmarks, 0, 1e6);
  inRange("max_iterations", max_iterations, 1, 1e6);
  if (!(function_tolerance > 0 && function_tolerance < 1)) bad("function_tolerance", "must be in (0, 1)");
  // Ceres refuses a solve whose initial region exceeds its max_trust_region_radius (1e16).
  if (!(initial_trust_region_radius > 0 && initial_trust_region_radius <= 1e16))
    bad("initial_trust_region_radius", "must be in (0, 1e16] (Ceres' max_trust_region_radius)");
  inRange("max_imu_gap_s", max_imu_gap_s, 0, 10, true);
  inRange("imu_gap_sigma_accel", imu_gap_sigma_accel, 0, 1e3, true);
  inRange("imu_gap_sigma_rate", imu_gap_sigma_rate, 0, 1e2, true);
  inRange("restart_backoff_window_s", restart_backoff_window_s, 0, 1e3);
  inRange("restart_backoff_max_s", restart_backoff_max_s, 0, 1e3, true);
  positive("max_solver_time_s", max_solver_time_s);
  // Ceres refuses every solve with num_threads < 1 (0 iterations, no error).
  inRange("num_threads", num_threads, 1, 256);
  if (!(init_window_s > 0) || init_window_s > 1e3 || initKnots() < 2)
    bad("init_window_s", "must cover at least 2 knots and be at most 1000 s");
  if (!(init_max_window_s >= init_window_s) || init_max_window_s > 1e3)
    bad("init_max_window_s", "must be >= init_window_s and at most 1000 s");
  positive("static_gyro_std", static_gyro_std);
  positive("static_accel_std", static_accel_std);
  nonNegative("static_max_flow_px", static_max_flow_px);
  nonNegative("static_sigma_accel", static_sigma_accel);
  nonNegative("init_min_median_depth_m", init_min_median_depth_m);
  positive("max_speed", max_speed);
  positive("max_bias_accel", max_bias_accel);
  positive("max_bias_gyro", max_bias_gyro);
  inRange("min_landmarks", min_landmarks, 0, 1e6);
  positive("vision_lost_s", vision_lost_s);
  if (warm_restart < -1 || warm_restart > 1) bad("warm_restart", "must be -1, 0 or 1");
  nonNegative("warm_max_gap_s", warm_max_gap_s);
  nonNegative("warm_min_interval_s", warm_min_interval_s);
  positive("warm_sigma_tilt", warm_sigma_tilt);
  positive("warm_sigma_velocity", warm_sigma_velocity);
  positive("warm_sigma_bg", warm_sigma_bg);
  positive("init_sigma_position", init_sigma_position);
  positive("init_sigma_yaw", init_sigma_yaw);
  positive("init_sigma_omega", init_sigma_omega);
  positive("init_sigma_ba", init_sigma_ba);
  positive("init_sigma_tilt_moving", init_sigma_tilt_moving);
  {
    const CameraModel& c = calib.camera;
    if (!(c.fx > 0 && c.fy > 0) || !std::isfinite(c.fx) || !std::isfinite(c.fy))
      bad("calib.camera", "has no valid focal length");
    if (!std::isfinite(c.cx) || !std::isfinite(c.cy)) bad("calib.camera", "principal point must be finite");
    for (double d : c.dist)
      if (!std::isfinite(d)) bad("calib.camera", "distortion coefficients must be finite");
    if (!calib.T_b_c.matrix().allFinite()) bad("calib.T_b_c", "must be finite");
    inRange("calib.time_shift_s", calib.time_shift_s, -1e3, 1e3);
  }
  {
    const ImuNoise& n = inertial.preintegration.noise;
    if (!(n.rate_hz > 0) || !std::isfinite(n.rate_hz)) bad("inertial noise rate_hz", "must be > 0");
    positive("inertial noise accel_noise_density", n.accel_noise_density);
    positive("inertial noise accel_random_walk", n.accel_random_walk);
    positive("inertial noise gyro_noise_density", n.gyro_noise_density);
    positive("inertial noise gyro_random_walk", n.gyro_random_walk);
  }
  if (!inertial.gravity_w.allFinite() || inertial.gravity_w.norm() > 1e3)
    bad("inertial.gravity_w", "must be finite and at most 1000 m/s^2");
  if (!(inertial.wnoa.adaptive.window_s > 0) || !std::isfinite(inertial.wnoa.adaptive.window_s))
    bad("inertial.wnoa.adaptive.window_s", "must be > 0");
  if (const auto& q = inertial.wnoa.adaptive; !(q.lag_s >= 0 && q.lag_s < q.window_s))
    bad("inertial.wnoa.adaptive.lag_s", "must be >= 0 (0: the knot spacing) and below window_s");
  {
    const Mat6& Q = inertial.wnoa.Qc;
    if (!Q.allFinite() || !Q.isApprox(Q.transpose()) ||
        Eigen::LLT<Mat6>(Q).info() != Eigen::Success)
      bad("inertial.wnoa.Qc", "must be symmetric positive definite (qc_scale, qc_rotation_scale > 0)");
  }
  nonNegative("inertial.wnoa.adaptive.scale", inertial.wnoa.adaptive.scale);
  positive("gp.state_freq_hz", gp.state_freq_hz);
  positive("gp.lengthscale_factor", gp.lengthscale_factor);
  inRange("gp.overlap_states", gp.overlap_states, 2, 1e6);
  inRange("gp.max_iterations", gp.max_iterations, 1, 1e6);
  positive("gp.tolerance_rad", gp.tolerance_rad);
  nonNegative("gp.prior_weight", gp.prior_weight);
  nonNegative("gp.jitter", gp.jitter);
  inRange("gp.cache_capacity", gp.cache_capacity, 1, 1e6);
}

}  // namespace gpeio::backend

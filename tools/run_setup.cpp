// See run_setup.h.
#include "run_setup.h"

#include <cmath>
#include <stdexcept>

namespace gpeio::tools {

#if GPEIO_HAVE_BACKEND
const std::map<std::string, std::string>& overrideKeys() {
  static const std::map<std::string, std::string> keys = {
      {"qc_scale", "multiply the WNOA power spectral density Qc (default 0.05 I; the floor when adaptive)"},
      {"qc_rotation_scale", "multiply only the angular-rate block of the WNOA Qc (default 1)"},
      {"qc_adaptive", "CT-IMU: 1 = each WNOA prior's Qc is max(Qc, the twist's PSD from the IMU), 0 = fixed Qc, the paper's (default 1)"},
      {"qc_adaptive_scale", "CT-IMU: multiply the adaptive Qc's empirical PSD before the floor (default 1)"},
      {"qc_adaptive_lag_s", "CT-IMU: lag of the adaptive Qc's twist differences in seconds, 0 = the knot spacing (default 0.01)"},
      {"qc_adaptive_window_s", "CT-IMU: IMU history of the adaptive Qc in seconds (default 0.25)"},
      {"window_knots", "knots in the sliding window (default 40)"},
      {"init_window_s", "seconds of data the initialiser uses (default 1)"},
      {"init_max_window_s", "seconds the initialiser grows to while the scale is unobservable (default 5)"},
      {"knot_dt_s", "state grid spacing in seconds (default 0.05)"},
      {"pixel_sigma", "observation noise in pixels (default 0.5)"},
      {"huber_px", "Huber threshold in pixel standard deviations (default 1.5)"},
      {"ct_interp_uncertainty", "CT-IMU: scale of the WNOA interpolation's covariance at the observation time added to the projection noise; 1 = the GP posterior, 0 = pixel noise only (default 1)"},
      {"ct_interp_shared", "CT-IMU: 1 = a landmark's k observations in one interval each get k times the interpolation covariance (one shared error), 0 = each P (default 1)"},
      {"whiten_distortion", "1 = pixel noise isotropic in the distorted image (default); 0 = f/sigma on the undistorted plane"},
      {"max_iterations", "cap on solver iterations per solve (default 30)"},
      {"function_tolerance", "relative cost change that ends a solve (default 1e-4)"},
      {"initial_trust_region_radius", "Levenberg-Marquardt initial trust region (default 1e8; Ceres: 1e4)"},
      {"landmark_truth_init", "diagnosis only, with gpeio run --landmark-truth: 1 = a triangulated landmark starts at its true point (default 0)"},
      {"max_obs_per_interval", "observations kept per feature and grid interval (default 3)"},
      {"imu_noise_scale", "multiply all four IMU noise densities the estimator assumes"},
      {"chi2_gate", "chi-square gate on whitened 2-D residuals (default 9.21)"},
      {"num_threads", "Ceres threads (default 1)"},
      {"min_parallax_deg", "triangulation: smallest ray angle accepted (default 1)"},
      {"linear_solver", "dense_schur, sparse_schur or iterative_schur (default dense_schur)"},
      {"dense_linear_algebra", "dense factorisations (Ceres and marginalization): lapack or eigen (default lapack)"},
      {"prior_rows_per_factor", "marginalization prior split into factors of at least this many rows (default 90)"},
      {"solve_every_knots", "solve the window once every this many new knots (default 4)"},
      {"gp_visual_bias_jacobian_start_s", "GP-IMU: projection factors optimise the knot bias for this many seconds after each (re)start (default 3)"},
      {"gp_visual_bias_jacobian", "GP-IMU: 1 = projection factors also optimise the knot bias (default 0)"},
      {"warm_restart", "after vision loss, 1 = continue from the last state, 0 = initialise anew, -1 = 1 for GP-IMU and 0 for CT-IMU (default -1)"},
      {"init_sigma_tilt_moving", "roll/pitch prior sigma after a moving start, rad (default 0.05)"},
      {"init_sigma_ba", "first-knot accelerometer-bias prior sigma, m/s^2 (default 0.2)"},
      {"init_sigma_position", "first-knot position prior sigma (the gauge), m (default 1e-5)"},
      {"init_sigma_yaw", "first-knot yaw prior sigma (the gauge), rad (default 1e-5)"},
      {"static_sigma_accel", "static start: sigma of R^T g + b_a from the mean specific force, m/s^2; 0 = independent tilt and bias priors (default 0.02)"},
      {"max_landmarks", "landmarks optimised in the window at once, 0 = no cap (default 80)"},
      {"min_track_obs", "observations before a landmark is triangulated (default 4)"},
  };
  return keys;
}

namespace {
double parseNumber(const std::string& key, const std::string& value) {
  try {
    size_t used = 0;
    const double x = std::stod(value, &used);
    if (used != value.size() || !std::isfinite(x)) throw std::invalid_argument("");
    return x;
  } catch (const std::exception&) {
    throw std::invalid_argument("--set " + key + ": '" + value + "' is not a finite number");
  }
}
int parseInt(const std::string& key, const std::string& value) {
  const double x = parseNumber(key, value);
  if (x != std::floor(x)) throw std::invalid_argument("--set " + key + ": '" + value + "' is not an integer");
  // The cast of a value outside int is undefined: refuse it here, the range checks follow.
  if (std::abs(x) > 2147483647.0)
    throw std::invalid_argument("--set " + key + ": '" + value + "' is outside the int range");
  return static_cast<int>(x);
}
}  // namespace

void applyOverride(backend::BackendConfig& cfg, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--set '" + assignment + "': expected key=value");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  if (!overrideKeys().count(key)) {
    std::string known;
    for (const auto& [k, _] : overrideKeys()) known += " " + k;
    throw std::invalid_argument("--set: unknown key '" + key + "' (known:" + known + ")");
  }
  if (key == "qc_scale") cfg.inertial.wnoa.Qc *= parseNumber(key, value);
  else if (key == "qc_rotation_scale")
    cfg.inertial.wnoa.Qc.bottomRightCorner<3, 3>() *= parseNumber(key, value);
  else if (key == "qc_adaptive") cfg.inertial.wnoa.adaptive.enabled = parseInt(key, value) != 0;
  else if (key == "qc_adaptive_scale") cfg.inertial.wnoa.adaptive.scale = parseNumber(key, value);
  else if (key == "qc_adaptive_lag_s") cfg.inertial.wnoa.adaptive.lag_s = parseNumber(key, value);
  else if (key == "qc_adaptive_window_s") cfg.inertial.wnoa.adaptive.window_s = parseNumber(key, value);
  else if (key == "window_knots") cfg.window_knots = parseInt(key, value);
  else if (key == "init_window_s") cfg.init_window_s = parseNumber(key, value);
  else if (key == "init_max_window_s") cfg.init_max_window_s = parseNumber(key, value);
  else if (key == "knot_dt_s") cfg.knot_dt_ns = fromSecondsChecked(parseNumber(key, value), "--set knot_dt_s");
  else if (key == "pixel_sigma") cfg.pixel_sigma = parseNumber(key, value);
  else if (key == "huber_px") cfg.huber_px = parseNumber(key, value);
  else if (key == "whiten_distortion") cfg.whiten_distortion = parseInt(key, value) != 0;
  else if (key == "ct_interp_shared") cfg.ct_interp_shared = parseInt(key, value) != 0;
  else if (key == "ct_interp_uncertainty") cfg.ct_interp_uncertainty = parseNumber(key, value);
  else if (key == "max_iterations") cfg.max_iterations = parseInt(key, value);
  else if (key == "function_tolerance") cfg.function_tolerance = parseNumber(key, value);
  else if (key == "initial_trust_region_radius")
    cfg.initial_trust_region_radius = parseNumber(key, value);
  else if (key == "max_obs_per_interval") cfg.max_obs_per_interval = parseInt(key, value);
  else if (key == "landmark_truth_init") cfg.landmark_truth_init = parseInt(key, value) != 0;
  else if (key == "chi2_gate") cfg.chi2_gate = parseNumber(key, value);
  else if (key == "num_threads") cfg.num_threads = parseInt(key, value);
  else if (key == "min_parallax_deg") cfg.triangulation.min_parallax_deg = parseNumber(key, value);
  else if (key == "linear_solver") {
    if (value == "dense_schur") cfg.linear_solver = ceres::DENSE_SCHUR;
    else if (value == "sparse_schur") cfg.linear_solver = ceres::SPARSE_SCHUR;
    else if (value == "iterative_schur") cfg.linear_solver = ceres::ITERATIVE_SCHUR;
    else
      throw std::invalid_argument("--set linear_solver=" + value +
                                  ": expected dense_schur, sparse_schur or iterative_schur");
  }
  else if (key == "dense_linear_algebra") {
    if (value == "eigen") cfg.dense_linear_algebra = ceres::EIGEN;
    else if (value == "lapack") cfg.dense_linear_algebra = ceres::LAPACK;
    else throw std::invalid_argument("--set dense_linear_algebra=" + value + ": expected eigen or lapack");
  }
  else if (key == "prior_rows_per_factor") cfg.prior_rows_per_factor = parseInt(key, value);
  else if (key == "solve_every_knots") cfg.solve_every_knots = parseInt(key, value);
  else if (key == "gp_visual_bias_jacobian") cfg.gp_visual_bias_jacobian = parseInt(key, value) != 0;
  else if (key == "gp_visual_bias_jacobian_start_s") cfg.gp_visual_bias_jacobian_start_s = parseNumber(key, value);
  else if (key == "warm_restart") {
    cfg.warm_restart = parseInt(key, value);
    if (cfg.warm_restart < -1 || cfg.warm_restart > 1)
      throw std::invalid_argument("--set warm_restart: expected -1, 0 or 1, got '" + value + "'");
  }
  else if (key == "init_sigma_tilt_moving") cfg.init_sigma_tilt_moving = parseNumber(key, value);
  else if (key == "init_sigma_ba") cfg.init_sigma_ba = parseNumber(key, value);
  else if (key == "init_sigma_position") cfg.init_sigma_position = parseNumber(key, value);
  else if (key == "init_sigma_yaw") cfg.init_sigma_yaw = parseNumber(key, value);
  else if (key == "static_sigma_accel") cfg.static_sigma_accel = parseNumber(key, value);
  else if (key == "max_landmarks") cfg.max_landmarks = parseInt(key, value);
  else if (key == "min_track_obs") cfg.min_track_obs = parseInt(key, value);
  else if (key == "imu_noise_scale") {
    const double f = parseNumber(key, value);
    ImuNoise& n = cfg.inertial.preintegration.noise;
    n.accel_noise_density *= f;
    n.accel_random_walk *= f;
    n.gyro_noise_density *= f;
    n.gyro_random_walk *= f;
  }
}
#endif

}  // namespace gpeio::tools

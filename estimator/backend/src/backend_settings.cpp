#include "gpeio/backend/backend_settings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace gpeio::backend {

namespace {

/// The shortest text that reads back as exactly v (integers in full, exponents as 1e-05 -> 1e-5).
std::string numText(double v) {
  char buf[40];
  if (v == std::floor(v) && std::abs(v) < 1e6) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string t = buf;
  if (const auto e = t.find('e'); e != std::string::npos) {
    std::string mant = t.substr(0, e), ex = t.substr(e + 1);
    const bool neg = ex[0] == '-';
    ex = ex.substr(ex[0] == '-' || ex[0] == '+' ? 1 : 0);
    ex.erase(0, std::min(ex.find_first_not_of('0'), ex.size() - 1));
    t = mant + "e" + (neg ? "-" : "") + ex;
  }
  return t;
}

[[noreturn]] void badValue(const std::string& key, const std::string& value, const std::string& what) {
  throw std::invalid_argument("setting " + key + ": '" + value + "' " + what);
}

double parseNumber(const std::string& key, const std::string& value) {
  try {
    size_t used = 0;
    const double x = std::stod(value, &used);
    if (used == value.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  badValue(key, value, "is not a finite number");
}

int parseInt(const std::string& key, const std::string& value) {
  const double x = parseNumber(key, value);
  if (x != std::floor(x)) badValue(key, value, "is not an integer");
  // The cast of a value outside int is undefined: refuse it here, the range checks follow.
  if (std::abs(x) > 2147483647.0) badValue(key, value, "is outside the int range");
  return static_cast<int>(x);
}

bool parseBool(const std::string& key, const std::string& value) {
  if (value == "0") return false;
  if (value == "1") return true;
  badValue(key, value, "is not 0 or 1");
}

/// An interval [lo, hi] (either end open); NaN is never inside, nor inf with finite bounds.
struct Bounds {
  double lo = 0, hi = 0;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const {
    return std::string(lo_open ? "(" : "[") + numText(lo) + ", " + numText(hi) + (hi_open ? ")" : "]");
  }
};
constexpr double kBig = 1e12;
const Bounds kPositive{0, kBig, true};
const Bounds kNonNegative{0, kBig};

void requireIn(const std::string& key, const std::string& member, double v, const Bounds& b) {
  if (b.contains(v)) return;
  throw std::invalid_argument("back-end config: " + member + " = " + numText(v) +
                              " is out of range (allowed: " + b.text() + "), setting " + key);
}

/// A member reached through `ref` (a lambda BackendConfig& -> T&).
template <class T, class Ref>
Setting member(const char* key, const char* member_name, const char* doc, Ref ref, Bounds b) {
  Setting s;
  s.key = key;
  s.member = member_name;
  s.doc = doc;
  auto cref = [ref](const BackendConfig& c) -> T { return ref(const_cast<BackendConfig&>(c)); };
  if constexpr (std::is_same_v<T, bool>) {
    s.type = "0|1";
    s.get = [cref](const BackendConfig& c) { return std::string(cref(c) ? "1" : "0"); };
    s.set = [ref, k = s.key](BackendConfig& c, const std::string& v) { ref(c) = parseBool(k, v); };
  } else {
    s.type = std::is_same_v<T, int> ? "integer" : "number";
    s.allowed = b.text();
    s.get = [cref](const BackendConfig& c) { return numText(static_cast<double>(cref(c))); };
    s.set = [ref, k = s.key](BackendConfig& c, const std::string& v) {
      if constexpr (std::is_same_v<T, int>) ref(c) = parseInt(k, v);
      else ref(c) = parseNumber(k, v);
    };
    s.check = [cref, b, k = s.key, m = s.member](const BackendConfig& c) {
      requireIn(k, m, static_cast<double>(cref(c)), b);
    };
  }
  return s;
}

#define GPEIO_REF(expr) [](BackendConfig& c) -> auto& { return c.expr; }
#define GPEIO_NUM(key, expr, doc, bounds) member<double>(key, #expr, doc, GPEIO_REF(expr), bounds)
#define GPEIO_INT(key, expr, doc, lo, hi) member<int>(key, #expr, doc, GPEIO_REF(expr), Bounds{lo, hi})
#define GPEIO_BOOL(key, expr, doc) member<bool>(key, #expr, doc, GPEIO_REF(expr), Bounds{})

/// A factor: multiplies what `scale` scales by the parsed value (> 0); it reads as 1.
Setting factor(const char* key, const char* member_name, const char* doc,
               void (*scale)(BackendConfig&, double)) {
  Setting s;
  s.key = key;
  s.member = member_name;
  s.doc = doc;
  s.type = "factor";
  s.allowed = "(0, 1e12]";
  s.get = [](const BackendConfig&) { return std::string("1"); };
  s.set = [scale, k = s.key](BackendConfig& c, const std::string& v) {
    const double f = parseNumber(k, v);
    if (!kPositive.contains(f)) badValue(k, v, "is out of range (allowed: " + kPositive.text() + ")");
    scale(c, f);
  };
  return s;
}

/// One of named values of an enum member.
template <class E, class Ref>
Setting choice(const char* key, const char* member_name, const char* doc, Ref ref,
               std::vector<std::pair<std::string, E>> names) {
  Setting s;
  s.key = key;
  s.member = member_name;
  s.doc = doc;
  for (const auto& [n, _] : names) s.type += (s.type.empty() ? "" : "|") + n;
  s.get = [ref, names](const BackendConfig& c) {
    const E v = ref(const_cast<BackendConfig&>(c));
    for (const auto& [n, e] : names)
      if (e == v) return n;
    return std::string("?");
  };
  s.set = [ref, names, k = s.key, t = s.type](BackendConfig& c, const std::string& v) {
    for (const auto& [n, e] : names)
      if (n == v) {
        ref(c) = e;
        return;
      }
    badValue(k, v, "is not one of " + t);
  };
  return s;
}

std::vector<Setting> makeSettings() {
  std::vector<Setting> t;
  // Window, landmarks, observations
  Setting knot_dt;
  knot_dt.key = "knot_dt_s";
  knot_dt.member = "knot_dt_ns";
  knot_dt.doc = "state grid spacing, s";
  knot_dt.type = "number";
  knot_dt.allowed = "(0, 10]";
  knot_dt.get = [](const BackendConfig& c) { return numText(toSeconds(c.knot_dt_ns)); };
  knot_dt.set = [](BackendConfig& c, const std::string& v) {
    c.knot_dt_ns = fromSecondsChecked(parseNumber("knot_dt_s", v), "setting knot_dt_s");
  };
  knot_dt.check = [](const BackendConfig& c) {
    if (c.knot_dt_ns <= 0 || c.knot_dt_ns > 10 * kSToNs)
      throw std::invalid_argument("back-end config: knot_dt_ns = " + std::to_string(c.knot_dt_ns) +
                                  " is out of range (allowed: (0, 10 s]), setting knot_dt_s");
  };
  knot_dt.study_shortcut = true;
  t.push_back(knot_dt);
  t.push_back(GPEIO_INT("window_knots", window_knots, "knots kept in the sliding window", 3, 100000));
  t.back().study_shortcut = true;
  t.push_back(GPEIO_INT("solve_every_knots", solve_every_knots,
                        "solve the window once every this many new knots (below window_knots)", 1, 100000));
  t.push_back(GPEIO_NUM("assumed_pixel_sigma", pixel_sigma,
                        "observation noise the estimator assumes, px (in the distorted image; gpeio run: the track source's unless set)", kPositive));
  t.push_back(GPEIO_BOOL("whiten_distortion", whiten_distortion,
                         "1: each observation whitened by the lens distortion's Jacobian; 0: f / sigma on the undistorted plane"));
  t.push_back(GPEIO_NUM("huber_px", huber_px, "Huber threshold, pixel standard deviations", kPositive));
  t.push_back(GPEIO_INT("max_obs_per_interval", max_obs_per_interval,
                        "observations kept per feature and grid interval (spread in time)", 1, 1000000));
  t.push_back(GPEIO_INT("drop_first_track_obs", drop_first_track_obs,
                        "1 = a feature id's first observation (a tracker's first solve) is not used, 0 = used, -1 = 1 when obs_corr_share > 0 (a tracker's errors)",
                        -1, 1));
  t.push_back(GPEIO_NUM("obs_corr_share", obs_corr_share,
                        "correlation of two errors of one track (times exp(-dt / obs_corr_time_s)); 0: independent",
                        (Bounds{0, 1, false, true})));
  t.push_back(GPEIO_NUM("obs_corr_time_s", obs_corr_time_s,
                        "correlation time of the observation errors, s", (Bounds{0, 1000, true, false})));
  t.push_back(GPEIO_NUM("obs_offset_share", obs_offset_share,
                        "share of the pixel variance that is one offset per track (estimated with its landmark); 0: none",
                        (Bounds{0, 1, false, true})));
  t.push_back(GPEIO_NUM("chi2_gate", chi2_gate,
                        "chi-square gate on the 2-D error over the pixel sigma (and pose uncertainty)", kPositive));
  t.push_back(GPEIO_INT("max_outliers_per_track", max_outliers_per_track,
                        "a track with more gated observations is dropped", 0, 1000000000));
  t.push_back(GPEIO_INT("track_outlier_memory", track_outlier_memory,
                        "1 = a feature id's gated observations count over all its landmarks (after marginalization and restarts) and a dropped track stays dropped, 0 = per landmark",
                        0, 1));
  t.push_back(GPEIO_NUM("max_outlier_share", max_outlier_share,
                        "a track is dropped only while the gated share of its observations in the window is above this too (0: any share)",
                        (Bounds{0, 1, false, true})));
  t.push_back(GPEIO_INT("min_track_obs", min_track_obs, "observations before a landmark is triangulated", 2, 1000000));
  t.push_back(GPEIO_INT("max_landmarks", max_landmarks, "landmarks optimised in the window at once (0: no cap)", 0, 1000000));
  t.push_back(GPEIO_NUM("min_parallax_deg", triangulation.min_parallax_deg,
                        "triangulation: smallest ray angle accepted, deg", (Bounds{0, 180})));
  t.push_back(GPEIO_NUM("triangulation_max_rms_px", triangulation.max_rms_px,
                        "triangulation: largest reprojection RMS accepted, px", kPositive));
  t.push_back(GPEIO_NUM("triangulation_min_depth_m", triangulation.min_depth_m,
                        "triangulation: nearest depth accepted, m", kPositive));
  t.push_back(GPEIO_NUM("triangulation_max_depth_m", triangulation.max_depth_m,
                        "triangulation: farthest depth accepted (above the nearest), m", kPositive));
  t.push_back(GPEIO_INT("triangulation_gauss_newton_iterations", triangulation.gauss_newton_iterations,
                        "triangulation: Gauss-Newton refinements of the linear solution", 0, 1000));
  t.push_back(GPEIO_BOOL("landmark_truth_init", landmark_truth_init,
                         "diagnosis only, with gpeio run --landmark-truth: a triangulated landmark starts at its true point"));
  // GP-IMU
  t.push_back(GPEIO_BOOL("gp_visual_bias_jacobian", gp_imu.visual_bias_jacobian,
                         "GP-IMU: 1 = projection factors also optimise the knot bias throughout (1.5x the CPU)"));
  t.push_back(GPEIO_NUM("gp_visual_bias_jacobian_start_s", gp_imu.visual_bias_jacobian_start_s,
                        "GP-IMU: projection factors optimise the knot bias this long after each (re)start, s", kNonNegative));
  t.push_back(GPEIO_NUM("gp_state_freq_hz", gp_imu.preint.state_freq_hz, "GP-IMU: latent states of the GP preintegration per second (clamped to the IMU rate), Hz", kPositive));
  t.push_back(GPEIO_NUM("gp_lengthscale_factor", gp_imu.preint.lengthscale_factor,
                        "GP-IMU: the GP's lengthscale in latent-state spacings (l = factor / state frequency)", kPositive));
  t.push_back(GPEIO_INT("gp_overlap_states", gp_imu.preint.overlap_states,
                        "GP-IMU: latent states (and data) before and after the interval", 2, 1000000));
  t.push_back(GPEIO_INT("gp_max_iterations", gp_imu.preint.max_iterations, "GP-IMU: rotation fixed-point iterations of the preintegration (not converged: an error)", 1, 1000000));
  t.push_back(GPEIO_NUM("gp_tolerance_rad", gp_imu.preint.tolerance_rad, "GP-IMU: the iterations stop once the rotation vectors move less than this, rad", kPositive));
  t.push_back(GPEIO_NUM("gp_prior_weight", gp_imu.preint.prior_weight, "GP-IMU: GP prior precision relative to the data term (only regularises)", kNonNegative));
  t.push_back(GPEIO_NUM("gp_jitter", gp_imu.preint.jitter, "GP-IMU: added to the normal matrix's diagonal (relative), keeps it positive definite", kNonNegative));
  t.push_back(GPEIO_INT("gp_cache_capacity", gp_imu.preint.cache_capacity, "GP-IMU: layouts (normal-matrix factorisations) kept in the preintegrator's cache", 1, 1000000));
  // CT-IMU
  t.push_back(factor("qc_scale", "inertial.wnoa.Qc",
                     "CT-IMU: multiply the WNOA power spectral density Qc (0.05 I; the adaptive Qc's floor)",
                     [](BackendConfig& c, double f) { c.inertial.wnoa.Qc *= f; }));
  t.back().study_shortcut = true;
  t.push_back(factor("qc_rotation_scale", "inertial.wnoa.Qc", "CT-IMU: multiply the angular-rate block of the WNOA Qc",
                     [](BackendConfig& c, double f) { c.inertial.wnoa.Qc.bottomRightCorner<3, 3>() *= f; }));
  t.push_back(GPEIO_NUM("qc_adaptive_scale", inertial.wnoa.adaptive.scale,
                        "CT-IMU: multiply the adaptive Qc's empirical PSD before the floor", kNonNegative));
  t.push_back(GPEIO_NUM("qc_adaptive_lag_s", inertial.wnoa.adaptive.lag_s,
                        "CT-IMU: lag of the adaptive Qc's twist differences (0: the knot spacing; below qc_adaptive_window_s), s",
                        kNonNegative));
  t.push_back(GPEIO_NUM("qc_adaptive_window_s", inertial.wnoa.adaptive.window_s,
                        "CT-IMU: IMU history of the adaptive Qc, s", kPositive));
  t.push_back(GPEIO_NUM("ct_interp_uncertainty", ct_imu.interp_uncertainty,
                        "CT-IMU: scale of the WNOA interpolation covariance added to the projection noise (1: the GP posterior, 0: none)",
                        (Bounds{0, 1e6})));
  t.push_back(GPEIO_BOOL("ct_interp_shared", ct_imu.interp_shared,
                         "CT-IMU: 1 = a landmark's k observations in one interval each get k times the interpolation covariance"));
  t.push_back(GPEIO_BOOL("ct_segment_cache", ct_imu.segment_cache,
                         "CT-IMU bench switch: 1 = projection factors share the interval's WNOA segment (identical output)"));
  // IMU
  t.push_back(factor("assumed_imu_noise_scale", "inertial.preintegration.noise",
                     "multiply the four IMU noise densities the estimator assumes (the dataset's imu.yaml)",
                     [](BackendConfig& c, double f) {
                       ImuNoise& n = c.inertial.preintegration.noise;
                       n.accel_noise_density *= f;
                       n.accel_random_walk *= f;
                       n.gyro_noise_density *= f;
                       n.gyro_random_walk *= f;
                     }));
  // Solver
  t.push_back(GPEIO_INT("max_iterations", max_iterations, "cap on Levenberg-Marquardt iterations per solve", 1, 1000000));
  t.back().study_shortcut = true;
  t.push_back(GPEIO_NUM("function_tolerance", function_tolerance, "relative cost change that ends a solve",
                        (Bounds{0, 1, true, true})));
  // Ceres refuses a solve whose initial region exceeds its max_trust_region_radius (1e16).
  t.push_back(GPEIO_NUM("initial_trust_region_radius", initial_trust_region_radius,
                        "Levenberg-Marquardt's initial trust region (Ceres' default: 1e4)", (Bounds{0, 1e16, true})));
  t.push_back(choice<ceres::LinearSolverType>(
      "linear_solver", "linear_solver", "Ceres linear solver", GPEIO_REF(linear_solver),
      {{"dense_schur", ceres::DENSE_SCHUR}, {"sparse_schur", ceres::SPARSE_SCHUR},
       {"iterative_schur", ceres::ITERATIVE_SCHUR}}));
  t.push_back(choice<ceres::DenseLinearAlgebraLibraryType>(
      "dense_linear_algebra", "dense_linear_algebra",
      "dense factorisations (Ceres and the marginalization): the system LAPACK or Eigen's LLT",
      GPEIO_REF(dense_linear_algebra), {{"lapack", ceres::LAPACK}, {"eigen", ceres::EIGEN}}));
  t.push_back(GPEIO_INT("prior_rows_per_factor", prior_rows_per_factor,
                        "marginalization prior split into factors of at least this many rows", 1, 1000000));
  t.push_back(GPEIO_NUM("max_solver_time_s", max_solver_time_s,
                        "wall-clock cap per solve (results then depend on the machine's load), s", kPositive));
  // Ceres refuses every solve with num_threads < 1 (0 iterations, no error).
  t.push_back(GPEIO_INT("num_threads", num_threads, "Ceres threads", 1, 256));
  // Initialisation and failure handling
  t.push_back(GPEIO_NUM("init_window_s", init_window_s, "data the initialiser uses (at least 2 knots), s", (Bounds{0, 1000, true})));
  t.push_back(GPEIO_NUM("init_max_window_s", init_max_window_s,
                        "length the initialiser grows to while the scale is unobservable (>= init_window_s), s",
                        (Bounds{0, 1000, true})));
  t.push_back(GPEIO_NUM("static_gyro_std", static_gyro_std, "static start: gyro spread below this, rad/s", kPositive));
  t.push_back(GPEIO_NUM("static_accel_std", static_accel_std, "static start: accelerometer spread below this, m/s^2", kPositive));
  t.push_back(GPEIO_NUM("static_max_flow_px", static_max_flow_px,
                        "static start: features' median motion over 0.5 s below this, px", kNonNegative));
  t.push_back(GPEIO_NUM("static_sigma_accel", static_sigma_accel,
                        "static start: sigma of R^T g + b_a from the mean specific force (0: independent tilt and bias priors), m/s^2",
                        kNonNegative));
  t.push_back(GPEIO_NUM("init_min_median_depth_m", init_min_median_depth_m,
                        "moving start: a solve with a smaller median depth is scale-collapsed, m", kNonNegative));
  t.push_back(GPEIO_NUM("init_sigma_position", init_sigma_position, "first-knot position prior (the gauge), m", kPositive));
  t.push_back(GPEIO_NUM("init_sigma_yaw", init_sigma_yaw, "first-knot yaw prior (the gauge), rad", kPositive));
  t.push_back(GPEIO_NUM("init_sigma_omega", init_sigma_omega, "first-knot CT-IMU angular-rate prior, rad/s", kPositive));
  t.push_back(GPEIO_NUM("init_sigma_ba", init_sigma_ba, "first-knot accelerometer-bias prior, m/s^2", kPositive));
  t.push_back(GPEIO_NUM("init_sigma_tilt_moving", init_sigma_tilt_moving, "roll/pitch prior after a moving start, rad", kPositive));
  t.push_back(GPEIO_NUM("max_speed", max_speed, "a faster knot means divergence, m/s", kPositive));
  t.push_back(GPEIO_NUM("max_bias_accel", max_bias_accel, "a larger accelerometer bias means divergence, m/s^2", kPositive));
  t.push_back(GPEIO_NUM("max_bias_gyro", max_bias_gyro, "a larger gyroscope bias means divergence, rad/s", kPositive));
  t.push_back(GPEIO_INT("min_landmarks", min_landmarks, "fewer landmarks in a full window means vision is lost", 0, 1000000));
  t.push_back(GPEIO_NUM("vision_lost_s", vision_lost_s, "that long with fewer landmarks forces a restart, s", kPositive));
  t.push_back(GPEIO_INT("warm_restart", warm_restart,
                        "after vision loss: 1 = continue from the last state, 0 = initialise anew, -1 = 1 for GP-IMU and 0 for CT-IMU",
                        -1, 1));
  t.push_back(GPEIO_NUM("warm_max_gap_s", warm_max_gap_s, "vision back later than this: initialise anew, s", kNonNegative));
  t.push_back(GPEIO_NUM("warm_min_interval_s", warm_min_interval_s,
                        "vision lost again within this time of a warm restart: initialise anew, s", kNonNegative));
  t.push_back(GPEIO_NUM("warm_sigma_tilt", warm_sigma_tilt, "warm restart: roll/pitch prior, rad", kPositive));
  t.push_back(GPEIO_NUM("warm_sigma_velocity", warm_sigma_velocity, "warm restart: velocity prior, m/s", kPositive));
  t.push_back(GPEIO_NUM("warm_sigma_bg", warm_sigma_bg, "warm restart: gyroscope-bias prior, rad/s", kPositive));
  t.push_back(GPEIO_NUM("max_imu_gap_s", max_imu_gap_s, "a larger gap between IMU samples forces a restart, s", (Bounds{0, 10, true})));
  t.push_back(GPEIO_NUM("imu_gap_sigma_accel", imu_gap_sigma_accel,
                        "IMU gap: specific force's 1-sigma departure from the straight line across it, m/s^2", (Bounds{0, 1e3, true})));
  t.push_back(GPEIO_NUM("imu_gap_sigma_rate", imu_gap_sigma_rate,
                        "IMU gap: angular rate's 1-sigma departure from the straight line across it, rad/s", (Bounds{0, 1e2, true})));
  t.push_back(GPEIO_NUM("restart_backoff_window_s", restart_backoff_window_s,
                        "a failure within this much data after the previous restart backs the next one off, s", (Bounds{0, 1e3})));
  t.push_back(GPEIO_NUM("restart_backoff_max_s", restart_backoff_max_s, "longest restart back-off, s", (Bounds{0, 1e3, true})));
  return t;
}

#undef GPEIO_REF
#undef GPEIO_NUM
#undef GPEIO_INT
#undef GPEIO_BOOL

/// Keys no longer accepted, and what to use instead.
const std::map<std::string, std::string>& retiredKeys() {
  static const std::map<std::string, std::string> keys = {
      {"pixel_sigma", "renamed assumed_pixel_sigma (the noise the estimator assumes; the simulated "
                      "tracks' noise is the scene key tracks.pixel_sigma)"},
      {"imu_noise_scale", "renamed assumed_imu_noise_scale (the noise the estimator assumes; the "
                          "simulated noise is the study parameter imu_noise_scale)"},
      {"qc_adaptive", "removed: the fixed Qc is part of --profile paper"},
  };
  static const char* const kRemoved[] = {"fej", "marginalize_obs_horizon_knots",
                                         "marginalize_min_parallax_deg", "low_parallax_into_prior",
                                         "landmark_inverse_depth", "ct_gyro_rotation", "ct_gyro_rate",
                                         "absolute_cost_tolerance", "max_iterations_after_gating"};
  static const std::map<std::string, std::string> all = [] {
    auto m = keys;
    for (const char* k : kRemoved)
      m[k] = "removed: measured and not adopted (reports/backend/what_did_not_work.md)";
    return m;
  }();
  return all;
}

/// A profile's entry: a table key or a member without one, its value and how it is set.
struct ProfileEntry {
  std::string name, value;
  std::function<void(BackendConfig&)> apply;
};

std::vector<ProfileEntry> profile(const std::string& name) {
  const auto key = [](const char* k, const char* v) {
    return ProfileEntry{k, v, [k = std::string(k), v = std::string(v)](BackendConfig& c) {
                          applySetting(c, k + "=" + v);
                        }};
  };
  if (name == "paper")
    return {
        // The paper's fixed WNOA Qc = 0.05 I, and its projections with pixel noise only.
        {"inertial.wnoa.adaptive.enabled", "0", [](BackendConfig& c) { c.inertial.wnoa.adaptive.enabled = false; }},
        key("ct_interp_uncertainty", "0"),
        {"gp_imu.preint_pose_uncertainty", "0", [](BackendConfig& c) { c.gp_imu.preint_pose_uncertainty = false; }},
        // Ceres' default initial trust region.
        key("initial_trust_region_radius", "1e4"),
    };
  std::string known;
  for (const std::string& p : profileNames()) known += " " + p;
  throw std::invalid_argument("unknown profile '" + name + "' (known:" + known + ")");
}

}  // namespace

const std::vector<Setting>& backendSettings() {
  static const std::vector<Setting> table = makeSettings();
  return table;
}

const Setting* findSetting(const std::string& key) {
  for (const Setting& s : backendSettings())
    if (s.key == key) return &s;
  return nullptr;
}

void applySetting(BackendConfig& cfg, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("setting '" + assignment + "': expected key=value");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  if (const Setting* s = findSetting(key)) return s->set(cfg, value);
  if (const auto r = retiredKeys().find(key); r != retiredKeys().end())
    throw std::invalid_argument("setting " + key + ": " + r->second);
  std::string known;
  for (const Setting& s : backendSettings()) known += " " + s.key;
  throw std::invalid_argument("unknown key '" + key + "' (known:" + known + ")");
}

std::string settingHelp(const Setting& s) {
  std::string h = s.doc + "; " + s.type + ", default " + s.get(BackendConfig{});
  if (!s.allowed.empty() && s.type != "factor") h += ", allowed " + s.allowed;
  return h;
}

std::string settingsMarkdown() {
  std::ostringstream os;
  os << "| key | meaning, unit | value | default | allowed |\n|---|---|---|---|---|\n";
  const BackendConfig d;
  for (const Setting& s : backendSettings()) {
    std::string type = s.type;
    for (size_t i = 0; (i = type.find('|', i)) != std::string::npos; i += 2) type.replace(i, 1, "\\|");
    os << "| `" << s.key << "` | " << s.doc << " | " << type << " | "
       << (s.type == "factor" ? std::string("1 (multiplies)") : s.get(d)) << " | " << s.allowed
       << " |\n";
  }
  return os.str();
}

std::vector<std::string> profileNames() { return {"paper"}; }

std::vector<std::string> profileAssignments(const std::string& name) {
  std::vector<std::string> out;
  for (const ProfileEntry& e : profile(name)) out.push_back(e.name + "=" + e.value);
  return out;
}

void applyProfile(BackendConfig& cfg, const std::string& name) {
  for (const ProfileEntry& e : profile(name)) e.apply(cfg);
}

}  // namespace gpeio::backend

#include "gpeio/backend/backend_config.h"
#include "gpeio/backend/backend_settings.h"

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

}  // namespace

void BackendConfig::validate() const {
  // The range of every setting of the table (backend_settings.h), then what relates several.
  for (const Setting& s : backendSettings())
    if (s.check) s.check(*this);
  if (solve_every_knots >= window_knots) bad("solve_every_knots", "must be >= 1 and below window_knots");
  if (landmark_truth_init && init_mode != InitMode::GroundTruth)
    bad("landmark_truth_init", "needs the ground-truth initialisation (the truth's world frame)");
  positive("triangulation.focal_px", triangulation.focal_px);
  if (!(triangulation.max_depth_m > triangulation.min_depth_m))
    bad("triangulation.max_depth_m", "must be above triangulation.min_depth_m");
  if (!(obs_offset_share + obs_corr_share < 1))
    bad("obs_offset_share", "plus obs_corr_share must be below 1 (the rest is the white share)");
  if (initKnots() < 2) bad("init_window_s", "must cover at least 2 knots");
  if (!(init_max_window_s >= init_window_s)) bad("init_max_window_s", "must be >= init_window_s");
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
  if (const auto& q = inertial.wnoa.adaptive; !(q.lag_s < q.window_s))
    bad("inertial.wnoa.adaptive.lag_s", "must be below inertial.wnoa.adaptive.window_s");
  {
    const Mat6& Q = inertial.wnoa.Qc;
    if (!Q.allFinite() || !Q.isApprox(Q.transpose()) ||
        Eigen::LLT<Mat6>(Q).info() != Eigen::Success)
      bad("inertial.wnoa.Qc", "must be symmetric positive definite (qc_scale, qc_rotation_scale > 0)");
  }
}

void applyTrackErrorModel(BackendConfig& cfg, const io::TrackErrorModel& m) {
  cfg.pixel_sigma = m.sigma_px;
  cfg.obs_corr_share = m.corr_share;
  cfg.obs_corr_time_s = m.corr_time_s;
}

}  // namespace gpeio::backend

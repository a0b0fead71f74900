// Initializer: the start of a window without ground truth, and the warm restart.
//
// Static start (gyro and accelerometer standard deviations below the config thresholds over
// the first 0.5 s, and the features' median image motion over that time below
// static_max_flow_px, since a constant-velocity start looks static to the IMU): gravity
// direction from the mean specific force, zero velocity, gyro bias = mean gyro, accelerometer
// bias along that direction = |mean specific force| - g (0 across it). The prior ties roll and
// pitch to the bias through the mean specific force (BackendConfig::static_sigma_accel).
// Moving start: a closed-form linear solve in the frame of the first body pose b0 (Kaiser et
// al. 2017 / Martinelli 2014 style). With gyro-integrated rotations dR(t) and preintegrated
// dp(t) (bias 0), camera centre c(t) = v0 t + g0 t^2/2 + dp(t) + dR(t) p_b_c and ray
// d(t) = dR(t) R_b_c xn, every observation of landmark L gives d x (L - c(t)) = 0, linear in
// (v0, g0, L). The solution is re-solved with |g0| fixed to 9.81, then the world frame is
// chosen with z against gravity and zero yaw at b0.
// The first knot gets a prior (position and yaw pinned at init_sigma_position / _yaw: they
// are the gauge; roll, pitch, velocity and biases with the initialiser's uncertainty),
// expressed as a MarginalizationPrior so it is carried by the marginalization like any other
// prior. A warm restart is not a new gauge: its position and yaw carry the lost window's pose
// covariance and the dead reckoning's growth.
#include "initializer.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "gpeio/inertial/preintegration.h"

namespace gpeio::backend {

namespace {

/// R_w_b with zero yaw such that R_w_b^T (0,0,1) is along the measured specific force f_b.
SO3d gravityAlignedRotation(const Vec3& f_b) {
  const Vec3 up_b = f_b.normalized();
  // Rotation taking up_b to e_z, then remove yaw.
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(up_b, Vec3::UnitZ());
  SO3d R(q);
  const Mat3 M = R.matrix();
  const double yaw = std::atan2(M(1, 0), M(0, 0));
  return SO3d::exp(Vec3(0, 0, -yaw)) * R;
}

WindowStart makeStart(const NavState& s0, double sigma_roll_pitch, double sigma_vel, double sigma_bg) {
  WindowStart w;
  w.state = s0;
  w.sigma_roll_pitch = sigma_roll_pitch;
  w.sigma_vel = sigma_vel;
  w.sigma_bg = sigma_bg;
  return w;
}

}  // namespace

void Initializer::restartAt(Timestamp t_ns, std::optional<WarmStart> warm) {
  restarted_ = true;
  start_after_ns_ = t_ns;
  warm_ = std::move(warm);
}

bool Initializer::warmRestartedWithin(Timestamp t_ns, double seconds) const {
  return last_warm_restart_ns_ != std::numeric_limits<Timestamp>::min() &&
         toSeconds(t_ns - last_warm_restart_ns_) < seconds;
}

std::optional<WindowStart> Initializer::tryStart(const ImuBuffer& imu,
                                                 const std::deque<FeatureObservation>& obs,
                                                 Timestamp margin) {
  if (imu.empty()) return std::nullopt;
  Timestamp t0 = std::max(imu.front().t_ns + margin, start_after_ns_);
  if (cfg_.init_mode == InitMode::GroundTruth && gt_init_ && !restarted_) {
    if (gt_init_->t_ns < imu.front().t_ns + margin)
      throw std::invalid_argument("ground-truth initial state precedes the IMU data (with margin)");
    if (imu.back().t_ns < gt_init_->t_ns + margin) return std::nullopt;
    return makeStart(*gt_init_, 0.01, 0.01, 0.05);
  }
  if (warm_) {
    // Wait until vision is back: 2 min_landmarks distinct features observed after the loss.
    std::set<std::int64_t> ids;
    Timestamp t_back = 0;
    for (const FeatureObservation& o : obs) {
      if (o.t_ns < t0) continue;
      if (ids.empty()) t_back = o.t_ns;
      ids.insert(o.feature_id);
      if (static_cast<int>(ids.size()) >= 2 * cfg_.min_landmarks) break;
    }
    if (static_cast<int>(ids.size()) < 2 * cfg_.min_landmarks) return std::nullopt;
    const Timestamp t_warm = std::max({t0, warm_->state.t_ns, t_back});
    if (toSeconds(t_warm - warm_->state.t_ns) <= cfg_.warm_max_gap_s)
      return warmStart(imu, t_warm, margin);
    warm_.reset();  // too long without vision: the dead-reckoned state is not trusted
  }
  const int init_knots = cfg_.initKnots(), init_max_knots = cfg_.initMaxKnots();
  const Timestamp t_end = t0 + (init_knots + extra_knots_) * cfg_.knot_dt_ns;
  if (imu.back().t_ns < t_end + margin) return std::nullopt;
  // Static check on the first 0.5 s.
  const ImuSpread spread = imuSpread(imu, t0, t0 + kSToNs / 2);
  if (spread.n < 10) return std::nullopt;
  const Vec3& mg = spread.gyro_mean;
  const Vec3& ma = spread.accel_mean;
  const double gyro_std = spread.gyro_std, acc_std = spread.accel_std;
  // A constant-velocity start looks static to the IMU: the features must not move either.
  if (gyro_std < cfg_.static_gyro_std && acc_std < cfg_.static_accel_std &&
      medianFeatureMotionPx(obs, t0, t0 + kSToNs / 2) < cfg_.static_max_flow_px) {
    NavState s0;
    s0.t_ns = t0;
    s0.T_w_b = SE3d(gravityAlignedRotation(ma), Vec3::Zero());
    s0.b_g = mg;
    const bool tie = cfg_.static_sigma_accel > 0;
    // The mean specific force's magnitude beyond |g| is the vertical accelerometer bias; its
    // direction gave the tilt, which is off by the horizontal bias / g, tied to it in the prior.
    if (tie) s0.b_a = (ma.norm() - cfg_.inertial.gravity_w.norm()) * ma.normalized();
    WindowStart w = makeStart(s0, 0.02, 0.05, 0.005);
    if (tie) w.static_f_b = ma;
    return w;
  }
  bool low_excitation = false;
  if (auto w = movingStart(imu, obs, t0, t_end, &low_excitation)) {
    extra_knots_ = 0;
    return w;
  }
  // Too little acceleration for the metric scale: use a longer window from the same start
  // (up to init_max_window_s). Otherwise (too few features yet) slide the window forward.
  if (low_excitation && init_knots + extra_knots_ < init_max_knots) {
    extra_knots_ = std::min(extra_knots_ + init_knots / 2, init_max_knots - init_knots);
    return std::nullopt;
  }
  extra_knots_ = 0;
  start_after_ns_ = t0 + cfg_.knot_dt_ns;
  return std::nullopt;
}

double Initializer::medianFeatureMotionPx(const std::deque<FeatureObservation>& obs, Timestamp t0,
                                          Timestamp t1) const {
  std::map<std::int64_t, std::pair<Eigen::Vector2d, Eigen::Vector2d>> first_last;
  for (const FeatureObservation& o : obs) {
    if (o.t_ns < t0 || o.t_ns > t1) continue;
    auto it = first_last.find(o.feature_id);
    if (it == first_last.end())
      first_last.emplace(o.feature_id, std::make_pair(o.normalized, o.normalized));
    else
      it->second.second = o.normalized;
  }
  std::vector<double> d;
  for (const auto& [id, fl] : first_last) d.push_back((fl.second - fl.first).norm());
  if (d.empty()) return 0.0;  // no features: the IMU alone decides
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2] * cfg_.triangulation.focal_px;
}

std::optional<WindowStart> Initializer::movingStart(const ImuBuffer& imu,
                                                    const std::deque<FeatureObservation>& obs,
                                                    Timestamp t0, Timestamp t_end,
                                                    bool* low_excitation) const {
  *low_excitation = false;
  PreintegrationConfig pc = cfg_.inertial.preintegration;
  Preintegrator pre(pc, Vec3::Zero(), Vec3::Zero());
  pre.integrate(imu, t0, t_end);
  // Collect observations per feature inside [t0, t_end] (sub-sampled to ~20 Hz per feature).
  std::map<std::int64_t, std::vector<const FeatureObservation*>> tracks;
  for (const FeatureObservation& o : obs) {
    if (o.t_ns < t0 || o.t_ns >= t_end) continue;
    auto& v = tracks[o.feature_id];
    if (v.empty() || o.t_ns - v.back()->t_ns >= cfg_.knot_dt_ns) v.push_back(&o);
  }
  std::vector<std::int64_t> ids;
  for (auto& [id, v] : tracks)
    if (v.size() >= 5) ids.push_back(id);
  if (ids.size() < 8) return std::nullopt;
  if (ids.size() > 40) ids.resize(40);
  const Mat3 R_b_c = cfg_.calib.T_b_c.rotationMatrix();
  const Vec3 p_b_c = cfg_.calib.T_b_c.translation();

  // Unknowns x = [v0 (3), g0 (3), L_1 .. L_n (3 each)]. Each landmark's rows are weighted by
  // w (1, then 1 / depth): the cross-product residual is a distance from the ray, so
  // unweighted it lets far landmarks dominate; divided by the depth it is the angular error.
  std::vector<double> w(ids.size(), 1.0);
  Eigen::VectorXd x_last;  // the last solve's unknowns
  auto solve = [&](const Vec3* g_fixed, Vec3* v0, Vec3* g0) -> double {
    const int nx = (g_fixed ? 3 : 6) + 3 * static_cast<int>(ids.size());
    Eigen::MatrixXd A;
    std::vector<Eigen::RowVectorXd> rows;
    std::vector<double> rhs;
    for (size_t li = 0; li < ids.size(); ++li) {
      for (const FeatureObservation* o : tracks[ids[li]]) {
        const PreintegratedImu p = pre.at(o->t_ns);
        const double t = p.dt;
        const Mat3 dR = p.dR.matrix();
        const Vec3 d = dR * R_b_c * Vec3(o->normalized.x(), o->normalized.y(), 1.0).normalized();
        const Mat3 D = hat<double>(d);
        const Vec3 c_known = p.dp + dR * p_b_c;
        // D (L - v0 t - g0 t^2/2 - c_known) = 0
        for (int r = 0; r < 3; ++r) {
          Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(nx);
          row.segment<3>(0) = -t * D.row(r);
          double b = D.row(r).dot(c_known);
          int off = 3;
          if (g_fixed) {
            b += D.row(r).dot(0.5 * t * t * *g_fixed);
          } else {
            row.segment<3>(3) = -0.5 * t * t * D.row(r);
            off = 6;
          }
          row.segment<3>(off + 3 * li) = D.row(r);
          rows.push_back(w[li] * row);
          rhs.push_back(w[li] * b);
        }
      }
    }
    A.resize(rows.size(), nx);
    Eigen::VectorXd bvec(rows.size());
    for (size_t i = 0; i < rows.size(); ++i) {
      A.row(i) = rows[i];
      bvec[i] = rhs[i];
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const auto& s = svd.singularValues();
    const double cond = s[s.size() - 1] > 0 ? s[0] / s[s.size() - 1] : 1e300;
    const Eigen::VectorXd x = svd.solve(bvec);
    x_last = x;
    *v0 = x.segment<3>(0);
    if (g0 && !g_fixed) *g0 = x.segment<3>(3);
    return cond;
  };
  const double gnorm = cfg_.inertial.gravity_w.norm();
  // Depth of each landmark along its first ray under the last solve.
  auto depths = [&](const Vec3& v0, const Vec3& g0) {
    std::vector<double> depth;
    for (size_t li = 0; li < ids.size(); ++li) {
      const FeatureObservation* o = tracks[ids[li]].front();
      const PreintegratedImu p = pre.at(o->t_ns);
      const Vec3 c = v0 * p.dt + 0.5 * p.dt * p.dt * g0 + p.dp + p.dR.matrix() * p_b_c;
      const Vec3 d =
          p.dR.matrix() * R_b_c * Vec3(o->normalized.x(), o->normalized.y(), 1.0).normalized();
      depth.push_back(d.dot(x_last.segment<3>(3 + 3 * li) - c));
    }
    return depth;
  };
  Vec3 v0, g0;
  std::vector<double> depth;
  for (int pass = 0; pass < 2; ++pass) {
    const double cond = solve(nullptr, &v0, &g0);
    if (!(cond < 1e8) || !g0.allFinite() || std::abs(g0.norm() - gnorm) > 0.3 * gnorm)
      return std::nullopt;
    g0 = g0.normalized() * gnorm;
    solve(&g0, &v0, nullptr);
    if (!v0.allFinite() || v0.norm() > cfg_.max_speed) return std::nullopt;
    // With too little acceleration the metric scale is not observable and the solve collapses
    // towards v0 = 0 with every landmark at the camera (zero depth). Require the landmarks to
    // lie in front of the camera at a plausible depth along their first ray; otherwise wait
    // for more excitation (the caller grows the window).
    depth = depths(v0, g0);
    std::vector<double> sorted = depth;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    if (!(sorted[sorted.size() / 2] > cfg_.init_min_median_depth_m)) {
      *low_excitation = true;
      return std::nullopt;
    }
    for (size_t li = 0; li < ids.size(); ++li)
      w[li] = 1.0 / std::max(depth[li], cfg_.init_min_median_depth_m);
  }
  // World frame: z against gravity (g_w = (0,0,-9.81) = R_w_b0 g0), zero yaw at b0.
  const SO3d R_w_b0 = gravityAlignedRotation(-g0);
  NavState s0;
  s0.t_ns = t0;
  s0.T_w_b = SE3d(R_w_b0, Vec3::Zero());
  s0.v_w = R_w_b0 * v0;
  return makeStart(s0, cfg_.init_sigma_tilt_moving, 0.3, 0.02);
}

std::optional<WindowStart> Initializer::warmStart(const ImuBuffer& imu, Timestamp t0,
                                                  Timestamp margin) {
  if (imu.back().t_ns < t0 + margin) return std::nullopt;
  const WarmStart warm = *std::exchange(warm_, std::nullopt);
  NavState s = warm.state;
  if (t0 > s.t_ns) {
    // Dead-reckon the saved state to t0 with its biases.
    Preintegrator pre(cfg_.inertial.preintegration, s.b_a, s.b_g);
    pre.integrate(imu, s.t_ns, t0);
    s = pre.at(t0).predict(s, cfg_.inertial.gravity_w);
  }
  const std::optional<Mat6>& cov = warm.pose_cov;
  const double gap_s = toSeconds(t0 - warm.state.t_ns);
  const Mat3 R_saved = warm.state.T_w_b.rotationMatrix();
  const double g = warm.imu_gap_s;  // the IMU gap crossed, if any
  if (!s.T_w_b.translation().allFinite() || !s.v_w.allFinite()) return std::nullopt;
  last_warm_restart_ns_ = t0;
  // Position and yaw are not the gauge here: they carry the drift of the window that lost
  // vision (its last pose covariance, in the world frame) and of the dead reckoning since
  // (the velocity and gyro-bias priors times the gap).
  const double grow_p = gap_s * cfg_.warm_sigma_velocity, grow_yaw = gap_s * cfg_.warm_sigma_bg;
  const double sp = cfg_.init_sigma_position, sy = cfg_.init_sigma_yaw;
  // Across an IMU gap g the dead reckoning follows the straight line between the samples either
  // side; the true motion leaves it by imu_gap_sigma_accel / _rate (backend README, section 6).
  const double gap_p = 0.5 * cfg_.imu_gap_sigma_accel * g * g, gap_v = cfg_.imu_gap_sigma_accel * g;
  const double gap_r = cfg_.imu_gap_sigma_rate * g;
  Mat3 P_pos = Mat3::Identity() * (sp * sp + grow_p * grow_p + gap_p * gap_p);
  double var_yaw = sy * sy + grow_yaw * grow_yaw + gap_r * gap_r;
  if (cov && cov->allFinite()) {
    // T_true = T Exp([rho; phi]): world position error R rho, world rotation error R phi.
    P_pos += R_saved * cov->topLeftCorner<3, 3>() * R_saved.transpose();
    var_yaw += (R_saved * cov->bottomRightCorner<3, 3>() * R_saved.transpose())(2, 2);
  }
  WindowStart w = makeStart(s, std::hypot(cfg_.warm_sigma_tilt, gap_r),
                            std::hypot(cfg_.warm_sigma_velocity, gap_v), cfg_.warm_sigma_bg);
  w.position_cov_w = P_pos;
  w.yaw_var = var_yaw;
  return w;
}

Eigen::MatrixXd firstKnotPriorSqrtInformation(const WindowStart& s, int nv, const BackendConfig& cfg) {
  const int n = 6 + nv + 6;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  const Mat3 R0 = s.state.T_w_b.rotationMatrix();
  // World position R0 rho, whitened: by 1 / init_sigma_position, or by L^-1 with L L^T the
  // given covariance.
  Eigen::LLT<Mat3> llt_pos;
  if (s.position_cov_w) llt_pos.compute(*s.position_cov_w);
  if (s.position_cov_w && llt_pos.info() == Eigen::Success)
    J.block<3, 3>(0, 0) = llt_pos.matrixL().solve(R0);
  else
    J.block<3, 3>(0, 0) = R0 / cfg.init_sigma_position;
  const double sigma_yaw = s.yaw_var > 0 ? std::sqrt(s.yaw_var) : cfg.init_sigma_yaw;
  const Eigen::Vector3d w_rot(1 / s.sigma_roll_pitch, 1 / s.sigma_roll_pitch, 1 / sigma_yaw);
  J.block<3, 3>(3, 3) = w_rot.asDiagonal() * R0;                            // world roll/pitch/yaw
  J.block(6, 6, nv, nv) = Eigen::MatrixXd::Identity(nv, nv) / s.sigma_vel;
  if (nv == 6) J.block<3, 3>(9, 9) = Mat3::Identity() / cfg.init_sigma_omega;
  J.block<3, 3>(6 + nv, 6 + nv) = Mat3::Identity() / cfg.init_sigma_ba;
  J.block<3, 3>(9 + nv, 9 + nv) = Mat3::Identity() / s.sigma_bg;
  if (s.static_f_b) {
    // Static start: f = R^T g_up + b_a with R = R0 Exp(phi) gives
    //   f - f0 = [R0^T g_up]x phi + d b_a    (to first order; f0 = R0^T g_up + b_a0 = f),
    // three rows of sigma static_sigma_accel in place of the roll and pitch rows. The tilt's
    // marginal stays about b_a's sigma / g, but the acceleration the IMU then implies,
    // R (f - b_a) + g, is known to static_sigma_accel: a hover cannot separate tilt from bias,
    // and with independent priors its position sigma grew as if it could accelerate by both.
    Eigen::MatrixXd Jr(n + 3, n);
    Jr.topRows(n) = J;
    Jr.row(3).setZero();
    Jr.row(4).setZero();
    Jr.bottomRows(3).setZero();
    const Vec3 g_up_b = R0.transpose() * (-cfg.inertial.gravity_w);
    Jr.block<3, 3>(n, 3) = hat<double>(g_up_b) / cfg.static_sigma_accel;
    Jr.block<3, 3>(n, 6 + nv) = Mat3::Identity() / cfg.static_sigma_accel;
    const Eigen::MatrixXd H = Jr.transpose() * Jr;
    const Eigen::LLT<Eigen::MatrixXd> llt(H);
    if (llt.info() != Eigen::Success)
      throw std::logic_error("the static start's first-knot prior is not positive definite");
    J = llt.matrixU();
  }
  return J;
}

}  // namespace gpeio::backend

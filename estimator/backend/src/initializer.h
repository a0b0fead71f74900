// The back-end's initialisation: from the buffered IMU and the pending observations, the state
// a new window starts from (static or moving start, ground truth, or a warm restart from the
// state saved when the previous window failed), or "not yet". It owns everything that decides
// when and from what a window starts; the Estimator builds the first knot and its prior from
// the result (estimator/backend/README.md, "Initialisation and the first knot's prior").
#pragma once

#include <deque>
#include <limits>
#include <optional>

#include "gpeio/backend/backend_config.h"
#include "gpeio/backend/fusion_model.h"

namespace gpeio::backend {

/// What the first knot of a new window starts from: its state and its prior's uncertainties.
struct WindowStart {
  NavState state;
  double sigma_roll_pitch = 0;  ///< rad
  double sigma_vel = 0;         ///< m/s (CT-IMU: of the body velocity)
  double sigma_bg = 0;          ///< rad/s
  /// World-frame position covariance (warm restart); none: init_sigma_position (the gauge).
  std::optional<Mat3> position_cov_w;
  double yaw_var = 0;  ///< rad^2 (warm restart); 0: init_sigma_yaw (the gauge)
  /// A static start's mean specific force (body frame): ties roll and pitch to b_a.
  std::optional<Vec3> static_f_b;
};

/// The state a warm restart continues from (saved when a window is abandoned).
struct WarmStart {
  NavState state;
  std::optional<Mat6> pose_cov;  ///< of [rho; phi] of T_w_b, when it could be computed
  double imu_gap_s = 0;          ///< the IMU gap it was dead-reckoned across (0: none)
};

class Initializer {
 public:
  explicit Initializer(const BackendConfig& cfg) : cfg_(cfg) {}

  /// Ground-truth first state, used only with InitMode::GroundTruth (before any restart).
  void setGroundTruth(const NavState& s) { gt_init_ = s; }
  /// The start of a new window from the data so far, or nullopt while the data does not allow
  /// one yet. `imu` and `obs` are time-sorted (obs undistorted); imu_margin_ns is the IMU the
  /// fusion model needs beyond a knot. Throws std::invalid_argument when the ground-truth
  /// state precedes the IMU data.
  std::optional<WindowStart> tryStart(const ImuBuffer& imu, const std::deque<FeatureObservation>& obs,
                                      Timestamp imu_margin_ns);
  /// The window failed: no start before t_ns; from `warm` when given (warm restart).
  void restartAt(Timestamp t_ns, std::optional<WarmStart> warm = std::nullopt);
  /// A warm restart happened less than `seconds` of data before t_ns.
  bool warmRestartedWithin(Timestamp t_ns, double seconds) const;

 private:
  std::optional<WindowStart> warmStart(const ImuBuffer& imu, Timestamp t0, Timestamp imu_margin_ns);
  /// Sets *low_excitation when the solve collapsed for lack of acceleration (scale unobservable).
  std::optional<WindowStart> movingStart(const ImuBuffer& imu,
                                         const std::deque<FeatureObservation>& obs, Timestamp t0,
                                         Timestamp t_end, bool* low_excitation) const;
  /// Median image motion (px) of the features between their first and last observation in
  /// [t0, t1] (0 without features).
  double medianFeatureMotionPx(const std::deque<FeatureObservation>& obs, Timestamp t0,
                               Timestamp t1) const;

  BackendConfig cfg_;
  std::optional<NavState> gt_init_;
  bool restarted_ = false;  // a window failed: ground truth no longer applies
  std::optional<WarmStart> warm_;  // the state to continue from after a failure
  Timestamp last_warm_restart_ns_ = std::numeric_limits<Timestamp>::min();
  Timestamp start_after_ns_ = std::numeric_limits<Timestamp>::min();
  int extra_knots_ = 0;  // window grown beyond initKnots() (low excitation)
};

/// The square-root information J (n x n, n = 6 + velocity_size + 6) of the first knot's prior
/// on the tangent [rho; phi | vel | b_a; b_g] at s.state: position and yaw by the gauge's
/// sigmas (or a warm restart's covariance), roll / pitch, velocity and biases by the start's;
/// with static_f_b roll and pitch tied to b_a (BackendConfig::static_sigma_accel).
Eigen::MatrixXd firstKnotPriorSqrtInformation(const WindowStart& s, int velocity_size,
                                              const BackendConfig& cfg);

}  // namespace gpeio::backend

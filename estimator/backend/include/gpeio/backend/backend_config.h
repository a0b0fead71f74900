// Configuration of the sliding-window back-end (both twins). Defaults follow the paper where
// it gives values (0.05 s grid, window >= 40 states, Qc = 0.05 I, 400 latent states/s) and
// the DAVIS IMU noise of the Event Camera Dataset.
#pragma once

#include <ceres/types.h>

#include <string>

#include "gpeio/backend/triangulation.h"
#include "gpeio/core/camera.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/inertial/gp_preintegration.h"
#include "gpeio/inertial/inertial_config.h"

namespace gpeio::backend {

enum class Method { CtImu, GpImu };
const char* methodName(Method m);
/// "ct-imu" or "gp-imu"; throws std::invalid_argument otherwise.
Method methodFromName(const std::string& name);

enum class InitMode {
  Auto,         ///< static or moving start from IMU + tracks (no ground truth)
  GroundTruth,  ///< first state from a supplied ground-truth state (diagnosis only)
};

// Every field with a --set key (most of them) is documented once, in the settings table
// (backend_settings.cpp: key, one-line doc with unit, default and range; `gpeio settings`,
// tools/README.md), and the reasons and measurements behind its default in
// estimator/backend/README.md. The fields without a key carry a one-line doc here.

/// CT-IMU's settings beyond the WNOA prior (inertial.wnoa): its projection factors.
struct CtImuConfig {
  double interp_uncertainty = 1.0;
  bool interp_shared = true;
  bool segment_cache = true;
};

/// GP-IMU's settings: its preintegration and its projection factors.
struct GpImuConfig {
  GpPreintConfig preint{};  ///< the GP preintegration (its noise is taken from inertial)
  /// Projection noise plus the preintegrated pose's covariance (false: the paper profile's).
  bool preint_pose_uncertainty = true;
  bool visual_bias_jacobian = false;
  double visual_bias_jacobian_start_s = 3.0;
};

struct BackendConfig {
  Method method = Method::GpImu;  ///< the twin (gpeio run --method)
  Timestamp knot_dt_ns = 50'000'000;
  int window_knots = 40;
  bool landmark_truth_init = false;
  InertialConfig inertial{};  ///< IMU noise, WNOA Qc, gravity
  CtImuConfig ct_imu{};       ///< CT-IMU only
  GpImuConfig gp_imu{};       ///< GP-IMU only

  // Vision
  CameraImuCalib calib{};  ///< camera model and T_b_c (from the dataset)
  double pixel_sigma = 0.5;
  bool whiten_distortion = true;
  double huber_px = 1.5;
  int max_obs_per_interval = 3;
  int drop_first_track_obs = -1;
  double obs_corr_share = 0;
  double obs_corr_time_s = 0.2;
  double obs_offset_share = 0;
  double chi2_gate = 9.21;
  int max_outliers_per_track = 3;
  int track_outlier_memory = 1;
  double max_outlier_share = 0.05;
  TriangulationConfig triangulation{};  ///< triangulation gates (focal_px: set from calib)
  int min_track_obs = 4;
  int max_landmarks = 80;

  // Solver
  int solve_every_knots = 4;
  int max_iterations = 30;
  ceres::LinearSolverType linear_solver = ceres::DENSE_SCHUR;
  ceres::DenseLinearAlgebraLibraryType dense_linear_algebra = ceres::LAPACK;
  int prior_rows_per_factor = 90;
  double function_tolerance = 1e-4;
  double initial_trust_region_radius = 1e8;
  double max_solver_time_s = 1e6;
  int num_threads = 1;

  // Initialisation and failure handling
  InitMode init_mode = InitMode::Auto;  ///< gpeio run --init
  double init_window_s = 1.0;
  double init_max_window_s = 5.0;
  double static_gyro_std = 0.02;
  double static_accel_std = 0.15;
  double static_max_flow_px = 2.0;
  double static_sigma_accel = 0.02;
  double init_min_median_depth_m = 0.3;
  double max_speed = 20.0;
  double max_bias_accel = 2.0;
  double max_bias_gyro = 0.5;
  int min_landmarks = 6;
  double vision_lost_s = 1.0;
  int warm_restart = -1;
  double warm_max_gap_s = 3.0;
  double warm_min_interval_s = 5.0;
  double warm_sigma_tilt = 0.02;
  double warm_sigma_velocity = 0.2;
  double warm_sigma_bg = 0.005;
  double max_imu_gap_s = 0.05;
  double imu_gap_sigma_accel = 1.0;
  double imu_gap_sigma_rate = 0.2;
  double restart_backoff_window_s = 1.0;
  double restart_backoff_max_s = 8.0;
  double init_sigma_position = 1e-5;
  double init_sigma_yaw = 1e-5;
  double init_sigma_omega = 0.1;
  double init_sigma_ba = 0.2;
  double init_sigma_tilt_moving = 0.05;

  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
  /// init_window_s and init_max_window_s in knots of knot_dt_ns (rounded, >= 2 and >=
  /// initKnots() respectively).
  int initKnots() const;
  int initMaxKnots() const;
};

/// The observation model of a track source (its pixel sigma and error correlation) into cfg.
void applyTrackErrorModel(BackendConfig& cfg, const io::TrackErrorModel& m);

}  // namespace gpeio::backend

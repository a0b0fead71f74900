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

/// CT-IMU's settings beyond the WNOA prior (inertial.wnoa): its projection factors.
struct CtImuConfig {
  /// Add the WNOA interpolation's own uncertainty at the observation time
  /// (wnoaInterpolationCovariance with the interval's Qc, carried to the pose's right tangent),
  /// times this scale, to the projection noise: the twin of GpImuConfig::preint_pose_uncertainty (same
  /// whitening, evaluated once when the factor is made).
  /// 0: pixel noise only (the paper); 1 (default): the WNOA posterior; other values for
  /// diagnosis. With the adaptive Qc it matters where the motion is fast: 10 s poster, 8 seeds,
  /// ANEES position / orientation 5.12 / 5.34 -> 4.29 / 4.43 and 0.300 -> 0.203 % of the path;
  /// boxes and room (Qc at its floor, where P is below 1e-7 rad^2) do not change
  /// (reports/backend/ct_interp_uncertainty.md).
  double interp_uncertainty = 1.0;
  /// A landmark's k observations in one interval share one interpolation error (their
  /// times are a few ms apart), so each gets k times the interpolation covariance: for fully
  /// correlated errors, k observations with k P together carry the information of one
  /// observation of the error (1 / (P + sigma^2 / k)), where k independent ones with P would
  /// count it k times. true (default): k P; false: P for each. Whole poster, 8 seeds: ANEES
  /// 3.68 / 5.75 -> 3.52 / 4.66 and 0.012 -> 0.010 % (reports/backend/ct_interp_uncertainty.md).
  bool interp_shared = true;
  /// The projection factors of one interval share one WNOA segment per evaluation
  /// pass (WnoaSegmentCache; bit-identical output). A bench switch: false only to measure
  /// what it saves (`gpeio bench-backend --variant ct_segment_cache=0`).
  bool segment_cache = true;
};

/// GP-IMU's settings: its preintegration and its projection factors.
struct GpImuConfig {
  GpPreintConfig preint{};  ///< the GP preintegration (its noise is taken from inertial)
  /// Add the preintegrated pose's uncertainty at the observation time to the
  /// projection noise (see PreintProjectionFactor); false: pixel noise only (the paper's,
  /// part of the paper profile, backend_settings.h).
  bool preint_pose_uncertainty = true;
  /// The projection factors also optimise the knot's bias (true), or read it as a
  /// constant per solve (false, default; see PreintProjectionFactorFixedBias: about 3x less
  /// Schur work for a pose change of 5e-4 rad per 0.01 rad/s of gyro bias error).
  bool visual_bias_jacobian = false;
  /// The bias block as above, but only for observations within this many seconds of
  /// each (re)start, while the accelerometer bias and the tilt are still entangled
  /// (0: never; visual_bias_jacobian = true overrides it). With the fixed-bias factor
  /// from the start, poster's accelerometer bias drifts while vision first enters the window
  /// (seed 5: 0.46 m/s^2 and 2.7 deg of tilt in 2 s). 10 s poster, 8 seeds: ANEES position /
  /// orientation 7.62 / 9.34 -> 4.03 / 5.37 and 0.164 -> 0.133 % of the path, the same as the
  /// bias block throughout (4.17 / 5.65) at a cost limited to the first 3 s
  /// (reports/backend/distortion_whitening.md).
  double visual_bias_jacobian_start_s = 3.0;
};

struct BackendConfig {
  Method method = Method::GpImu;
  Timestamp knot_dt_ns = 50'000'000;  ///< state grid spacing (0.05 s)
  int window_knots = 40;              ///< knots kept in the window before marginalization
  /// Diagnosis only: a triangulated landmark starts at its true point
  /// (Estimator::setLandmarkTruth; needs InitMode::GroundTruth for the same world frame).
  bool landmark_truth_init = false;
  InertialConfig inertial{};          ///< IMU noise, WNOA Qc, gravity
  CtImuConfig ct_imu{};               ///< CT-IMU only
  GpImuConfig gp_imu{};               ///< GP-IMU only

  // Vision
  CameraImuCalib calib{};             ///< camera model and T_b_c
  double pixel_sigma = 0.5;           ///< observation noise (px)
  /// The pixel noise is isotropic in the *distorted* image, where the tracker (and the
  /// simulator) measure. The projection residual lives on the undistorted normalised plane,
  /// so each observation is whitened by the distortion's 2x2 Jacobian at its measured point,
  /// diag(fx, fy) dd/dxn / sigma_px (first order). false: the plain f_mean / sigma_px scale,
  /// which over-weights the periphery of a strongly distorted lens (ECD DAVIS240C radtan
  /// k1 = -0.37: up to 2.05x in information at the image corners).
  bool whiten_distortion = true;
  double huber_px = 1.5;              ///< Huber threshold in pixel standard deviations
  int max_obs_per_interval = 3;       ///< per feature and grid interval (kept spread in time)
  /// The observation errors of one track correlate in time (estimator/backend/README.md,
  /// "Observation model"): by obs_corr_share * exp(-dt / obs_corr_time_s) for two
  /// observations dt apart. Each kept observation then counts as 1 / kappa of an independent
  /// one: its pixel variance is kappa pixel_sigma^2, kappa = 1 + obs_corr_share * (the sum of
  /// exp(-dt / obs_corr_time_s) over its landmark's earlier kept observations, plus the same
  /// sum for the later ones at the sub-sampling rate). 0: independent errors. `gpeio run`
  /// takes pixel_sigma and both from the track source (the event tracker's measured model,
  /// or a track file's `# error model` line) unless they are set.
  double obs_corr_share = 0;
  double obs_corr_time_s = 0.2;       ///< s, the correlation time of the tracker's errors
  /// 99 % for 2 dof: an observation whose error over pixel_sigma (and the pose's uncertainty)
  /// exceeds it is removed; kappa and lambda do not widen the gate.
  double chi2_gate = 9.21;
  int max_outliers_per_track = 3;     ///< a track with more gated observations is dropped
  TriangulationConfig triangulation{};
  int min_track_obs = 4;              ///< observations before a landmark is triangulated
  /// Landmarks optimised in the window at once (0: no cap); new tracks wait for a free slot.
  int max_landmarks = 80;

  // Solver
  /// Solve the window once every this many new knots (1: at every knot). The knots in
  /// between are predicted from the IMU and refined by the next solve; their estimates are
  /// output after it. Larger values trade output latency for speed.
  int solve_every_knots = 4;
  /// Cap on Gauss-Newton iterations per solve; a solve normally ends earlier, when the cost
  /// changes by less than function_tolerance. A tight cap (6) leaves the window
  /// unconverged whenever vision first enters it with the start's errors (static start:
  /// 0.2-0.3 deg of yaw the covariance no longer allows) and after fast motion; the
  /// marginalization then freezes those errors into the prior. 30 costs no measurable CPU
  /// (most solves stop at the tolerance); against 6 it gives a 10 s boxes position ANEES
  /// (6 seeds) of 9 instead of 41 (GP-IMU) and 7 instead of 98 (CT-IMU).
  int max_iterations = 30;
  /// Ceres linear solver. DENSE_SCHUR: the reduced knot system is dense anyway once the
  /// marginalization prior couples the window. ITERATIVE_SCHUR (conjugate gradients with a
  /// Schur-Jacobi preconditioner) never forms it. SPARSE_SCHUR for very long windows.
  ceres::LinearSolverType linear_solver = ceres::DENSE_SCHUR;
  /// Dense factorisations: DENSE_SCHUR's reduced system (Ceres) and the marginalization and
  /// covariance Schur complements (Marginalizer). LAPACK is the system's liblapack.so.3;
  /// tools/setup.sh installs Debian's OpenBLAS (libopenblas0-serial, single-threaded, CPU
  /// dispatch at run time; Eigen's LLT runs on SSE2 in this baseline-x86-64 build). LAPACK
  /// alone cut CT-IMU's back-end CPU to 0.82x (reports/backend/realtime.md). With ATLAS as
  /// the system LAPACK it was 1.19x instead: choose EIGEN there.
  ceres::DenseLinearAlgebraLibraryType dense_linear_algebra = ceres::LAPACK;
  int prior_rows_per_factor = 90;  ///< marginalization prior split into factors of >= this many rows
  double function_tolerance = 1e-4;     ///< relative cost change that ends a solve
  /// Levenberg-Marquardt's initial trust-region radius for every solve. Ceres' default, 1e4,
  /// damps by 1e-4 of the (Jacobi-scaled) Hessian's diagonal, far above the curvature of the
  /// window's weak directions (yaw, position, scale: the prior's information against thousands
  /// of projections), so a solve stopped by function_tolerance after ~3 steps left them
  /// unconverged and the marginalization froze the error into the prior: a whole-sequence
  /// yaw drift. With 1e8 (reports/backend/trust_region.md): whole
  /// poster GP-IMU over 8 seeds, ANEES 9.10 / 6.89 -> 2.68 / 3.02 (Hermite-interpolated ground
  /// truth), 0.015 % -> 0.007 % of the path, with fewer iterations. Rejected
  /// steps still shrink the region as usual.
  double initial_trust_region_radius = 1e8;
  /// Wall-clock cap per solve. Off by default: a wall-clock cap makes results depend on the
  /// machine load (runs must be deterministic); set it for a hard real-time budget.
  double max_solver_time_s = 1e6;
  int num_threads = 1;

  // Initialisation and failure handling
  InitMode init_mode = InitMode::Auto;
  /// Seconds of data the initialiser uses, and the length it grows to while the scale is
  /// unobservable. In seconds, not knots, so that a finer grid keeps them (counted
  /// in knots they would halve on the 0.025 s grid, where 3 of 8 10 s poster runs then lose
  /// vision at 2.4 s). Rounded to whole knots (initKnots(), initMaxKnots()).
  double init_window_s = 1.0;
  double init_max_window_s = 5.0;
  double static_gyro_std = 0.02;      ///< rad/s: below this (and accel), the start is static
  double static_accel_std = 0.15;     ///< m/s^2
  double static_max_flow_px = 2.0;    ///< and features moving less than this over 0.5 s
  /// Static start: the mean specific force of its 0.5 s measures R^T g + b_a (tilt and
  /// accelerometer bias together: a hover cannot tell them apart, but their sum is known) to
  /// this sigma, m/s^2: the mean acceleration a "static" start may still have. 0: tilt and
  /// bias get independent priors.
  double static_sigma_accel = 0.02;
  double init_min_median_depth_m = 0.3;  ///< moving start: reject a scale-collapsed solve
  double max_speed = 20.0;            ///< m/s: faster means divergence
  double max_bias_accel = 2.0;        ///< m/s^2
  double max_bias_gyro = 0.5;         ///< rad/s
  int min_landmarks = 6;              ///< fewer means vision is not constraining the window
  double vision_lost_s = 1.0;         ///< that long with fewer landmarks forces a restart
  /// After "vision lost", start the new window from the last knot's state (pose, velocity,
  /// biases; propagated with the IMU to the time vision returns, i.e. the first observation
  /// once 2 min_landmarks features have been seen again) instead of a new initialisation:
  /// the trajectory stays in the same world frame and needs no moving start in the fast
  /// motion that usually caused the loss. A failed health check (divergence, NaN) or an IMU
  /// gap still restarts from scratch.
  /// -1 (default) = on for GP-IMU, off for CT-IMU; 0 = off; 1 = on. Measured on the whole
  /// poster sequence: GP-IMU from events 8.7 m -> 0.12 m RMS (it loses vision because the
  /// front-end does, and its state is good); CT-IMU on ideal tracks 0.29 / 0.43 m -> 0.49 /
  /// 2.6 m (with the fixed Qc it loses vision because its WNOA prior cannot follow the motion,
  /// so its last state is already off). With the opt-in adaptive Qc CT-IMU gains from it
  /// (seed 1: 0.235 % -> 0.079 % of the path; reports/backend/adaptive_qc.md).
  int warm_restart = -1;
  double warm_max_gap_s = 3.0;        ///< vision back later than this: initialise anew instead
  /// Vision lost again within this time of a warm restart: initialise anew (a chain of warm
  /// restarts would accumulate the drift of every stretch without vision).
  double warm_min_interval_s = 5.0;
  double warm_sigma_tilt = 0.02;      ///< warm restart: roll/pitch prior, rad
  double warm_sigma_velocity = 0.2;   ///< warm restart: velocity prior, m/s
  double warm_sigma_bg = 0.005;       ///< warm restart: gyroscope-bias prior, rad/s
  double max_imu_gap_s = 0.05;        ///< a larger gap between IMU samples forces a restart
  /// After an IMU gap of at most warm_max_gap_s (and warm_restart not 0, for both twins: the
  /// state before a gap is as good as any), the new window starts from the last knot's state,
  /// dead-reckoned across the gap on the straight line between the samples either side of it.
  /// The true specific force and angular rate leave that line by these 1-sigma amounts, so the
  /// start's prior grows by them: position 0.5 a g^2, velocity a g, rotation w g for a gap g.
  double imu_gap_sigma_accel = 1.0;   ///< m/s^2
  double imu_gap_sigma_rate = 0.2;    ///< rad/s
  /// A failure within restart_backoff_window_s of data after the previous restart moves the
  /// next attempt on by a back-off that doubles with each such failure (from one knot up to
  /// restart_backoff_max_s) and starts again at one knot after a quiet stretch: the same
  /// failure is never re-entered at the same time, and restarts per second of data are bounded.
  double restart_backoff_window_s = 1.0;
  double restart_backoff_max_s = 8.0;
  /// First-knot prior on position and yaw: they are the gauge (unobservable), so the prior
  /// pins them, and the pose covariances are those relative to the first pose, which is what
  /// an evaluation aligned on the first pose (posyaw-first) measures. At 1e-3 the prior's own
  /// spread is up to 45 % of the position covariance on 10 s runs with mm-level errors
  /// (reports/backend/gauge_prior.md).
  double init_sigma_position = 1e-5;  ///< m
  double init_sigma_yaw = 1e-5;       ///< rad
  double init_sigma_omega = 0.1;      ///< first-knot prior: CT-IMU angular rate, rad/s
  double init_sigma_ba = 0.2;         ///< first-knot prior: accelerometer bias, m/s^2
  /// First-knot prior on roll and pitch after a moving start (rad): the linear solve's gravity
  /// direction is off by 1-3 deg on gentle starts (bias 0 assumed, algebraic residuals).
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

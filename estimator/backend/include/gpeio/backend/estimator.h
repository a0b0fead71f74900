// The sliding-window event-inertial estimator (both twins, chosen by BackendConfig::method).
//
// Usage (synchronous; a threaded wrapper lives in tools/):
//   Estimator est(cfg);
//   est.addImu(sample) ...; est.addObservation(obs) ...;   // each stream time-sorted
//   est.update();                                           // processes what the data allows
//   for (auto& e : est.takeEstimates()) ...                 // one per new knot
//
// Each update step adds the next grid knot once the IMU covers it, predicts it from the IMU,
// adds the motion factors, attaches the observations of the new interval to their landmarks
// (at most max_obs_per_interval per feature, spread in time), triangulates landmarks with
// enough parallax, solves (Ceres, Schur on landmarks), rejects outliers by a chi-square gate,
// checks the state's health and marginalizes the oldest knot when the window is full.
#pragma once

#include <deque>
#include <limits>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "gpeio/backend/backend_config.h"
#include "gpeio/backend/fusion_model.h"
#include "gpeio/backend/marginalization.h"

namespace gpeio::backend {

class Initializer;
struct WindowStart;
struct WarmStart;

/// One output state (the newest knot after its solve, or a requested time inside the newest
/// interval), with the marginal covariance of [rho; phi] of T_w_b when computed.
struct Estimate {
  NavState state;
  bool has_covariance = false;
  Mat6 pose_cov = Mat6::Zero();
  Eigen::Matrix3d vel_cov = Eigen::Matrix3d::Zero();
};

/// Statistics of one solve (every solve_every_knots knots) for the timing / factor-count
/// report; the times include the knots added since the previous solve.
struct StepStats {
  Timestamp t_ns = 0;
  double t_preint_s = 0, t_solve_s = 0, t_marg_s = 0, t_cov_s = 0, t_total_s = 0;
  int knots = 0, landmarks = 0, projection_factors = 0, motion_factors = 0;
  int solver_iterations = 0;
  int outliers_removed = 0;
  double final_cost = 0;
};

/// Diagnosis with the true landmark positions (Estimator::setLandmarkTruth): the relative depth
/// error (d_est - d_true) / d_true of landmarks as they leave the window's free variables,
/// the depth measured from the camera of their last observation in the window.
struct LandmarkDepthErrors {
  struct Sum {
    int n = 0;
    double sum = 0, sq_sum = 0;  ///< of the relative depth error
    void add(double e) { ++n, sum += e, sq_sum += e * e; }
  };
  Sum marginalized;  ///< eliminated by a marginalization
};

/// Diagnosis only (Estimator::setRecordObservations): what the window did with an observation.
struct ObservationEvent {
  enum Kind { Used, Gated, TrackDropped };
  Kind kind = Used;
  std::int64_t feature_id = 0;
  Timestamp t_ns = 0;        ///< the observation's (TrackDropped: the landmark's newest one)
  std::int64_t landmark = 0;  ///< the landmark's key (a feature gets a new one after a drop)
  double chi2 = 0;            ///< Gated: the error's chi-square over the pixel sigma
};

/// A reported failure (divergence, no features, IMU gap) and the restart that followed.
struct FailureEvent {
  Timestamp t_ns = 0;
  std::string what;
};

/// kappa of an observation at t_ns whose landmark has the (time-ordered) earlier kept
/// observations `earlier` and will be observed every spacing_s: its pixel variance over
/// pixel_sigma^2 for errors that correlate by share exp(-dt / time_s)
/// (BackendConfig::obs_corr_share; estimator/backend/README.md, "Observation model"); 1 when
/// share is 0. The estimator subtracts the track offset's share (obs_offset_share).
double correlatedNoiseScale(const std::vector<Observation>& earlier, Timestamp t_ns,
                            double share, double time_s, double spacing_s);

class Estimator {
 public:
  explicit Estimator(const BackendConfig& cfg);
  ~Estimator();
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  /// Samples must come in strictly increasing time; throws std::invalid_argument otherwise
  /// or on non-finite values.
  void addImu(const ImuSample& s);
  /// Observations must come in non-decreasing time. `pixel` is the measured (distorted) pixel;
  /// the estimator undistorts it with the configured camera.
  void addObservation(const FeatureObservation& o);
  /// addObservation for an observation whose `normalized` is already
  /// config().calib.camera.undistortToNormalized(pixel) (a front-end with the same camera
  /// computed it): the same estimates without undistorting twice.
  void addUndistortedObservation(const FeatureObservation& o);
  /// Ground-truth first state, used only with InitMode::GroundTruth.
  void setInitialState(const NavState& s);
  /// Diagnosis only: the true world points of the features, by feature id, in the frame of a
  /// ground-truth initialisation. Enables landmarkDepthErrors(); with
  /// BackendConfig::landmark_truth_init a triangulated landmark starts at its true point.
  void setLandmarkTruth(std::map<std::int64_t, Vec3> p_w_by_feature);
  const LandmarkDepthErrors& landmarkDepthErrors() const { return depth_errors_; }
  /// Diagnosis only: record every observation that enters the problem, is gated, and every
  /// track dropped for its gated observations (observationEvents(), in the order they happen).
  void setRecordObservations(bool on) { record_obs_ = on; }
  const std::vector<ObservationEvent>& observationEvents() const { return obs_events_; }
  /// Times at which poses are wanted besides the grid (each answered once its interval is solved).
  void requestTimes(const std::vector<Timestamp>& t_ns);
  /// Marks the end of the data: lets the last knots be processed without waiting for more.
  void finish();

  /// Runs as many steps as the buffered data allows. Returns the number of steps run.
  int update();

  std::vector<Estimate> takeEstimates();
  std::vector<Estimate> takeRequested();
  const std::vector<StepStats>& stats() const { return stats_; }
  const std::vector<FailureEvent>& failures() const { return failures_; }
  bool initialized() const { return initialized_; }
  const BackendConfig& config() const { return cfg_; }
  /// Body pose at t if t lies inside the current window (current estimates).
  std::optional<SE3d> poseAt(Timestamp t_ns) const;
  /// Camera pose T_w_c = poseAt(t) * T_b_c, when poseAt(t) has one.
  std::optional<SE3d> cameraPoseAt(Timestamp t_ns) const;
  /// Read access for tests and reports.
  const std::deque<KnotPtr>& knots() const { return knots_; }
  /// The window's landmarks (a triangulated one's block p_w holds its world point).
  const LandmarkMap& landmarks() const { return landmarks_; }
  /// Relative depth error of l against its true point (setLandmarkTruth), if known.
  std::optional<double> relativeDepthError(const Landmark& l) const;
  /// Compute the marginal covariance of every new estimate (costs time).
  void setComputeCovariance(bool on) { compute_cov_ = on; }
  /// Testing only: the first solve whose newest knot is at or after t_ns gets a NaN residual on
  /// that knot's pose (a fault like a non-finite factor), which fails the solve.
  void injectNonFiniteResidualForTesting(Timestamp t_ns);

  /// The first-observation drop (BackendConfig::drop_first_track_obs) remembers the ids it has
  /// seen; once more than kSeenFeaturesPruneSize are held, those silent for kSeenFeatureMemoryNs
  /// of observation time are forgotten (a forgotten id that comes back counts as a new track).
  static constexpr std::size_t kSeenFeaturesPruneSize = 1 << 14;
  static constexpr Timestamp kSeenFeatureMemoryNs = 60 * kSToNs;
  /// Ids remembered by the first-observation drop (none when it is off).
  std::size_t seenFeatureCount() const { return seen_features_.size(); }
  /// Ids whose gated observations are remembered (BackendConfig::track_outlier_memory).
  std::size_t gatedFeatureCount() const { return feature_outliers_.size(); }
  /// Whether the next observation of `feature_id` is used although the drop is on.
  bool featureSeen(std::int64_t feature_id) const { return seen_features_.count(feature_id) > 0; }

 private:
  // estimator.cpp
  /// A new window from `start`: its first knot with the start's prior.
  void startWindow(const WindowStart& start);
  void resetProblem();
  bool step();                     ///< adds the next knot; solves every solve_every_knots
  void solveWindow(StepStats st);  ///< solve, gate, check, emit, marginalize
  void addKnotBlocks(Knot& k);
  /// False when there was nothing to optimise (the summary is then not filled).
  bool solve(ceres::Solver::Summary* summary);
  /// Removes the observations whose residual cannot be evaluated (landmark at or behind the
  /// camera) and, unless unevaluable_only, those beyond the chi-square gate; returns how many.
  int rejectOutliers(bool unevaluable_only);
  /// The gated observations counted against l (BackendConfig::track_outlier_memory).
  int gatedCount(const Landmark& l) const;
  /// Gated share of the landmark's tested observations in the window (1 when max_outlier_share is 0).
  double windowGatedShare(const Landmark& l) const;
  /// A failure at t1 (why: the report): restarts warm from the newest knot when the
  /// configuration allows it (BackendConfig::warm_restart), else from scratch.
  void restartAfterFailure(Timestamp t1, std::ostringstream& why);
  /// After a failed solve: the first residual that is not finite at its starting point, named.
  std::string invalidResidual() const;
  void removeInjectedFault();
  bool healthy(std::string* why) const;
  int activeLandmarks() const;  ///< landmarks currently optimised (in the problem)
  /// Reports `why` and starts again at t_ns (from `warm` when given, else from scratch), or
  /// later by the back-off (BackendConfig::restart_backoff_window_s), which the report names.
  void restartAt(Timestamp t_ns, const std::string& why, const WarmStart* warm = nullptr);
  /// For a warm restart at t: the newest knot's state and pose covariance (when computable),
  /// into *w, with a note appended to `why`; false when the last warm restart was within
  /// warm_min_interval_s or the state is not usable.
  bool newestWarmState(Timestamp t, WarmStart* w, std::ostream& why) const;
  /// The IMU has no samples between t_before and t_after: restart after the gap, warm from the
  /// newest knot when the gap is short enough (BackendConfig::imu_gap_sigma_accel).
  void restartAfterImuGap(Timestamp t_before, Timestamp t_after);
  void emitEstimates(int n);  ///< the n newest knots (and requested times inside them)
  void trimBuffers();
  Interval* intervalByIndex(std::int64_t idx);
  const Interval* intervalByIndex(std::int64_t idx) const;
  Knot* knotByIndex(std::int64_t idx);
  // estimator_window.cpp
  void attachObservations(const Interval& iv);
  void addProjection(Landmark& l, Observation& o);
  void tryTriangulate();
  void addObservation(const FeatureObservation& o, bool undistorted);
  void addLandmarkToProblem(Landmark& l);
  void removeLandmark(std::int64_t key);
  /// 5 with a track offset (obs_offset_share > 0): [p_w; offset], else 3.
  int landmarkBlockSize() const;
  void removeOffsetPrior(Landmark& l);
  void declareKnot(Marginalizer& m, Knot& k) const;
  NavState knotState(const Knot& k) const;  ///< pose, world velocity and biases of a knot
  DenseFactorization denseFactorization() const {
    return cfg_.dense_linear_algebra == ceres::LAPACK ? DenseFactorization::Lapack
                                                      : DenseFactorization::Eigen;
  }
  void addPriorTo(Marginalizer& m) const;  ///< the current prior (if any), for elimination
  /// A landmark in the problem with all its observations; its block goes into remove and
  /// points (both eliminated: each landmark's block is independent of the others').
  void addLandmarkTo(Marginalizer& m, const Landmark& l, std::set<double*>* remove,
                     std::set<double*>* points) const;
  /// The knots, landmarks and observations the MarginalizationPolicy says leave, at once.
  void marginalizeOldest();
  void installPrior(std::unique_ptr<MarginalizationPrior> prior);  ///< replaces the current one
  void removePrior();
  /// Marginal covariances of the poses of `knots` (all in the window), in their order.
  bool poseCovariances(const std::vector<const Knot*>& knots, std::vector<Mat6>* P) const;

  BackendConfig cfg_;
  ProjectionModel proj_;
  std::unique_ptr<FusionModel> model_;
  std::unique_ptr<ceres::Problem> problem_;
  std::unique_ptr<ceres::Manifold> se3_manifold_;  // owned here, not by the problem
  std::unique_ptr<ceres::LossFunction> huber_;     // shared by all projection factors

  ImuBuffer imu_;
  std::deque<FeatureObservation> pending_obs_;  // not yet attached to an interval
  Timestamp last_obs_t_ns_ = std::numeric_limits<Timestamp>::min();
  // Ids whose first observation has arrived -> their newest observation time (drop on only).
  // Forgetting the silent ones changes nothing in practice: front-end ids are never reused and
  // come back only by re-identification within ReidConfig::keep_s (2 s), and the simulator's
  // are its landmarks' (far fewer than kSeenFeaturesPruneSize).
  std::unordered_map<std::int64_t, Timestamp> seen_features_;
  std::size_t seen_prune_at_ = kSeenFeaturesPruneSize;  // the next size that prunes
  // Gated observations per feature id over all its landmarks and the time of its newest
  // observation (track_outlier_memory on only); ids silent for kSeenFeatureMemoryNs are
  // forgotten once more than kSeenFeaturesPruneSize are held.
  struct FeatureOutliers {
    int gated = 0;
    Timestamp last_t_ns = 0;
    bool dropped = false;  ///< its landmark was dropped: later observations are refused
  };
  std::unordered_map<std::int64_t, FeatureOutliers> feature_outliers_;
  std::size_t outliers_prune_at_ = kSeenFeaturesPruneSize;
  std::int64_t undistort_failures_ = 0;
  std::vector<Timestamp> requested_;
  bool finished_ = false;
  int low_vision_knots_ = 0;  // consecutive knots of a full window with too few landmarks
  int unsolved_knots_ = 0;    // knots added since the last solve
  double pending_preint_s_ = 0, pending_total_s_ = 0;  // their time, for the next stats row

  bool initialized_ = false;
  std::unique_ptr<Initializer> init_;  // when and from what the next window starts
  Timestamp last_restart_ns_ = std::numeric_limits<Timestamp>::min();  // its requested time
  Timestamp restart_backoff_ns_ = 0;  // the next rapid failure's back-off (0: none yet)

  ParameterArena arena_;  // before knots_ and landmarks_: they live in it
  std::deque<KnotPtr> knots_;
  std::deque<Interval> intervals_;
  LandmarkMap landmarks_{arena_.resource()};  // by internal key
  std::map<std::int64_t, std::int64_t> feature_to_landmark_;  // feature id -> key
  std::int64_t next_landmark_key_ = 0;
  // The current prior; problem_ holds its row factors (prior_ids_), which point into it.
  std::unique_ptr<MarginalizationPrior> prior_;
  std::vector<ceres::ResidualBlockId> prior_ids_;
  std::map<std::int64_t, Vec3> landmark_truth_;  // by feature id (diagnosis)
  LandmarkDepthErrors depth_errors_;
  bool record_obs_ = false;
  std::vector<ObservationEvent> obs_events_;
  std::int64_t next_knot_index_ = 0;

  std::vector<Estimate> estimates_, requested_out_;
  std::vector<StepStats> stats_;
  std::vector<FailureEvent> failures_;
  bool compute_cov_ = false;
  std::optional<Timestamp> fault_at_ns_;        // injectNonFiniteResidualForTesting's time
  ceres::ResidualBlockId fault_id_ = nullptr;   // the injected residual, during one solve
  Timestamp fault_t_ns_ = 0;                    // the knot it is on
};

}  // namespace gpeio::backend

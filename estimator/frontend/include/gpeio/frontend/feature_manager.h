// Feature manager between the event tracker and the back-end (paper Sec. III: "assigns a
// global key to each feature trajectory and selectively pushes those that satisfy the
// parallax threshold to the back-end"), plus outlier gates so bad tracks never reach it.
//
// Ids: the tracker's feature ids are already global and never reused; they are kept.
//
// Gates, in order, for each incoming observation of a track:
//   1. smoothness: an alpha-beta filter (position time constant tau_pos, velocity tau_vel)
//      predicts the observation; after a warm-up of smooth_warmup_ns (track age) a track whose
//      innovation exceeds max_innovation_px is rejected (jumps inconsistent with its flow,
//      e.g. a patch latching onto a different texture). The time constants are short against
//      the camera's motion, because the prediction lags a smooth track: by about
//      a tau_pos tau_vel for an image acceleration a, and, as the filter starts at rest, by
//      about v (tau_pos + tau_vel) exp(-age / tau_vel) for a speed v. At 5 / 20 ms that was
//      2 px at 20000 px/s^2 or at 700 px/s and 20 ms of age, so in fast motion nearly every
//      track was rejected; at 2 / 5 ms it is 0.2 px at 20000 px/s^2 and 0.05 px at 2000 px/s.
//   2. epipolar RANSAC, every ransac_interval_ns of observation time: all tracks with
//      observations around both t_b = t_now - ransac_lag_ns and t_a = t_b - W are linearly
//      interpolated at t_a and t_b. The window W is the longest up to ransac_window_ns that
//      keeps at least max(ransac_min_tracks, ransac_cover_fraction x the tracks seen at t_b),
//      but at least ransac_min_window_ns: in fast motion features leave the image before they
//      span a fixed 200 ms window, and no track would ever be verified. A fundamental matrix
//      (8-point, Hartley normalised, on undistorted normalised coordinates if a camera is
//      given, pixels otherwise) is fitted with RANSAC (MSAC score, mt19937_64 seeded by
//      config) and refitted on its inliers; tracks with Sampson distance above
//      ransac_threshold_px (converted by fx when normalised) are rejected. A round is skipped
//      when fewer than ransac_min_tracks tracks qualify or the median disparity is below
//      ransac_min_disparity_px (too little motion to tell). Caveats: with a short baseline
//      the translation direction is weak (near a homography) and a wrong model can absorb a
//      few outliers (the MSAC score and a long window help); a track sliding along its
//      epipolar line is undetectable by construction. An IMU-rotation 2-point variant is not
//      implemented.
//   3. push: a track is released once it has >= min_track_length observations, has moved
//      >= min_parallax_px from its first observation, and (if RANSAC is on) was an inlier of
//      a fitted round after that (or a round found too few tracks to verify anything and
//      release_unverified_if_few_tracks is set); then its pending observations are pushed,
//      and every later one.
// Rejected ids are reported (takeRejected) so the caller can kill them in the tracker.
// Memory: pending observations per unreleased track are capped (max_pending, oldest dropped,
// the first observation kept for the parallax test); histories keep only the RANSAC window;
// lost/rejected tracks are erased.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "gpeio/core/camera.h"
#include "gpeio/core/types.h"
#include "gpeio/frontend/event_tracker.h"

namespace gpeio::frontend {

struct FeatureManagerConfig {
  double min_parallax_px = 8;  ///< paper Sec. IV-A
  int min_track_length = 4;    ///< paper Sec. IV-A
  size_t max_pending = 4000;   ///< per unreleased track

  bool smoothness_check = true;
  double max_innovation_px = 2.0;
  double tau_pos_s = 0.002;
  double tau_vel_s = 0.005;
  Timestamp smooth_warmup_ns = 20'000'000;

  bool ransac = true;
  Timestamp ransac_interval_ns = 50'000'000;
  Timestamp ransac_window_ns = 200'000'000;      ///< longest window t_b - t_a
  Timestamp ransac_min_window_ns = 50'000'000;   ///< shortest window (short-lived tracks)
  double ransac_cover_fraction = 0.75;           ///< tracks at t_b the window must keep
  Timestamp ransac_lag_ns = 10'000'000;  ///< t_b behind the newest observation time
  double ransac_threshold_px = 1.0;      ///< Sampson distance
  int ransac_iterations = 200;
  int ransac_min_tracks = 12;
  double ransac_min_disparity_px = 1.0;  ///< median |x_b - x_a|
  bool release_unverified_if_few_tracks = true;  ///< see gate 3
  std::uint64_t seed = 1;
};

struct FeatureManagerStats {
  std::uint64_t observations_in = 0;
  std::uint64_t observations_out = 0;
  std::uint64_t tracks_released = 0;
  std::uint64_t rejected_smoothness = 0;
  std::uint64_t rejected_epipolar = 0;
  std::uint64_t ransac_rounds = 0;    ///< rounds that fitted a model
  std::uint64_t ransac_skipped = 0;   ///< rounds skipped (too few tracks / too little motion)
};

enum class RejectReason { Smoothness, Epipolar };

struct RejectedTrack {
  std::int64_t feature_id = 0;
  Timestamp t_ns = 0;
  RejectReason reason = RejectReason::Smoothness;
};

class FeatureManager {
 public:
  /// camera: optional; when given, normalized coordinates are filled and RANSAC works on them.
  explicit FeatureManager(const FeatureManagerConfig& cfg,
                          std::optional<CameraModel> camera = std::nullopt);
  ~FeatureManager();

  /// Observations of one feature must come in increasing t_ns (the tracker guarantees it);
  /// throws std::invalid_argument otherwise. Observations of rejected/lost ids are ignored.
  void add(const FeatureObservation& obs);
  void add(const TrackUpdate& u) { add(u.observation()); }
  void add(const std::vector<TrackUpdate>& us) {
    for (const auto& u : us) add(u);
  }
  /// The tracker lost the feature: its data are freed (unreleased observations dropped).
  void featureLost(std::int64_t id);
  /// The tracker continues a lost id (re-identification): its later observations start a new
  /// track under the id, which passes the release gates again.
  void featureRevived(std::int64_t id);

  /// Observations released for the back-end since the last call (release order; per
  /// feature increasing time).
  std::vector<FeatureObservation> takeReady();
  /// Tracks rejected since the last call (kill them in the tracker).
  std::vector<RejectedTrack> takeRejected();

  /// Earliest t_ns among observations held back for unreleased tracks (they may still be
  /// released later); std::numeric_limits<Timestamp>::max() if none. Lets a writer that needs
  /// time order flush everything older.
  Timestamp oldestPendingTime() const;
  size_t numTracks() const;        ///< tracks currently held (pending or released)
  size_t storedObservations() const;
  const FeatureManagerStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// 8-point fundamental matrix (Hartley normalisation, rank 2 enforced) from >= 8
/// correspondences x2^T F x1 = 0. Returns false if degenerate.
bool fundamentalEightPoint(const std::vector<Eigen::Vector2d>& x1,
                           const std::vector<Eigen::Vector2d>& x2, Eigen::Matrix3d* F);
/// Null vector of an 8 x 9 design matrix: the last column of JacobiSVD's V, to the bit
/// (README.md, "RANSAC's null vector"); false if A is not finite.
bool minimalSampleNullVector(const Eigen::Matrix<double, 8, 9>& A, Eigen::Matrix<double, 9, 1>* f);
/// Squared Sampson distance of a correspondence to F.
double sampsonDistanceSq(const Eigen::Matrix3d& F, const Eigen::Vector2d& x1,
                         const Eigen::Vector2d& x2);

}  // namespace gpeio::frontend

// Event-by-event feature tracker in the style of EKLT (Gehrig et al. IJCV 2019, rpg_eklt),
// built for speed: a hand-written 4-parameter Levenberg-Marquardt per update, by default on a
// cached linearised template model (patch_linear.h; the exact cost is in patch_cost.h),
// events routed to features through a grid of feature ids, and features partitioned over a
// small thread pool.
//
// Pipeline per feature (see patch_cost.h for the cost):
//   birth     on an intensity frame (detector.h); the frame's log gradient is the template,
//             shared (std::shared_ptr) by all features born on it and freed with the last one;
//   buffer    the last batch_size events whose pixel lies in the P x P box around the feature
//             (ring buffer, fixed capacity);
//   bootstrap once the buffer holds the initial batch size: least-squares flow from the
//             events (rpg_eklt bootstrap=events), giving the flow angle phi;
//   update    once the buffer holds N_e events, every min(update_every_n_events, N_e) new
//             events in the patch: vote the last N_e events into dE, solve for
//             q = [dx, dy, theta, phi], move the feature to c - R(theta)^T (dx, dy), set
//             N_e = clamp(displacement_px * ||grad L . v_hat||_1 / contrast_hint, 5, batch_size)
//             (eq. 15) and emit an observation;
//   loss      quality = 1 - cost/2 < quality_threshold, or the patch box leaves the image,
//             or a step larger than half a patch (Diverged), or killFeature() (outlier
//             rejection in the feature manager);
//   frames    every later intensity frame verifies the feature (FrameVerifyConfig below:
//             affine alignment of the birth patch, drop / correct / re-anchor the template).
// Observation time: the midpoint of the first and last event of the batch used (rpg_eklt),
// which is where the increment dE is centred in time. The trigger time (newest event) is kept
// too. Per feature, observation times increase; across features, observations come out in
// trigger order, so t_ns may lag by up to one batch duration (sort if a file needs it).
//
// Threads: feature id k belongs to worker k % num_threads, each worker has its own routing
// grid and scans the whole event chunk. Features never interact while events are processed
// (detection only happens in addFrame), so the output is identical for any num_threads and
// any chunking: updates are merged in (trigger event index, feature id) order.
//
// Known bias (measured, see tests/frontend): with the ideal DVS model the estimate lags the
// true position along the flow by about 1.15 C px on the test texture (C = contrast
// threshold; proportional to C, independent of speed, batch size and update rate; 0.1 px at
// C = 0.1, 0.47 px at C = 0.4). Cause: a pixel fires only after a change of C since its last
// event (hysteresis), so the event pattern trails the scene; a bias of the measurement, not of
// the solver. Not compensated (the correction depends on C and on the texture).
//
// Memory is bounded by max_corners * (ring buffer + per-feature state) plus one gradient image
// per birth frame still in use; nothing grows with the sequence length.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gpeio/core/image.h"
#include "gpeio/core/types.h"
#include "gpeio/frontend/detector.h"
#include "gpeio/frontend/frame_align.h"
#include "gpeio/frontend/patch_cost.h"
#include "gpeio/frontend/patch_linear.h"

namespace gpeio::frontend {

/// Linearized: LM on the cached, linearised template model (patch_linear.h), the default;
/// GaussNewton: LM re-sampling the exact B-spline cost at every evaluation (patch_cost.h);
/// Ceres: the same exact cost through Ceres (the rpg_eklt way; speed baseline).
enum class PatchSolver { Linearized, GaussNewton, Ceres };

/// Frame-based verification (frame_align.h), run in addFrame on every frame for each feature
/// that has produced an observation: the feature's anchor patch is aligned (affine + bias) to
/// the new frame, starting from the event track extrapolated to the frame time
/// (c + v (t_frame - t_last_obs), v = low-passed track velocity) and its rotation. Then
///   drop     if the alignment fails, NCC < min_ncc (occlusion boundary, appearance change),
///            the aligned position is more than max_disagreement_px from the prediction (the
///            event track slid), the patch deformed by more than max_deformation, or one
///            quadrant of the patch pulls away by more than max_quadrant_shift_px +
///            quadrant_shift_per_speed_s |v| (two surfaces moving differently: a corner on
///            an occlusion boundary; the speed term, from the second check on, absorbs the
///            frame's motion blur);
///   correct  otherwise (correct_position): position and rotation := the frame's;
///   re-anchor when the deformation relative to the event template exceeds
///            reanchor_deformation: the new frame becomes the event template (same id;
///            c_ref := aligned position, theta := 0), so the event warp (translation +
///            rotation) matches the patch again. The reference of the verification stays the
///            birth patch, so re-anchoring never accumulates drift and a track that slides
///            keeps losing NCC against it.
/// Observations are still only produced by event updates. Defaults tuned on the simulated
/// shapes / poster / boxes scenes (reports/frontend/tracking_accuracy.md).
struct FrameVerifyConfig {
  bool enabled = true;
  double min_ncc = 0.95;
  double min_quadrant_ncc = -1;        ///< also drop if a textured quadrant's NCC is below (off)
  double max_quadrant_shift_px = 0.3;  ///< FrameAlignResult::max_quadrant_shift limit at rest
  /// The limit grows by this times the track's image speed (px/s), once the track has passed
  /// a frame check: motion blur in the frame makes one quadrant's step noisy, while a corner on
  /// an occlusion boundary stays one and is caught at a slower frame (a track that follows a
  /// wrong direction from birth is fast too, hence the first check uses the limit at rest).
  double quadrant_shift_per_speed_s = 0.002;
  double max_disagreement_px = 1.5;
  double max_deformation = 0.6;        ///< singular values of A outside [0.4, 1.6]: drop
  double reanchor_deformation = 0.05;  ///< re-anchor beyond 5 % scale/shear
  bool correct_position = true;
  double velocity_tau_s = 0.02;        ///< low-pass time constant of the track velocity
  /// Keep every check's FrameCheck (EventTracker::frameChecks; a debug output that grows with
  /// the sequence).
  bool record_checks = false;
  FrameAlignOptions align;
};

/// One frame check of one feature (FrameVerifyConfig::record_checks).
enum class FrameCheckOutcome { Kept, OutOfImage, DroppedNcc, DroppedOffset };
const char* frameCheckOutcomeName(FrameCheckOutcome o);
struct FrameCheck {
  std::int64_t feature_id = 0;
  Timestamp t_ns = 0;           ///< frame time
  Timestamp last_obs_t_ns = 0;  ///< time of the position the prediction starts from
  Timestamp birth_t_ns = 0;     ///< birth frame time: the checked patch is the birth patch ...
  Eigen::Vector2d birth_px = Eigen::Vector2d::Zero();  ///< ... around this pixel of it
  Eigen::Vector2d c_last = Eigen::Vector2d::Zero();   ///< track position at last_obs_t_ns
  Eigen::Vector2d vel = Eigen::Vector2d::Zero();      ///< track velocity used, px/s
  Eigen::Vector2d c_pred = Eigen::Vector2d::Zero();   ///< start of the alignment
  Eigen::Vector2d c_aligned = Eigen::Vector2d::Zero();  ///< its result (c_pred if it failed)
  double ncc = 0;
  int iterations = 0;
  double deformation = 0;     ///< largest |singular value - 1| of the aligned warp (0 if it failed)
  double quadrant_shift = 0;  ///< largest shift a patch quadrant pulls away, px (0 if it failed)
  double quadrant_limit = 0;  ///< the quadrant-shift limit that applied, px
  FrameCheckOutcome outcome = FrameCheckOutcome::Kept;
};

/// The quadrant-shift drop limit of a feature moving at speed_px_s in the image (px).
inline double quadrantShiftLimit(const FrameVerifyConfig& vc, double speed_px_s) {
  return vc.max_quadrant_shift_px + vc.quadrant_shift_per_speed_s * speed_px_s;
}

/// Re-identification: a track that left the image (or was lost after a frame confirmed it)
/// waits in a bank; a corner detected later near its predicted position whose frame patch
/// aligns to the track's birth patch, uniquely, continues the track under its id.
struct ReidConfig {
  bool enabled = true;
  double keep_s = 2.0;             ///< how long a lost track waits in the bank
  double search_radius_px = 20;    ///< a candidate corner is at most this far from the predicted
                                   ///< position (last one + median motion of the common tracks;
                                   ///< 20: shapes from events 28-31 % better than 10, track_set.md 10)
  double min_ncc = 0.97;           ///< NCC of the birth patch aligned to the frame at the candidate
  double max_ratio = 0.5;          ///< best (1 - NCC) at most this times the second best (unique)
  int min_frames_passed = 1;       ///< frame checks the lost track must have passed
  int min_common_tracks = 5;       ///< tracks alive at its loss and now that predict its position
};

struct TrackerConfig {
  int patch_size = 25;            ///< P (odd); rpg_eklt 25
  int batch_size = 300;           ///< max events per patch (ring capacity); eklt.conf 300
  double displacement_px = 0.6;   ///< d of the adaptive batch size; rpg_eklt 0.6
  double contrast_hint = 1.0;     ///< divides ||d grad L . v||_1 (1 = rpg_eklt, which does not divide)
  int min_batch_size = 5;         ///< lower clamp of N_e (rpg_eklt 5)
  int update_every_n_events = 20; ///< events between two patch updates of a feature (rpg_eklt's effective value)
  double quality_threshold = 0.6; ///< eklt.conf tracking_quality
  double border_margin_px = 2.0;  ///< lost when the centre is closer to the border (linear solver; the
                                  ///< others need the whole patch inside: patch_size / 2)
  double min_patch_fraction = 0.5; ///< lost when less of the patch is inside the image (linear solver)
  int max_corners = 100;          ///< features alive after a detection
  int min_corners = 60;           ///< re-detect on a frame when fewer are alive (0: first frame only)
  double log_eps = 1e-2;          ///< template is log(I + log_eps), I in [0, 1]
  int num_threads = 1;            ///< workers (the calling thread is one of them)
  int chunk_events = 65536;       ///< events per parallel chunk (one thread hand-off each)
  int grid_cell_px = 8;           ///< routing grid cell size
  PatchSolver solver = PatchSolver::Linearized;
  PatchSolverOptions solver_options;
  LinearSolverOptions linear_options;  ///< Linearized only
  double relinearize_theta = 0.1;      ///< rad; rebuild the cached model when theta drifts more
                                       ///< (theta is noisy: 0.005 rebuilt on 86% of the updates)
  /// The sensor's contrast threshold C the emitted positions are corrected for: each is moved
  /// forward along the flow by the lag of the event pattern that C's dead band predicts on the
  /// template (thresholdLagAlongFlow, README section 2); 0 = emit the solved position. Like
  /// contrast_hint, the struct does not know the sensor: gpeio track and gpeio run set it to
  /// their contrast_hint (0.3, the simulated scenes' C) unless --no-lag-lead.
  double threshold_lag_contrast = 0;
  /// px; |lead| clamped to this (0 = not clamped). Past ~0.3 px the predicted lag overshoots;
  /// 0.15 px measured best of 0.05 / 0.15 / 0.3 (reports/frontend/track_set.md, section 13)
  double threshold_lag_max_px = 0.15;
  /// After the scene rested, each pixel's first event is not used (README section 2, "A launch
  /// from rest"): the reference it crossed is the level the pixel was left at before the rest
  /// (or the sensor's start-up level) less what it leaked since, below the log intensity by an
  /// unknown part of C, so at a launch from rest ON events come early and OFF events late and
  /// the first observations lead the motion. Skipped: an event whose pixel had none for
  /// first_event_silence_s (the stream's first event counting as one for every pixel) while the
  /// scene rested less than that long ago (a bin of first_event_silence_s / 10 with fewer than
  /// first_event_rest_rate_hz events per pixel and second).
  bool first_event_skip = true;
  double first_event_silence_s = 0.5;     ///< s, > 0
  double first_event_rest_rate_hz = 1.0;  ///< events per pixel and s, > 0
  DetectorConfig detector;
  FrameVerifyConfig verify;
  ReidConfig reid;  ///< needs verify.enabled (the birth patch and the frame checks)
};

/// One tracker update = one observation of a feature.
struct TrackUpdate {
  std::int64_t feature_id = 0;
  Timestamp t_ns = 0;          ///< midpoint of the batch (observation time)
  Timestamp trigger_t_ns = 0;  ///< time of the event that triggered the update
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< distorted pixel (image of c_ref)
  float quality = 0;
  float flow_angle = 0;        ///< phi, rad, template frame
  // Diagnostics of the solve that made it (gpeio track --obs-diagnostics); no effect on tracking.
  int batch_events = 0;        ///< N_e: events of the batch voted into dE
  int evaluations = 0;         ///< cost evaluations of the LM solve
  float step_px = 0;           ///< |(dx, dy)| of the solve: the move this update made
  float theta = 0;             ///< rad, rotation of the event warp after the solve
  float batch_span_s = 0;      ///< time from the batch's first to its last event
  float age_s = 0;             ///< observation time minus the birth frame time
  int frames_passed = 0;       ///< frame checks the feature had passed
  float check_ncc = 0;         ///< NCC of its last passed frame check (0 before one)
  float check_quadrant_shift = 0;  ///< max quadrant shift of that check, px
  float check_deformation = 0;     ///< deformation of that check's warp from the birth patch
  FeatureObservation observation() const;  ///< feature_id, t_ns, pixel (normalized left zero)
};

/// FrameMismatch: dropped by the frame verification (FrameVerifyConfig).
enum class LossReason { LowQuality, LeftImage, Diverged, Killed, FrameMismatch };
const char* lossReasonName(LossReason r);

struct LostFeature {
  std::int64_t feature_id = 0;
  Timestamp t_ns = 0;  ///< time of the event (or call) that ended it
  LossReason reason = LossReason::LowQuality;
};

/// Live feature snapshot (for visualisation and tests).
struct FeatureState {
  std::int64_t feature_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Vector2d birth_pixel = Eigen::Vector2d::Zero();  ///< detected corner (birth frame)
  Timestamp birth_t_ns = 0;
  Eigen::Vector2d anchor_pixel = Eigen::Vector2d::Zero();  ///< c_ref in the current template
  Timestamp anchor_t_ns = 0;                                ///< time of the current template
  double theta = 0, phi = 0;
  float quality = 1;
  bool bootstrapped = false;
  int batch_size = 0;  ///< current N_e
};

/// How far a banked track got in the re-identification's search (the furthest step over its
/// time in the bank), for the tracks that expired unrevived (TrackerStats::reid_expired).
enum class ReidStage {
  NotSearched,      ///< no frame with detected corners while it waited
  FewCommonTracks,  ///< fewer than min_common_tracks tracks alive at its loss and now
  MotionDisagrees,  ///< the common tracks disagree on the image motion
  PredictedOutside, ///< predicted outside the part of the image where corners are detected
  NoCorner,         ///< no detected corner and no live feature within search_radius_px of it
  LiveFeatureNear,  ///< no detected corner, but a live feature within search_radius_px of it
  LowNcc,           ///< candidates, none aligned with NCC >= min_ncc
  NotUnique,        ///< NCC >= min_ncc, but not both sides' best or not clearly better (max_ratio)
  Count
};
const char* reidStageName(ReidStage s);

struct TrackerStats {
  std::uint64_t events = 0;         ///< events given to addEvents
  std::uint64_t patch_events = 0;   ///< (event, feature) pairs buffered
  std::uint64_t updates = 0;        ///< successful updates (observations)
  std::uint64_t evaluations = 0;    ///< cost evaluations over all solves
  std::uint64_t born = 0;
  std::uint64_t lost = 0;
  std::uint64_t banked = 0;   ///< lost tracks put in the re-identification bank
  std::uint64_t revived = 0;  ///< tracks continued under their id (ReidConfig)
  /// Banked tracks that expired unrevived (keep_s), by the furthest ReidStage they reached.
  std::array<std::uint64_t, size_t(ReidStage::Count)> reid_expired{};
  std::uint64_t frame_checks = 0;         ///< frame alignments run
  std::uint64_t frame_dropped_ncc = 0;    ///< dropped: failed alignment or NCC < min_ncc
  std::uint64_t frame_dropped_offset = 0; ///< dropped: disagreement or deformation too large
  std::uint64_t frame_reanchored = 0;
  double frame_mean_offset_px = 0;        ///< mean |aligned - predicted| of kept features
};

class EventTracker {
 public:
  /// Throws std::invalid_argument on a bad config (even patch, sizes <= 0, ...).
  EventTracker(int width, int height, const TrackerConfig& cfg);
  ~EventTracker();
  EventTracker(const EventTracker&) = delete;
  EventTracker& operator=(const EventTracker&) = delete;

  /// An intensity frame (values in [0, 1], width x height). Detects new features on the first
  /// frame and whenever fewer than min_corners are alive. Events before t_ns should have been
  /// added already; throws std::invalid_argument on a size mismatch.
  void addFrame(Timestamp t_ns, const ImageF& intensity);

  /// Events in non-decreasing time order (also across calls); throws std::invalid_argument
  /// naming the index if the order is violated or a coordinate is outside the image.
  void addEvents(const Event* events, size_t n);
  void addEvents(const std::vector<Event>& events) { addEvents(events.data(), events.size()); }

  /// Ends a feature (e.g. rejected as an outlier downstream). No-op for unknown ids.
  void killFeature(std::int64_t id, Timestamp t_ns);

  /// Observations produced since the last call (deterministic order, see above).
  std::vector<TrackUpdate> takeUpdates();
  /// Features lost since the last call.
  std::vector<LostFeature> takeLost();
  /// Ids continued by re-identification (ReidConfig) since the last call, in id order.
  std::vector<std::int64_t> takeRevived();

  std::vector<FeatureState> features() const;  ///< alive features, by id
  size_t numAlive() const;
  size_t bufferedEvents() const;   ///< events held in all ring buffers
  /// Lower bound of the t_ns of every update not yet produced: the oldest event held in a
  /// ring buffer, or the newest event added if the buffers are empty (min Timestamp before
  /// any event).
  Timestamp pendingTimeBound() const;
  size_t numTemplates() const;     ///< distinct gradient images still referenced
  size_t templateBytes() const;
  const TrackerStats& stats() const;
  /// Every frame check so far, by frame then feature id (FrameVerifyConfig::record_checks).
  const std::vector<FrameCheck>& frameChecks() const;
  const TrackerConfig& config() const;
  /// CPU time (s) used so far by the tracker's own worker threads (num_threads - 1 of them;
  /// the calling thread's share is not included). 0 if the platform cannot tell.
  double workerThreadsCpuSeconds() const;

 private:
  void detectOnFrame(Timestamp t_ns, const ImageF& img, std::shared_ptr<const GradientImage> tmpl);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gpeio::frontend

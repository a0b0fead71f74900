// The whole front-end as one object: event tracker (event_tracker.h) + feature manager
// (feature_manager.h), fed with frames and events in time order, emitting the
// FeatureObservation batches the back-end consumes. Used by `gpeio track`; `gpeio run` can
// drive the same object from its front-end thread.
//
// Usage (single producer thread; not thread-safe itself, the tracker may use worker threads
// internally, see TrackerConfig::num_threads):
//   frontend::Pipeline fe(camera, cfg);
//   for each item of the dataset in time order:
//     frame at t  -> fe.addFrame(t, image);      // detection on the first frame and when
//                                                 // fewer than tracker.min_corners are alive
//     events      -> fe.addEvents(ptr, n);        // any batch size, non-decreasing time
//     auto obs = fe.takeObservations();           // pushed observations (any time)
//   fe.finish();  auto rest = fe.takeObservations();
//
// Output: only observations of tracks released by the feature manager (min length, min
// parallax, smoothness and epipolar gates); pixel = the tracker's measured (distorted) pixel,
// normalized = camera.undistortToNormalized(pixel). Order: release order, per feature
// increasing t_ns; across features NOT sorted (a track's held-back observations are released
// together). Every observation returned later has t_ns >= outputTimeBound(), so a writer that
// needs global time order can buffer and flush everything older than that bound (memory then
// stays bounded by the pending window, not by the sequence length).
// Outlier rejection: ids the manager rejects are killed in the tracker right away.
// Determinism: same inputs and config => identical output (for any tracker thread count).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "gpeio/core/camera.h"
#include "gpeio/core/image.h"
#include "gpeio/core/types.h"
#include "gpeio/frontend/event_tracker.h"
#include "gpeio/frontend/feature_manager.h"

namespace gpeio::frontend {

struct PipelineConfig {
  TrackerConfig tracker;         ///< defaults as in event_tracker.h
  FeatureManagerConfig manager;  ///< defaults as in feature_manager.h
  /// Events per internal tracker call (smaller: finer interleaving of the manager; any value
  /// gives the same tracker output).
  size_t event_slice = 20000;
  bool record_tracks = false;  ///< keep a TrackRecord per track (takeEndedTracks)
  bool record_updates = false; ///< keep every tracker update (takeTrackerUpdates)
};

struct PipelineStats {
  std::uint64_t events = 0, frames = 0;
  std::uint64_t tracker_updates = 0;     ///< observations produced by the tracker
  std::uint64_t observations_out = 0;    ///< pushed (released) observations
  std::uint64_t tracks_born = 0, tracks_lost = 0, tracks_rejected = 0, tracks_released = 0;
  Timestamp last_event_t_ns = 0;
};

/// How a track ended (diagnostics): a tracker loss reason, a manager rejection, or the end
/// of the stream (finish()).
enum class TrackEnd { LowQuality, LeftImage, Diverged, FrameMismatch, Smoothness, Epipolar, StreamEnd };
const char* trackEndName(TrackEnd e);

/// One ended track (diagnostics, reports/report/track_set.py).
struct TrackRecord {
  std::int64_t feature_id = 0;
  Timestamp first_t_ns = 0, last_t_ns = 0;  ///< first and last tracker observation
  Eigen::Vector2d last_pixel = Eigen::Vector2d::Zero();
  std::uint64_t updates = 0;                ///< tracker observations
  bool released = false;                    ///< reached the back-end
  TrackEnd end = TrackEnd::StreamEnd;
};

class Pipeline {
 public:
  /// camera: size must be set (width, height > 0); throws std::invalid_argument otherwise or
  /// on a bad tracker config.
  Pipeline(const CameraModel& camera, const PipelineConfig& cfg);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// Intensity frame in [0, 1] (camera size), at or after the last event added.
  void addFrame(Timestamp t_ns, const ImageF& intensity);
  /// Events in non-decreasing time (also across calls); throws as EventTracker::addEvents.
  void addEvents(const Event* events, size_t n);
  void addEvents(const std::vector<Event>& ev) { addEvents(ev.data(), ev.size()); }
  /// End of stream: kills the remaining features (their unreleased observations are dropped).
  void finish();

  /// Observations pushed since the last call (see the order note above).
  std::vector<FeatureObservation> takeObservations();
  /// Lower bound of t_ns of every observation not yet returned (max Timestamp after finish).
  Timestamp outputTimeBound() const;

  /// Live features with their current pixel (visualisation).
  std::vector<FeatureState> features() const;
  const PipelineStats& stats() const;
  /// Tracks that ended (with at least one tracker observation) since the last call; recorded
  /// only when record_tracks is set.
  std::vector<TrackRecord> takeEndedTracks();
  /// Every tracker update (released or not) since the last call, in the tracker's order;
  /// recorded only when record_updates is set (diagnostics: gpeio track --obs-diagnostics).
  std::vector<TrackUpdate> takeTrackerUpdates();
  const EventTracker& tracker() const;
  const FeatureManager& manager() const;

 private:
  void drain();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gpeio::frontend

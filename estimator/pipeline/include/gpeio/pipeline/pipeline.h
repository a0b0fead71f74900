// The live pipeline of `gpeio run` as a library (namespace gpeio::pipeline): dataset source
// -> event front-end thread (frontend_stream.h) -> bounded observation queue -> back-end
// drive loop on the caller's thread -> estimates to a sink. Observations may instead come
// from a track file or from memory (ObservationFeed). A stop flag, checked by the reader,
// the front-end and the back-end loops, ends a run within a fraction of a second; what was
// estimated until then is still finished and delivered. Output does not depend on thread
// timing: the back-end adds the observations up to t only once the front-end has delivered
// all of them (see estimator/pipeline/README.md).
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "gpeio/backend/estimator.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/pipeline/frontend_stream.h"
#include "gpeio/pipeline/run_dataset.h"

namespace gpeio::pipeline {

/// Where the back-end's observations come from.
class ObservationFeed {
 public:
  virtual ~ObservationFeed() = default;
  /// Adds to `est`, in time order, every observation with t_ns <= t not added yet; returns
  /// how many. May wait for a producer thread to get past t (not longer than `stop` allows).
  virtual std::size_t feedUpTo(Timestamp t, backend::Estimator& est) = 0;
  /// No more feedUpTo calls: a producer thread stops and is joined; rethrows its error.
  virtual void close() {}
};

/// Observations held in memory (sorted by time), e.g. a scenario's or a bench's.
class VectorFeed final : public ObservationFeed {
 public:
  explicit VectorFeed(const std::vector<FeatureObservation>& obs) : obs_(obs) {}
  std::size_t feedUpTo(Timestamp t, backend::Estimator& est) override;

 private:
  const std::vector<FeatureObservation>& obs_;
  std::size_t next_ = 0;
};

/// A feature-track file (# gpeio tracks v1), read as the back-end goes.
class TrackFileFeed final : public ObservationFeed {
 public:
  /// Throws std::runtime_error naming the file when it is missing or its header is bad; with
  /// width and height > 0 a pixel outside that image is an error naming its line.
  explicit TrackFileFeed(const std::string& path, int width = 0, int height = 0);
  std::size_t feedUpTo(Timestamp t, backend::Estimator& est) override;

 private:
  io::TrackReader reader_;
  FeatureObservation next_;
  bool have_ = false;
};

/// The event front-end in its own thread, its sorted output in a bounded queue.
class FrontendFeed final : public ObservationFeed {
 public:
  /// Starts the thread; `stop` (may be null) is the caller's flag, polled.
  FrontendFeed(std::shared_ptr<const io::DatasetSource> source, const CameraModel& camera,
               const FrontendStreamOptions& o, std::size_t queue_bound,
               const std::atomic<bool>* stop);
  ~FrontendFeed() override;  ///< stops and joins the thread (errors are dropped)
  FrontendFeed(const FrontendFeed&) = delete;
  FrontendFeed& operator=(const FrontendFeed&) = delete;
  std::size_t feedUpTo(Timestamp t, backend::Estimator& est) override;
  /// Stops the front-end (the back-end has what it needs), joins; rethrows its error as
  /// std::runtime_error("front-end: ...").
  void close() override;
  /// Valid after close().
  const FrontendStreamStats& stats() const { return stats_; }

 private:
  struct Queue;
  bool stopped() const;
  void join();
  std::shared_ptr<const io::DatasetSource> source_;
  CameraModel camera_;  ///< the front-end's camera (its observations are undistorted with it)
  const std::size_t bound_;
  const std::atomic<bool>* stop_;
  std::atomic<bool> quit_{false};
  std::unique_ptr<Queue> q_;
  FrontendStreamStats stats_;
  std::thread thread_;
};

/// Estimates taken from the estimator after each update (and after the last).
using EstimateSink = std::function<void(std::vector<backend::Estimate>&& estimates)>;
/// Called after each update with the data time reached and the observations added so far.
using ProgressFn = std::function<void(Timestamp t_ns, std::size_t observations)>;

struct DriveResult {
  bool interrupted = false;       ///< the stop flag was set when the loop ended
  std::size_t observations = 0;   ///< observations added to the estimator
  std::size_t updates = 0;        ///< est.update() calls in the loop (the last one excluded)
};

/// The back-end cadence shared by every caller: each IMU sample up to t_stop (inclusive) is
/// added, then the feed's observations up to its time; about every 10 ms of data (sample
/// times t with t mod 10 ms < 1 ms) est.update() runs and the new estimates go to `sink`.
/// `stop` (may be null) is checked before each sample. Then the feed is closed,
/// est.finish() and a last est.update() run and the remaining estimates go to `sink`.
DriveResult driveEstimator(backend::Estimator& est, const std::vector<ImuSample>& imu,
                           Timestamp t_stop, ObservationFeed& feed,
                           const std::atomic<bool>* stop, const EstimateSink& sink,
                           const ProgressFn& progress = {});

struct PipelineOptions {
  Timestamp t_stop_ns = std::numeric_limits<Timestamp>::max();  ///< last IMU time fed (inclusive)
  std::string tracks_file;             ///< observations from this track file; empty: the front-end
  frontend::PipelineConfig frontend;   ///< front-end settings (when it runs)
  std::size_t queue_bound = 200000;    ///< queued observations at which the front-end waits
  std::size_t event_batch = 10000;     ///< events per batch pulled from the source
  std::size_t read_ahead = 8;          ///< event batches the reader thread parses ahead
  std::size_t slice_events = 10000;    ///< stream events (before decimation) per feature-manager pass
  FrontendBacklogConfig backlog;       ///< event decimation when the tracker's budget is exceeded
  double vision_outage_s = 0.5;        ///< data time without any observation reported as an outage (> 0)
  /// Throws std::invalid_argument naming the field and its value when a setting is invalid.
  void validate() const;
};

/// A stretch of the run in which no observation reached the back-end (IMU only), in IMU
/// sample times: the last sample with observations before it and the first after it (the run's
/// last sample when none came after).
struct VisionOutage {
  Timestamp from_ns = 0, to_ns = 0;
  bool to_end = false;      ///< no observation came after it
  bool imu_static = false;  ///< its IMU samples pass the static test (static_gyro_std, static_accel_std)
};

struct PipelineResult {
  DriveResult drive;
  std::vector<VisionOutage> vision_outages;  ///< longer than PipelineOptions::vision_outage_s
  bool used_frontend = false;    ///< observations came from the event front-end
  FrontendStreamStats frontend;  ///< when used_frontend
};

/// A whole run: observations from o.tracks_file or from the event front-end over the
/// dataset's events and frames, driven into `est` (configured by the caller, e.g. with
/// backendConfigFor) until o.t_stop_ns or `stop`. Throws std::runtime_error naming the file
/// for a missing track file or missing frames, and rethrows a front-end error (then the
/// estimator is left unfinished).
PipelineResult runPipeline(const RunDataset& data, backend::Estimator& est,
                           const PipelineOptions& o, const std::atomic<bool>* stop,
                           const EstimateSink& sink, const ProgressFn& progress = {});

}  // namespace gpeio::pipeline

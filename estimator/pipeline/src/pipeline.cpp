// See pipeline.h.
#include "gpeio/pipeline/pipeline.h"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace gpeio::pipeline {

namespace {
// How often a thread waiting on the queue looks at the stop flags (a signal handler can set
// them but cannot notify a condition variable).
constexpr auto kPollPeriod = std::chrono::milliseconds(50);

}  // namespace

std::size_t VectorFeed::feedUpTo(Timestamp t, backend::Estimator& est) {
  const std::size_t first = next_;
  while (next_ < obs_.size() && obs_[next_].t_ns <= t) est.addObservation(obs_[next_++]);
  return next_ - first;
}

namespace {
io::TrackReader openTrackFile(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such track file");
  return io::TrackReader(path, nullptr);
}
}  // namespace

TrackFileFeed::TrackFileFeed(const std::string& path, int width, int height)
    : reader_(openTrackFile(path)) {
  reader_.requireInImage(width, height);
  have_ = reader_.next(next_);
}

std::size_t TrackFileFeed::feedUpTo(Timestamp t, backend::Estimator& est) {
  std::size_t n = 0;
  while (have_ && next_.t_ns <= t) {
    est.addObservation(next_);
    ++n;
    have_ = reader_.next(next_);
  }
  return n;
}

/// Observations handed from the front-end thread to the back-end thread.
struct FrontendFeed::Queue {
  std::mutex m;
  std::condition_variable cv;
  std::deque<FeatureObservation> q;
  Timestamp complete_before = std::numeric_limits<Timestamp>::min();
  bool done = false;
  std::string error;
};

FrontendFeed::FrontendFeed(std::shared_ptr<const io::DatasetSource> source,
                           const CameraModel& camera, const FrontendStreamOptions& o,
                           std::size_t queue_bound, const std::atomic<bool>* stop)
    : source_(std::move(source)), camera_(camera), bound_(queue_bound), stop_(stop),
      q_(std::make_unique<Queue>()) {
  if (bound_ < 1) throw std::invalid_argument("queue_bound must be >= 1, got 0");
  thread_ = std::thread([this, camera, o] {
    Queue& queue = *q_;
    try {
      stats_ = streamFrontend(
          *source_, camera, o, [this] { return stopped(); },
          [&](std::vector<FeatureObservation>&& obs, Timestamp bound) {
            // Back-pressure: memory stays bounded when the back-end is the slower thread.
            std::unique_lock<std::mutex> lk(queue.m);
            while (!queue.cv.wait_for(lk, kPollPeriod,
                                      [&] { return queue.q.size() < bound_ || stopped(); })) {
            }
            queue.q.insert(queue.q.end(), obs.begin(), obs.end());
            queue.complete_before = bound;
            queue.cv.notify_all();
          });
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lk(queue.m);
      queue.error = e.what();
    }
    std::lock_guard<std::mutex> lk(queue.m);
    queue.done = true;
    queue.cv.notify_all();
  });
}

FrontendFeed::~FrontendFeed() { join(); }

bool FrontendFeed::stopped() const { return quit_.load() || (stop_ && stop_->load()); }

std::size_t FrontendFeed::feedUpTo(Timestamp t, backend::Estimator& est) {
  Queue& queue = *q_;
  std::unique_lock<std::mutex> lk(queue.m);
  std::size_t n = 0;
  // The front-end's feature manager undistorted every observation with camera_; the
  // back-end reuses that when its camera is the same (the same arithmetic, done once).
  const bool undistorted = camera_ == est.config().calib.camera;
  // Returns only once every observation at or before t has been delivered, so what the
  // back-end gets does not depend on how fast the front-end thread runs. The queue is sorted
  // (each delivery is, and is later than the previous bound), so taking its head while
  // waiting adds the same sequence and keeps room for the front-end (no deadlock at any
  // bound).
  for (;;) {
    while (!queue.q.empty() && queue.q.front().t_ns <= t) {
      if (undistorted) est.addUndistortedObservation(queue.q.front());
      else est.addObservation(queue.q.front());
      queue.q.pop_front();
      ++n;
    }
    if (!queue.error.empty()) throw std::runtime_error("front-end: " + queue.error);
    if (queue.done || queue.complete_before > t) break;
    queue.cv.notify_all();
    const bool woken = queue.cv.wait_for(lk, kPollPeriod, [&] {
      return queue.done || queue.complete_before > t ||
             (!queue.q.empty() && queue.q.front().t_ns <= t);
    });
    if (!woken && stopped()) break;  // the caller's loop sees the stop flag next
  }
  queue.cv.notify_all();
  return n;
}

void FrontendFeed::join() {
  if (!thread_.joinable()) return;
  quit_.store(true);  // the front-end stops reading; the back-end has what it needs
  {
    std::lock_guard<std::mutex> lk(q_->m);
    q_->q.clear();
    q_->cv.notify_all();
  }
  thread_.join();
}

void FrontendFeed::close() {
  join();
  if (!q_->error.empty()) throw std::runtime_error("front-end: " + q_->error);
}

DriveResult driveEstimator(backend::Estimator& est, const std::vector<ImuSample>& imu,
                           Timestamp t_stop, ObservationFeed& feed,
                           const std::atomic<bool>* stop, const EstimateSink& sink,
                           const ProgressFn& progress) {
  DriveResult r;
  for (const ImuSample& s : imu) {
    if (s.t_ns > t_stop) break;
    if (stop && stop->load()) break;
    est.addImu(s);
    r.observations += feed.feedUpTo(s.t_ns, est);
    if (s.t_ns % 10'000'000 < 1'000'000) {  // about every 10 ms of data
      est.update();
      ++r.updates;
      sink(est.takeEstimates());
      if (progress) progress(s.t_ns, r.observations);
    }
  }
  r.interrupted = stop && stop->load();
  feed.close();
  est.finish();
  est.update();
  sink(est.takeEstimates());
  return r;
}

namespace {
// Passes the observations through and notes the stretches of data time without any: the
// back-end then runs on the IMU alone (a blackout, a front-end that lost every track). Only
// IMU samples that brought no observation count, so a gap of the IMU itself (no samples,
// reported by the estimator) is not taken for a vision outage. An outage whose IMU samples pass
// the initializer's static test, with a mean rate at the gyro bias, is marked imu_static: an
// event camera at rest sees no events.
class OutageWatch final : public ObservationFeed {
 public:
  OutageWatch(ObservationFeed& inner, Timestamp min_ns, const std::vector<ImuSample>& imu,
              const backend::BackendConfig& cfg)
      : inner_(inner), min_ns_(min_ns), imu_(imu), static_gyro_std_(cfg.static_gyro_std),
        static_accel_std_(cfg.static_accel_std) {}
  std::size_t feedUpTo(Timestamp t, backend::Estimator& est) override {
    const std::size_t n = inner_.feedUpTo(t, est);
    if (n > 0) {
      if (longEnough()) outages_.push_back(outage(t, false));
      last_ns_ = t;
      have_last_ = true;
      have_empty_ = false;
    } else {
      // The gyro bias at the outage's start: a still camera reads only it (none before a start).
      if (!have_empty_) b_g_ = est.knots().empty() ? Vec3::Zero() : est.knots().back()->b_g();
      empty_ns_ = t;
      have_empty_ = true;
    }
    return n;
  }
  void close() override { inner_.close(); }
  /// The outages, with a last one to the end of the run if the observations stopped early.
  std::vector<VisionOutage> outages() const {
    std::vector<VisionOutage> v = outages_;
    if (longEnough()) v.push_back(outage(empty_ns_, true));
    return v;
  }

 private:
  /// IMU samples without observations for more than min_ns since the last observation.
  bool longEnough() const { return have_last_ && have_empty_ && empty_ns_ - last_ns_ > min_ns_; }
  VisionOutage outage(Timestamp to_ns, bool to_end) const {
    // The samples strictly inside the outage: the two ends brought observations.
    const ImuSpread s = imuSpread(imu_, last_ns_ + 1, to_end ? to_ns : to_ns - 1);
    // The spreads alone pass a steady turn or glide too, which an event camera sees: the mean
    // rate must be the bias.
    const bool at_rest = s.n >= 10 && s.gyro_std < static_gyro_std_ && s.accel_std < static_accel_std_ &&
                         (s.gyro_mean - b_g_).norm() < static_gyro_std_;
    return {last_ns_, to_ns, to_end, at_rest};
  }
  ObservationFeed& inner_;
  const Timestamp min_ns_;
  const std::vector<ImuSample>& imu_;
  const double static_gyro_std_, static_accel_std_;
  Timestamp last_ns_ = 0;   ///< last sample that brought observations
  Timestamp empty_ns_ = 0;  ///< last sample after it that brought none
  bool have_last_ = false, have_empty_ = false;
  Vec3 b_g_ = Vec3::Zero();  ///< the estimator's gyro bias when the outage began
  std::vector<VisionOutage> outages_;
};
}  // namespace

void PipelineOptions::validate() const {
  auto positive = [](const char* name, std::size_t v) {
    if (v < 1) throw std::invalid_argument(std::string(name) + " must be >= 1, got 0");
  };
  positive("queue_bound", queue_bound);
  positive("event_batch", event_batch);
  positive("read_ahead", read_ahead);
  positive("slice_events", slice_events);
  backlog.validate();
  if (!(std::isfinite(vision_outage_s) && vision_outage_s > 0))
    throw std::invalid_argument("vision_outage_s must be finite and > 0, got " + std::to_string(vision_outage_s));
}

PipelineResult runPipeline(const RunDataset& data, backend::Estimator& est,
                           const PipelineOptions& o, const std::atomic<bool>* stop,
                           const EstimateSink& sink, const ProgressFn& progress) {
  o.validate();
  PipelineResult res;
  if (!o.tracks_file.empty()) {
    const CameraModel& cam = est.config().calib.camera;  // a pixel outside it is refused
    TrackFileFeed feed(o.tracks_file, cam.width, cam.height);
    OutageWatch watch(feed, fromSeconds(o.vision_outage_s), data.imu, est.config());
    res.drive = driveEstimator(est, data.imu, o.t_stop_ns, watch, stop, sink, progress);
    res.vision_outages = watch.outages();
    return res;
  }
  res.used_frontend = true;
  FrontendStreamOptions fo;
  fo.frontend = o.frontend;
  // +1: the front-end reads the events at t_stop too, which the last update may use.
  const Timestamp t_max = std::numeric_limits<Timestamp>::max();
  fo.t_end_ns = o.t_stop_ns == t_max ? t_max : o.t_stop_ns + 1;
  fo.event_batch = o.event_batch;
  fo.read_ahead = o.read_ahead;
  fo.slice_events = o.slice_events;
  fo.backlog = o.backlog;
  FrontendFeed feed(data.source, frontendCamera(data, est.config().calib.camera), fo,
                    o.queue_bound, stop);
  OutageWatch watch(feed, fromSeconds(o.vision_outage_s), data.imu, est.config());
  res.drive = driveEstimator(est, data.imu, o.t_stop_ns, watch, stop, sink, progress);
  res.vision_outages = watch.outages();
  res.frontend = feed.stats();
  return res;
}

}  // namespace gpeio::pipeline

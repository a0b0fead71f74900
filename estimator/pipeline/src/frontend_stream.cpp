// See frontend_stream.h.
#include "gpeio/pipeline/frontend_stream.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace gpeio::pipeline {

namespace {
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Reads and parses the event stream in its own thread, a few batches ahead of the consumer,
// so the parsing overlaps the tracking. next() returns the batches in stream order and
// rethrows a reader error at the point of the stream where it happened.
class BatchPrefetcher {
 public:
  BatchPrefetcher(std::unique_ptr<io::EventStream> stream, std::size_t depth,
                  const std::function<bool()>& stop)
      : reader_(std::move(stream)), depth_(depth), stop_(stop), thread_([this] { run(); }) {}
  ~BatchPrefetcher() { close(); }
  bool next(std::vector<Event>& batch) {
    std::unique_lock<std::mutex> lk(m_);
    cv_.wait(lk, [&] { return !q_.empty() || finished_; });
    if (q_.empty()) {
      if (error_) {
        auto e = error_;
        error_ = nullptr;
        std::rethrow_exception(e);
      }
      return false;
    }
    batch.swap(q_.front());
    q_.pop_front();
    cv_.notify_all();
    return true;
  }
  /// Stops and joins the reader thread; returns its CPU time, s.
  double close() {
    {
      std::lock_guard<std::mutex> lk(m_);
      quit_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
    return cpu_s_;
  }

 private:
  void run() {
    const double c0 = threadCpuSeconds();
    try {
      for (;;) {
        std::vector<Event> b;
        if (stop_() || !reader_->next(b)) break;
        std::unique_lock<std::mutex> lk(m_);
        // Woken by the consumer; the timeout only bounds how late a stop request is seen.
        while (!cv_.wait_for(lk, std::chrono::milliseconds(50),
                             [&] { return q_.size() < depth_ || quit_; }))
          if (stop_()) quit_ = true;
        if (quit_) break;
        q_.push_back(std::move(b));
        cv_.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lk(m_);
      error_ = std::current_exception();
    }
    std::lock_guard<std::mutex> lk(m_);
    finished_ = true;
    cpu_s_ = threadCpuSeconds() - c0;
    cv_.notify_all();
  }
  std::unique_ptr<io::EventStream> reader_;
  const std::size_t depth_;
  const std::function<bool()>& stop_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::vector<Event>> q_;
  std::exception_ptr error_;
  bool finished_ = false, quit_ = false;
  double cpu_s_ = 0;
  std::thread thread_;  // last: starts after the members above exist
};
// The backlog policy (FrontendBacklogConfig): a leaky bucket drained at rate_hz in data time;
// an event that would take the backlog beyond rate_hz * max_lag_s is decimated.
class BacklogGate {
 public:
  explicit BacklogGate(const FrontendBacklogConfig& c)
      : rate_(c.rate_hz), depth_(c.rate_hz * c.max_lag_s) {}
  /// Removes from ev[0, n) the events the budget has no room for; returns the events kept
  /// (at the front, in order).
  std::size_t filter(Event* ev, std::size_t n, FrontendBacklogStats* st) {
    if (rate_ <= 0) return n;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Event e = ev[i];
      if (have_t_) backlog_ = std::max(0.0, backlog_ - rate_ * 1e-9 * double(e.t_ns - t_ns_));
      t_ns_ = e.t_ns;
      have_t_ = true;
      if (backlog_ + 1 > depth_) {
        if (!st->engaged) st->first_ns = e.t_ns;
        st->engaged = true;
        st->last_ns = e.t_ns;
        ++st->events_decimated;
        continue;
      }
      backlog_ += 1;
      st->max_lag_s = std::max(st->max_lag_s, backlog_ / rate_);
      ev[kept++] = e;
    }
    return kept;
  }

 private:
  const double rate_, depth_;
  double backlog_ = 0;  ///< events accepted beyond the budget so far
  Timestamp t_ns_ = 0;
  bool have_t_ = false;
};
}  // namespace

void FrontendBacklogConfig::validate() const {
  if (!(std::isfinite(rate_hz) && rate_hz >= 0))
    throw std::invalid_argument("backlog.rate_hz must be finite and >= 0 (0: no limit), got " +
                                std::to_string(rate_hz));
  if (!(std::isfinite(max_lag_s) && max_lag_s > 0))
    throw std::invalid_argument("backlog.max_lag_s must be finite and > 0, got " + std::to_string(max_lag_s));
}

std::vector<io::FrameRef> requireFrames(const io::DatasetSource& source) {
  if (!source.has(io::DatasetStream::Frames))
    throw std::runtime_error(
        source.where(io::DatasetStream::Frames) +
        ": missing; the front-end needs intensity frames for corner detection (a feature-track "
        "file runs the back-end without them)");
  std::vector<io::FrameRef> frames = source.frames();
  if (frames.empty())
    throw std::runtime_error(source.where(io::DatasetStream::Frames) + ": no frames listed");
  return frames;
}

FrontendStreamStats streamFrontend(const io::DatasetSource& source, const CameraModel& camera,
                                   const FrontendStreamOptions& opt,
                                   const std::function<bool()>& stop, const ObservationSink& sink) {
  const std::vector<io::FrameRef> stamps = requireFrames(source);
  if (opt.event_batch < 1 || opt.read_ahead < 1 || opt.slice_events < 1)
    throw std::invalid_argument(
        "front-end stream: event_batch, read_ahead and slice_events must be >= 1, got " +
        std::to_string(opt.event_batch) + ", " + std::to_string(opt.read_ahead) + " and " +
        std::to_string(opt.slice_events));
  opt.backlog.validate();
  const Timestamp t_end_ns = opt.t_end_ns;
  const double cpu0 = threadCpuSeconds();
  FrontendStreamStats st;
  frontend::Pipeline fe(camera, opt.frontend);
  io::EventStreamOptions eo;
  eo.batch_size = opt.event_batch;
  eo.width = camera.width;
  eo.height = camera.height;
  BatchPrefetcher reader(source.openEvents(eo), opt.read_ahead, stop);

  std::vector<FeatureObservation> pending;
  auto deliver = [&](Timestamp bound) {
    auto obs = fe.takeObservations();
    pending.insert(pending.end(), obs.begin(), obs.end());
    auto mid = std::partition(pending.begin(), pending.end(),
                              [&](const FeatureObservation& o) { return o.t_ns < bound; });
    std::vector<FeatureObservation> ready(pending.begin(), mid);
    pending.erase(pending.begin(), mid);
    std::stable_sort(ready.begin(), ready.end(), [](const auto& a, const auto& b) {
      return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.feature_id < b.feature_id;
    });
    st.observations += ready.size();
    sink(std::move(ready), bound);
  };
  auto timed = [&](auto&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    st.busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

  // The events go to the front-end in slices cut at fixed positions of the stream (every
  // slice_events events read, counted before decimation) and at the frames: the feature
  // manager runs at each cut, so the output does not depend on the reader's batch size.
  std::size_t next_frame = 0;
  std::uint64_t read = 0;        // events of the stream before t_end_ns taken from batches
  bool after_events = false;     // the last step gave events (not a frame) to the front-end
  std::vector<Event> batch, slice;  // slice: kept events of a slice spread over batches
  BacklogGate gate(opt.backlog);
  auto nextFrameTime = [&] {
    return next_frame < stamps.size() ? stamps[next_frame].t_ns : std::numeric_limits<Timestamp>::max();
  };
  auto addNextFrame = [&] {
    const ImageF img = source.loadFrame(stamps[next_frame]);
    timed([&] { fe.addFrame(stamps[next_frame].t_ns, img); });
    ++next_frame;
    ++st.frames;
    after_events = false;
  };
  // Gives ev[0, n) to the front-end, adding each frame at the first event at or after it.
  auto feed = [&](const Event* ev, std::size_t n) {
    std::size_t a = 0;
    while (a < n) {
      const Timestamp tf = nextFrameTime();
      std::size_t b = a;
      while (b < n && ev[b].t_ns < tf) ++b;
      if (b > a) {
        timed([&] { fe.addEvents(ev + a, b - a); });
        st.events += b - a;
        st.t_last_ns = ev[b - 1].t_ns;
        after_events = true;
        a = b;
      }
      if (a < n && tf < t_end_ns) addNextFrame();
    }
  };
  bool done = false;
  while (!done && !stop() && reader.next(batch)) {
    if (st.events == 0 && !batch.empty()) st.t_first_ns = batch.front().t_ns;
    // Events at or after t_end_ns are not read, so they are not counted as decimated either.
    const auto end = std::find_if(batch.begin(), batch.end(), [&](const Event& e) { return e.t_ns >= t_end_ns; });
    const std::size_t n_before_end = static_cast<std::size_t>(end - batch.begin());
    for (std::size_t s = 0; s < n_before_end;) {
      const std::size_t len =
          std::min<std::size_t>(n_before_end - s, opt.slice_events - read % opt.slice_events);
      Event* part = batch.data() + s;  // decimated in place: this part is not read again
      const std::size_t kept = gate.filter(part, len, &st.backlog);
      read += len;
      s += len;
      const bool complete = read % opt.slice_events == 0;
      if (complete && slice.empty()) {
        feed(part, kept);  // a whole slice in one batch: no copy
      } else {
        slice.insert(slice.end(), part, part + kept);
        if (complete) {
          feed(slice.data(), slice.size());
          slice.clear();
        }
      }
      if (complete) deliver(fe.outputTimeBound());
    }
    if (n_before_end < batch.size()) {
      done = true;
      feed(slice.data(), slice.size());
      slice.clear();
      // The first event at or after t_end_ns still brings the frame before t_end_ns that it
      // follows, when events came last.
      const Timestamp tf = nextFrameTime();
      if (after_events && batch[n_before_end].t_ns >= tf && tf < t_end_ns) addNextFrame();
    }
  }
  feed(slice.data(), slice.size());  // the stream ended inside a slice
  timed([&] { fe.finish(); });
  deliver(std::numeric_limits<Timestamp>::max());
  st.reader_cpu_s = reader.close();
  // This thread (worker 0, manager, frames), the reader thread (reading, parsing) and the
  // tracker's worker threads.
  st.workers_cpu_s = fe.tracker().workerThreadsCpuSeconds();
  st.cpu_s = threadCpuSeconds() - cpu0 + st.reader_cpu_s + st.workers_cpu_s;
  return st;
}

}  // namespace gpeio::pipeline

#include "gpeio/frontend/event_tracker.h"

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <functional>
#include <thread>

#include "tracker_worker.h"

namespace gpeio::frontend {

const char* lossReasonName(LossReason r) {
  switch (r) {
    case LossReason::LowQuality: return "low_quality";
    case LossReason::LeftImage: return "left_image";
    case LossReason::Diverged: return "diverged";
    case LossReason::Killed: return "killed";
    case LossReason::FrameMismatch: return "frame_mismatch";
  }
  return "unknown";
}

FeatureObservation TrackUpdate::observation() const {
  FeatureObservation o;
  o.feature_id = feature_id;
  o.t_ns = t_ns;
  o.pixel = pixel;
  return o;
}

struct EventTracker::Impl {
  TrackerConfig cfg;
  int width, height, half;
  std::vector<std::unique_ptr<detail::TrackerWorker>> workers;
  std::vector<std::weak_ptr<const GradientImage>> templates;
  std::vector<TrackUpdate> out_updates;
  std::vector<LostFeature> out_lost;
  std::int64_t next_id = 0;
  bool have_frame = false;
  Timestamp last_t = std::numeric_limits<Timestamp>::min();
  std::uint64_t event_counter = 0;
  std::uint64_t frame_kept = 0;  // verified features kept (running mean of the offset)
  TrackerStats stats;

  // Thread pool: workers 1..n-1 run on their own threads, worker 0 on the caller's.
  std::vector<std::thread> threads;
  std::mutex m;
  std::condition_variable cv_start, cv_done;
  std::uint64_t generation = 0;
  int pending = 0;
  bool stop = false;
  const std::function<void(int)>* task = nullptr;  ///< run by every worker w, this generation

  void threadLoop(int w) {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lk(m);
        cv_start.wait(lk, [&] { return stop || generation != seen; });
        if (stop) return;
        seen = generation;
      }
      (*task)(w);
      {
        std::lock_guard<std::mutex> lk(m);
        if (--pending == 0) cv_done.notify_one();
      }
    }
  }

  /// f(w) for every worker, worker 0 on the caller's thread, the others on theirs; returns
  /// when all are done. Workers own disjoint features, so f may change worker w only.
  void runOnWorkers(const std::function<void(int)>& f) {
    if (threads.empty()) {
      f(0);
      return;
    }
    {
      std::lock_guard<std::mutex> lk(m);
      task = &f;
      pending = int(threads.size());
      ++generation;
    }
    cv_start.notify_all();
    f(0);
    std::unique_lock<std::mutex> lk(m);
    cv_done.wait(lk, [&] { return pending == 0; });
  }

  void runChunk(const Event* ev, size_t n) {
    const std::uint64_t base = event_counter;
    runOnWorkers([&](int w) { workers[size_t(w)]->process(ev, n, base); });
    event_counter += n;
    collect();
  }

  // Merges worker outputs in (trigger event index, feature id) order: independent of threads.
  void collect() {
    std::vector<detail::PendingUpdate> all;
    std::vector<LostFeature> lost;
    for (auto& w : workers) {
      all.insert(all.end(), w->updates.begin(), w->updates.end());
      w->updates.clear();
      lost.insert(lost.end(), w->lost.begin(), w->lost.end());
      w->lost.clear();
    }
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
      return a.event_index < b.event_index ||
             (a.event_index == b.event_index && a.u.feature_id < b.u.feature_id);
    });
    std::sort(lost.begin(), lost.end(), [](const LostFeature& a, const LostFeature& b) {
      return a.t_ns < b.t_ns || (a.t_ns == b.t_ns && a.feature_id < b.feature_id);
    });
    for (auto& p : all) out_updates.push_back(p.u);
    out_lost.insert(out_lost.end(), lost.begin(), lost.end());
    stats.lost += lost.size();
    stats.patch_events = stats.updates = stats.evaluations = 0;
    for (auto& w : workers) {
      stats.patch_events += w->patch_events;
      stats.updates += w->n_updates;
      stats.evaluations += w->evaluations;
    }
  }

  size_t numAlive() const {
    size_t n = 0;
    for (const auto& w : workers) n += w->numAlive();
    return n;
  }
};

EventTracker::EventTracker(int width, int height, const TrackerConfig& cfg)
    : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0 || width > 32767 || height > 32767)
    throw std::invalid_argument("EventTracker: bad image size " + std::to_string(width) + "x" +
                                std::to_string(height));
  if (cfg.patch_size < 5 || cfg.patch_size % 2 == 0)
    throw std::invalid_argument("EventTracker: patch_size must be odd and >= 5, got " +
                                std::to_string(cfg.patch_size));
  if (cfg.batch_size < 5 || cfg.min_batch_size < 1 || cfg.min_batch_size > cfg.batch_size)
    throw std::invalid_argument("EventTracker: need 1 <= min_batch_size <= batch_size, batch_size >= 5");
  if (cfg.num_threads < 1 || cfg.num_threads > 64)
    throw std::invalid_argument("EventTracker: num_threads must be in [1, 64]");
  if (!(cfg.displacement_px > 0) || !(cfg.contrast_hint > 0) || cfg.chunk_events < 1 ||
      cfg.max_corners < 0 || cfg.min_corners < 0 || !(cfg.log_eps > 0))
    throw std::invalid_argument("EventTracker: displacement_px, contrast_hint, log_eps must be > 0, "
                                "chunk_events >= 1, corner counts >= 0");
  if (!(cfg.verify.quadrant_shift_per_speed_s >= 0) || !std::isfinite(cfg.verify.quadrant_shift_per_speed_s))
    throw std::invalid_argument("EventTracker: verify.quadrant_shift_per_speed_s must be finite and >= 0, got " +
                                std::to_string(cfg.verify.quadrant_shift_per_speed_s));
  Impl& I = *impl_;
  I.cfg = cfg;
  I.width = width;
  I.height = height;
  I.half = cfg.patch_size / 2;
  for (int w = 0; w < cfg.num_threads; ++w)
    I.workers.push_back(std::make_unique<detail::TrackerWorker>(width, height, cfg));
  for (int w = 1; w < cfg.num_threads; ++w) I.threads.emplace_back([this, w] { impl_->threadLoop(w); });
}

EventTracker::~EventTracker() {
  {
    std::lock_guard<std::mutex> lk(impl_->m);
    impl_->stop = true;
  }
  impl_->cv_start.notify_all();
  for (auto& t : impl_->threads) t.join();
}

void EventTracker::addFrame(Timestamp t_ns, const ImageF& img) {
  Impl& I = *impl_;
  if (img.width != I.width || img.height != I.height || img.data.size() != size_t(I.width) * I.height)
    throw std::invalid_argument("EventTracker::addFrame: frame at t_ns=" + std::to_string(t_ns) +
                                " is " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + ", expected " +
                                std::to_string(I.width) + "x" + std::to_string(I.height));
  I.templates.erase(std::remove_if(I.templates.begin(), I.templates.end(),
                                   [](const auto& p) { return p.expired(); }),
                    I.templates.end());
  std::shared_ptr<const GradientImage> tmpl;
  if (I.cfg.verify.enabled && I.numAlive() > 0) {
    tmpl = makeLogGradient(img, I.cfg.log_eps, t_ns);
    I.templates.push_back(tmpl);
    const std::uint64_t checks0 = I.stats.frame_checks, drop0 = I.stats.frame_dropped_ncc +
                                                                 I.stats.frame_dropped_offset;
    // Each worker verifies its own features on its thread; the counts and offsets are merged
    // in worker order, so the mean offset is summed in the same order for any thread count.
    std::vector<TrackerStats> wst(I.workers.size());
    std::vector<std::vector<double>> offsets(I.workers.size());
    I.runOnWorkers([&](int w) {
      I.workers[size_t(w)]->verifyOnFrame(tmpl, t_ns, &wst[size_t(w)], &offsets[size_t(w)]);
    });
    double off_sum = 0;
    for (size_t w = 0; w < I.workers.size(); ++w) {
      I.stats.frame_checks += wst[w].frame_checks;
      I.stats.frame_dropped_ncc += wst[w].frame_dropped_ncc;
      I.stats.frame_dropped_offset += wst[w].frame_dropped_offset;
      I.stats.frame_reanchored += wst[w].frame_reanchored;
      for (const double off : offsets[w]) off_sum += off;
    }
    const std::uint64_t kept = (I.stats.frame_checks - checks0) -
                               (I.stats.frame_dropped_ncc + I.stats.frame_dropped_offset - drop0);
    if (kept > 0) {
      const double n_prev = double(I.frame_kept);
      I.frame_kept += kept;
      I.stats.frame_mean_offset_px =
          (I.stats.frame_mean_offset_px * n_prev + off_sum) / double(I.frame_kept);
    }
    std::vector<LostFeature> lost;
    for (auto& w : I.workers) {
      lost.insert(lost.end(), w->lost.begin(), w->lost.end());
      w->lost.clear();
    }
    std::sort(lost.begin(), lost.end(), [](const LostFeature& a, const LostFeature& b) {
      return a.feature_id < b.feature_id;
    });
    I.out_lost.insert(I.out_lost.end(), lost.begin(), lost.end());
    I.stats.lost += lost.size();
  }
  const size_t alive = I.numAlive();
  const bool detect = !I.have_frame || (I.cfg.min_corners > 0 && alive < size_t(I.cfg.min_corners));
  I.have_frame = true;
  if (!detect || alive >= size_t(I.cfg.max_corners)) return;
  std::vector<Eigen::Vector2d> existing;
  for (const auto& w : I.workers)
    w->forEachAlive([&](const detail::TrackedFeature& f) { existing.push_back(f.c); });
  const auto corners = detectCorners(img, existing, I.cfg.max_corners - int(alive), I.half + 1,
                                     I.cfg.detector);
  if (corners.empty()) return;
  if (!tmpl) {
    tmpl = makeLogGradient(img, I.cfg.log_eps, t_ns);
    I.templates.push_back(tmpl);
  }
  for (const auto& c : corners) {
    auto f = std::make_unique<detail::TrackedFeature>();
    f->id = I.next_id++;
    f->tmpl = tmpl;
    f->birth_tmpl = tmpl;
    f->c_ref = c;
    f->c = c;
    f->birth_px = c;
    f->birth_t_ns = t_ns;
    f->anchor_t_ns = t_ns;
    f->last_obs_t_ns = t_ns;
    f->ring.resize(size_t(I.cfg.batch_size));
    f->n_e = detail::initialBatchSize(*f, I.half, I.cfg);
    I.workers[size_t(f->id % I.cfg.num_threads)]->addFeature(std::move(f));
    ++I.stats.born;
  }
}

void EventTracker::addEvents(const Event* ev, size_t n) {
  Impl& I = *impl_;
  Timestamp last = I.last_t;
  for (size_t i = 0; i < n; ++i) {
    if (ev[i].t_ns < last)
      throw std::invalid_argument("EventTracker::addEvents: event " + std::to_string(i) +
                                  " at t_ns=" + std::to_string(ev[i].t_ns) +
                                  " is earlier than the previous one (" + std::to_string(last) + ")");
    if (ev[i].x >= I.width || ev[i].y >= I.height)
      throw std::invalid_argument("EventTracker::addEvents: event " + std::to_string(i) + " at (" +
                                  std::to_string(ev[i].x) + ", " + std::to_string(ev[i].y) +
                                  ") is outside the " + std::to_string(I.width) + "x" +
                                  std::to_string(I.height) + " image");
    last = ev[i].t_ns;
  }
  I.last_t = last;
  I.stats.events += n;
  for (size_t s = 0; s < n; s += size_t(I.cfg.chunk_events))
    I.runChunk(ev + s, std::min(n - s, size_t(I.cfg.chunk_events)));
}

void EventTracker::killFeature(std::int64_t id, Timestamp t_ns) {
  if (id < 0) return;
  Impl& I = *impl_;
  auto& w = *I.workers[size_t(id % I.cfg.num_threads)];
  w.kill(id, t_ns);
  if (!w.lost.empty()) {
    I.out_lost.insert(I.out_lost.end(), w.lost.begin(), w.lost.end());
    I.stats.lost += w.lost.size();
    w.lost.clear();
  }
}

std::vector<TrackUpdate> EventTracker::takeUpdates() {
  std::vector<TrackUpdate> out;
  out.swap(impl_->out_updates);
  return out;
}

std::vector<LostFeature> EventTracker::takeLost() {
  std::vector<LostFeature> out;
  out.swap(impl_->out_lost);
  return out;
}

std::vector<FeatureState> EventTracker::features() const {
  std::vector<FeatureState> out;
  for (const auto& w : impl_->workers)
    w->forEachAlive([&](const detail::TrackedFeature& f) {
      FeatureState s;
      s.feature_id = f.id;
      s.pixel = f.c;
      s.birth_pixel = f.birth_px;
      s.birth_t_ns = f.birth_t_ns;
      s.anchor_pixel = f.c_ref;
      s.anchor_t_ns = f.anchor_t_ns;
      s.theta = f.theta;
      s.phi = f.phi;
      s.quality = f.quality;
      s.bootstrapped = f.bootstrapped;
      s.batch_size = f.n_e;
      out.push_back(s);
    });
  std::sort(out.begin(), out.end(),
            [](const FeatureState& a, const FeatureState& b) { return a.feature_id < b.feature_id; });
  return out;
}

size_t EventTracker::numAlive() const { return impl_->numAlive(); }

size_t EventTracker::bufferedEvents() const {
  size_t n = 0;
  for (const auto& w : impl_->workers) n += w->bufferedEvents();
  return n;
}

Timestamp EventTracker::pendingTimeBound() const {
  Timestamp t = impl_->last_t;
  for (const auto& w : impl_->workers)
    w->forEachAlive([&](const detail::TrackedFeature& f) {
      if (f.count > 0) t = std::min(t, f.newest(f.count - 1).t_ns);
    });
  return t;
}

size_t EventTracker::numTemplates() const {
  size_t n = 0;
  for (const auto& t : impl_->templates) n += t.expired() ? 0 : 1;
  return n;
}

size_t EventTracker::templateBytes() const {
  size_t n = 0;
  for (const auto& t : impl_->templates)
    if (auto p = t.lock()) n += p->bytes();
  return n;
}

double EventTracker::workerThreadsCpuSeconds() const {
  double s = 0;
  for (auto& t : impl_->threads) {
    clockid_t cid;
    timespec ts{};
    if (pthread_getcpuclockid(const_cast<std::thread&>(t).native_handle(), &cid) == 0 &&
        clock_gettime(cid, &ts) == 0)
      s += double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  }
  return s;
}

const TrackerStats& EventTracker::stats() const { return impl_->stats; }
const TrackerConfig& EventTracker::config() const { return impl_->cfg; }

}  // namespace gpeio::frontend

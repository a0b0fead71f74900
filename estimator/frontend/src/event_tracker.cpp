#include "gpeio/frontend/event_tracker.h"

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <functional>
#include <thread>

#include "tracker_worker.h"

namespace gpeio::frontend {

const char* frameCheckOutcomeName(FrameCheckOutcome o) {
  switch (o) {
    case FrameCheckOutcome::Kept: return "kept";
    case FrameCheckOutcome::OutOfImage: return "out_of_image";
    case FrameCheckOutcome::DroppedNcc: return "dropped_ncc";
    case FrameCheckOutcome::DroppedOffset: return "dropped_offset";
  }
  return "unknown";
}

const char* reidStageName(ReidStage s) {
  switch (s) {
    case ReidStage::NotSearched: return "not_searched";
    case ReidStage::FewCommonTracks: return "few_common_tracks";
    case ReidStage::MotionDisagrees: return "motion_disagrees";
    case ReidStage::PredictedOutside: return "predicted_outside";
    case ReidStage::NoCorner: return "no_corner";
    case ReidStage::LiveFeatureNear: return "live_feature_near";
    case ReidStage::LowNcc: return "low_ncc";
    case ReidStage::NotUnique: return "not_unique";
    case ReidStage::Count: break;
  }
  return "unknown";
}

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
  std::vector<detail::BankedTrack> bank;  ///< in (loss time, id) order
  std::vector<std::int64_t> out_revived;
  std::vector<FrameCheck> frame_checks;  ///< FrameVerifyConfig::record_checks
  /// Positions of the live features at each recent frame (after its detection), for the
  /// re-identification's motion prediction; the last keep_s seconds.
  struct Snapshot {
    Timestamp t_ns;
    std::vector<std::pair<std::int64_t, Eigen::Vector2d>> pos;  ///< in id order
  };
  std::deque<Snapshot> snapshots;
  std::int64_t next_id = 0;
  bool have_frame = false;
  Timestamp last_t = std::numeric_limits<Timestamp>::min();
  std::uint64_t event_counter = 0;
  // first_event_skip: per pixel the time of its last event; the scene's event count per bin.
  std::vector<Timestamp> last_event_t;
  Timestamp bin_start = 0, scene_rest_t = 0;  ///< scene_rest_t: the end of the last bin at rest
  std::uint64_t bin_count = 0;
  std::vector<Event> kept;  ///< addEvents' events without the skipped ones (when one is skipped)

  /// first_event_skip: *ev, *n become the events kept (in `kept` when one was skipped).
  void skipFirstEvents(const Event** ev_io, size_t* n_io) {
    const Event* ev = *ev_io;
    const size_t n = *n_io;
    const Timestamp silence = Timestamp(cfg.first_event_silence_s * 1e9), bin = silence / 10;
    if (last_event_t.empty()) {  // the stream's first event: as if every pixel had fired
      last_event_t.assign(size_t(width) * height, ev[0].t_ns);
      bin_start = scene_rest_t = ev[0].t_ns;
    }
    const double max_in_bin = cfg.first_event_rest_rate_hz * 1e-9 * double(bin) * width * height;
    // The events are copied into `kept` only from the first skipped one on (most batches skip
    // none and are passed on as they are).
    bool skipped = false;
    for (size_t i = 0; i < n; ++i) {
      if (ev[i].t_ns >= bin_start + bin) {
        if (double(bin_count) < max_in_bin) scene_rest_t = bin_start + bin;  // that bin was at rest
        const Timestamp bins = (ev[i].t_ns - bin_start) / bin;
        bin_start += bin * bins;
        if (bins > 1) scene_rest_t = bin_start;  // the bins between had no event
        bin_count = 0;
      }
      ++bin_count;
      Timestamp& t_last = last_event_t[size_t(ev[i].y) * width + ev[i].x];
      const bool skip = ev[i].t_ns - t_last >= silence && ev[i].t_ns - scene_rest_t <= silence;
      t_last = ev[i].t_ns;
      if (skip && !skipped) {
        kept.assign(ev, ev + i);
        skipped = true;
      } else if (!skip && skipped) {
        kept.push_back(ev[i]);
      }
    }
    if (!skipped) return;
    *ev_io = kept.data();
    *n_io = kept.size();
  }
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
    takeBanked();
    stats.patch_events = stats.updates = stats.evaluations = 0;
    for (auto& w : workers) {
      stats.patch_events += w->patch_events;
      stats.updates += w->n_updates;
      stats.evaluations += w->evaluations;
    }
  }

  // Moves the workers' newly banked tracks into the bank in (loss time, id) order: the same
  // bank for any thread count.
  void takeBanked() {
    std::vector<detail::BankedTrack> fresh;
    for (auto& w : workers) {
      for (auto& b : w->banked) fresh.push_back(std::move(b));
      w->banked.clear();
    }
    std::sort(fresh.begin(), fresh.end(), [](const auto& a, const auto& b) {
      return a.t_ns < b.t_ns || (a.t_ns == b.t_ns && a.id < b.id);
    });
    stats.banked += fresh.size();
    for (auto& b : fresh) bank.push_back(std::move(b));
  }

  using Positions = std::vector<std::pair<std::int64_t, Eigen::Vector2d>>;

  // The median image motion from a to b (id-ordered positions) of the tracks in both: NoCorner
  // (known) with *m set, or why it is unknown.
  ReidStage medianMotion(const Positions& a, const Positions& b, Eigen::Vector2d* m) const {
    std::vector<double> dx, dy;
    size_t j = 0;
    for (const auto& [id, p] : a) {
      while (j < b.size() && b[j].first < id) ++j;
      if (j < b.size() && b[j].first == id) {
        dx.push_back(b[j].second.x() - p.x());
        dy.push_back(b[j].second.y() - p.y());
      }
    }
    if (int(dx.size()) < cfg.reid.min_common_tracks) return ReidStage::FewCommonTracks;
    const auto median = [](std::vector<double> v) {  // a copy: dx[i], dy[i] stay paired
      std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    *m = Eigen::Vector2d(median(dx), median(dy));
    // The common tracks must agree on the motion (a rotation about the view axis or parallax
    // spreads it): their median deviation from it within half the search radius.
    std::vector<double> dev(dx.size());
    for (size_t i = 0; i < dx.size(); ++i) dev[i] = std::hypot(dx[i] - m->x(), dy[i] - m->y());
    if (median(dev) > 0.5 * cfg.reid.search_radius_px) return ReidStage::MotionDisagrees;
    return ReidStage::NoCorner;
  }

  // Where a banked track would be now: its position at the last frame before its loss moved
  // by the median image motion since then of the tracks alive at both frames. NoCorner (the
  // search can go on) with *pred set, or the step that failed (the motion is unknown).
  ReidStage predictPosition(const detail::BankedTrack& b, const Positions& now,
                            Eigen::Vector2d* pred) const {
    const Snapshot* ref = nullptr;
    for (const auto& s : snapshots)
      if (s.t_ns <= b.t_ns) ref = &s;
    if (!ref) return ReidStage::FewCommonTracks;
    const auto self = std::lower_bound(ref->pos.begin(), ref->pos.end(), b.id,
                                       [](const auto& a, std::int64_t id) { return a.first < id; });
    if (self == ref->pos.end() || self->first != b.id) return ReidStage::FewCommonTracks;
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    const ReidStage stage = medianMotion(ref->pos, now, &m);
    *pred = self->second + m;
    return stage;
  }

  /// The live features' positions, in id order (the same for any thread count).
  std::vector<std::pair<std::int64_t, Eigen::Vector2d>> livePositions() const {
    std::vector<std::pair<std::int64_t, Eigen::Vector2d>> pos;
    for (const auto& w : workers)
      w->forEachAlive([&](const detail::TrackedFeature& f) { pos.push_back({f.id, f.c}); });
    std::sort(pos.begin(), pos.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    return pos;
  }

  void takeSnapshot(Timestamp t_ns) {
    snapshots.push_back({t_ns, livePositions()});
    const Timestamp keep_ns = fromSeconds(cfg.reid.keep_s);
    // The oldest kept snapshot must precede every banked loss (at most keep_s old).
    while (snapshots.size() > 1 && t_ns - snapshots[1].t_ns > keep_ns) snapshots.pop_front();
  }

  // Drops the banked tracks lost more than keep_s before t_ns, counted by the step they reached
  // (EventTracker::addFrame, before detection and its re-identification).
  void expireBank(Timestamp t_ns) {
    const Timestamp keep_ns = fromSeconds(cfg.reid.keep_s);
    bank.erase(std::remove_if(bank.begin(), bank.end(),
                              [&](const detail::BankedTrack& b) {
                                const bool expired = t_ns - b.t_ns > keep_ns;
                                if (expired) ++stats.reid_expired[size_t(b.stage)];
                                return expired;
                              }),
               bank.end());
  }

  // Re-identification (ReidConfig): pairs (bank entry, corner) that are each other's best
  // aligned match, above min_ncc and clearly better than both runners-up, continue the banked
  // track at the aligned position. Matched corners are marked in *taken.
  void reidentify(Timestamp t_ns, const std::shared_ptr<const GradientImage>& frame,
                  const std::vector<Eigen::Vector2d>& corners, std::vector<char>* taken) {
    const ReidConfig& rc = cfg.reid;
    const FrameVerifyConfig& vc = cfg.verify;
    if (bank.empty() || corners.empty()) return;
    struct Pair {
      size_t b, k;
      double ncc;
      FrameAlignResult r;
    };
    std::vector<Pair> pairs;
    const double r2 = rc.search_radius_px * rc.search_radius_px;
    const Positions now = livePositions();
    for (size_t b = 0; b < bank.size(); ++b) {
      Eigen::Vector2d pred = Eigen::Vector2d::Zero();
      ReidStage reached = predictPosition(bank[b], now, &pred);
      if (reached == ReidStage::NoCorner) {
        const double lo = half + 1;  // detectCorners' border
        if (pred.x() < lo || pred.y() < lo || pred.x() > width - 1 - lo || pred.y() > height - 1 - lo)
          reached = ReidStage::PredictedOutside;
        if (std::any_of(now.begin(), now.end(),
                        [&](const auto& live) { return (live.second - pred).squaredNorm() <= r2; }))
          reached = std::max(reached, ReidStage::LiveFeatureNear);
      }
      for (size_t k = 0; reached >= ReidStage::PredictedOutside && k < corners.size(); ++k) {
        if ((corners[k] - pred).squaredNorm() > r2) continue;
        reached = std::max(reached, ReidStage::LowNcc);
        const FrameAlignResult r = alignToFrame(bank[b].falign, *frame, corners[k], bank[b].A_last, vc.align);
        if (!r.valid || affineDeformation(r.A) > vc.max_deformation) continue;
        if (detail::patchLeavesImage(r.c, half, width, height)) continue;
        if (r.ncc >= rc.min_ncc) reached = ReidStage::NotUnique;
        pairs.push_back({b, k, r.ncc, r});
      }
      bank[b].stage = std::max(bank[b].stage, reached);
    }
    // Best and second-best NCC per bank entry and per corner (first in order wins ties).
    const double none = -2;
    std::vector<double> b1(bank.size(), none), b2(bank.size(), none);
    std::vector<double> k1(corners.size(), none), k2(corners.size(), none);
    std::vector<long> bbest(bank.size(), -1), kbest(corners.size(), -1);
    for (size_t i = 0; i < pairs.size(); ++i) {
      const Pair& p = pairs[i];
      if (p.ncc > b1[p.b]) b2[p.b] = b1[p.b], b1[p.b] = p.ncc, bbest[p.b] = long(i);
      else if (p.ncc > b2[p.b]) b2[p.b] = p.ncc;
      if (p.ncc > k1[p.k]) k2[p.k] = k1[p.k], k1[p.k] = p.ncc, kbest[p.k] = long(i);
      else if (p.ncc > k2[p.k]) k2[p.k] = p.ncc;
    }
    const auto unique = [&](double best, double second) {
      return second == none || (1 - best) <= rc.max_ratio * (1 - second);
    };
    std::vector<char> revived(bank.size(), 0);
    for (size_t i = 0; i < pairs.size(); ++i) {
      const Pair& p = pairs[i];
      if (bbest[p.b] != long(i) || kbest[p.k] != long(i) || p.ncc < rc.min_ncc) continue;
      if (!unique(b1[p.b], b2[p.b]) || !unique(k1[p.k], k2[p.k])) continue;
      detail::BankedTrack& b = bank[p.b];
      auto f = std::make_unique<detail::TrackedFeature>();
      f->id = b.id;
      f->birth_tmpl = frame;  // only marks the frame it starts on: falign is the birth patch
      f->birth_px = b.birth_px;
      f->birth_t_ns = b.birth_t_ns;
      f->falign = std::move(b.falign);
      f->frames_passed = b.frames_passed;
      // The event template is this frame, anchored at the aligned position (as a re-anchor).
      f->tmpl = frame;
      f->c_ref = f->c = f->last_obs_c = p.r.c;
      f->anchor_t_ns = f->last_obs_t_ns = t_ns;
      f->A_anchor = f->A_last = p.r.A;
      start(std::move(f));
      (*taken)[p.k] = 1;
      revived[p.b] = 1;
      out_revived.push_back(b.id);
      ++stats.revived;
    }
    size_t n = 0;
    for (size_t b = 0; b < bank.size(); ++b) {
      if (revived[b]) continue;
      if (n != b) bank[n] = std::move(bank[b]);  // never a self-move: it would empty the entry
      ++n;
    }
    bank.resize(n);
  }

  // Hands a born or revived feature to its worker (by id: the same for any thread count),
  // with its event ring and first batch size.
  void start(std::unique_ptr<detail::TrackedFeature> f) {
    f->ring.resize(size_t(cfg.batch_size));
    f->n_e = detail::initialBatchSize(*f, half, cfg);
    workers[size_t(f->id % cfg.num_threads)]->addFeature(std::move(f));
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
  if (cfg.first_event_skip && (!(cfg.first_event_silence_s > 0 && cfg.first_event_silence_s <= 1e3) ||
                               !(cfg.first_event_rest_rate_hz > 0 && cfg.first_event_rest_rate_hz <= 1e6)))
    throw std::invalid_argument("EventTracker: with first_event_skip, first_event_silence_s must be in "
                                "(0, 1000] and first_event_rest_rate_hz in (0, 1e6], got " +
                                std::to_string(cfg.first_event_silence_s) + " and " +
                                std::to_string(cfg.first_event_rest_rate_hz));
  if (!(cfg.border_margin_px >= 0) || !std::isfinite(cfg.border_margin_px))
    throw std::invalid_argument("EventTracker: border_margin_px must be finite and >= 0, got " +
                                std::to_string(cfg.border_margin_px));
  if (!(cfg.threshold_lag_contrast >= 0 && cfg.threshold_lag_contrast <= 10))
    throw std::invalid_argument("EventTracker: threshold_lag_contrast must be in [0, 10], got " +
                                std::to_string(cfg.threshold_lag_contrast));
  if (!(cfg.threshold_lag_max_px >= 0) || !std::isfinite(cfg.threshold_lag_max_px))
    throw std::invalid_argument("EventTracker: threshold_lag_max_px must be finite and >= 0, got " +
                                std::to_string(cfg.threshold_lag_max_px));
  if (!(cfg.min_patch_fraction > 0 && cfg.min_patch_fraction <= 1))
    throw std::invalid_argument("EventTracker: min_patch_fraction must be in (0, 1], got " +
                                std::to_string(cfg.min_patch_fraction));
  const ReidConfig& rc = cfg.reid;
  if (!(rc.keep_s >= 0 && rc.keep_s <= 1e6) || !(rc.search_radius_px >= 0 && rc.search_radius_px <= 1e6) ||
      !(rc.min_ncc >= -1 && rc.min_ncc <= 1) || !(rc.max_ratio > 0 && rc.max_ratio <= 1) ||
      rc.min_frames_passed < 0 || rc.min_common_tracks < 1)
    throw std::invalid_argument(
        "EventTracker: reid needs keep_s and search_radius_px in [0, 1e6], min_ncc in [-1, 1], "
        "max_ratio in (0, 1], min_frames_passed >= 0, min_common_tracks >= 1; got keep_s " + std::to_string(rc.keep_s) +
        ", search_radius_px " + std::to_string(rc.search_radius_px) + ", min_ncc " +
        std::to_string(rc.min_ncc) + ", max_ratio " + std::to_string(rc.max_ratio) +
        ", min_frames_passed " + std::to_string(rc.min_frames_passed) + ", min_common_tracks " +
        std::to_string(rc.min_common_tracks));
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
    std::vector<std::vector<FrameCheck>> checks(I.workers.size());
    I.runOnWorkers([&](int w) {
      I.workers[size_t(w)]->verifyOnFrame(tmpl, t_ns, &wst[size_t(w)], &checks[size_t(w)]);
    });
    double off_sum = 0;
    for (size_t w = 0; w < I.workers.size(); ++w) {
      I.stats.frame_checks += wst[w].frame_checks;
      I.stats.frame_dropped_ncc += wst[w].frame_dropped_ncc;
      I.stats.frame_dropped_offset += wst[w].frame_dropped_offset;
      I.stats.frame_reanchored += wst[w].frame_reanchored;
      for (const FrameCheck& c : checks[w])
        if (c.outcome == FrameCheckOutcome::Kept) off_sum += (c.c_aligned - c.c_pred).norm();
      if (I.cfg.verify.record_checks)
        I.frame_checks.insert(I.frame_checks.end(), checks[w].begin(), checks[w].end());
    }
    // By feature id within the frame: the same records for any thread count.
    if (I.cfg.verify.record_checks)
      std::sort(I.frame_checks.end() - std::ptrdiff_t(I.stats.frame_checks - checks0),
                I.frame_checks.end(),
                [](const FrameCheck& a, const FrameCheck& b) { return a.feature_id < b.feature_id; });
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
    I.takeBanked();
  }
  // Expiry before the search (an expired track is not matched), once per frame whether or not
  // corners are detected, so every banked track is counted by the step it reached.
  if (I.cfg.reid.enabled && I.cfg.verify.enabled) I.expireBank(t_ns);
  detectOnFrame(t_ns, img, tmpl);
  if (I.cfg.reid.enabled && I.cfg.verify.enabled) I.takeSnapshot(t_ns);
}

void EventTracker::detectOnFrame(Timestamp t_ns, const ImageF& img,
                                 std::shared_ptr<const GradientImage> tmpl) {
  Impl& I = *impl_;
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
  std::vector<char> taken(corners.size(), 0);
  if (I.cfg.reid.enabled && I.cfg.verify.enabled) I.reidentify(t_ns, tmpl, corners, &taken);
  for (size_t k = 0; k < corners.size(); ++k) {
    if (taken[k]) continue;
    const Eigen::Vector2d& c = corners[k];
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
    f->last_obs_c = c;
    I.start(std::move(f));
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
  if (I.cfg.first_event_skip && n > 0) I.skipFirstEvents(&ev, &n);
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

std::vector<std::int64_t> EventTracker::takeRevived() {
  std::vector<std::int64_t> out;
  out.swap(impl_->out_revived);
  std::sort(out.begin(), out.end());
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
const std::vector<FrameCheck>& EventTracker::frameChecks() const { return impl_->frame_checks; }
const TrackerConfig& EventTracker::config() const { return impl_->cfg; }

}  // namespace gpeio::frontend

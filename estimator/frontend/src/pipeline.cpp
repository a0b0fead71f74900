#include "gpeio/frontend/pipeline.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace gpeio::frontend {

struct Pipeline::Impl {
  Impl(const CameraModel& cam, const PipelineConfig& c)
      : cfg(c), camera(cam), tracker(cam.width, cam.height, c.tracker), manager(c.manager, cam) {}
  PipelineConfig cfg;
  CameraModel camera;
  EventTracker tracker;
  FeatureManager manager;
  std::vector<FeatureObservation> out;
  PipelineStats stats;
  bool finished = false;
  std::unordered_map<std::int64_t, TrackRecord> live;  ///< record_tracks only
  std::vector<TrackRecord> ended;
  std::vector<TrackUpdate> updates;  ///< record_updates only
  void endTrack(std::int64_t id, TrackEnd e) {
    auto it = live.find(id);
    if (it == live.end()) return;
    it->second.end = e;
    ended.push_back(it->second);
    live.erase(it);
  }
};

const char* trackEndName(TrackEnd e) {
  switch (e) {
    case TrackEnd::LowQuality: return "low_quality";
    case TrackEnd::LeftImage: return "left_image";
    case TrackEnd::Diverged: return "diverged";
    case TrackEnd::FrameMismatch: return "frame_mismatch";
    case TrackEnd::Smoothness: return "smoothness";
    case TrackEnd::Epipolar: return "epipolar";
    case TrackEnd::StreamEnd: return "stream_end";
  }
  return "?";
}

namespace {
const CameraModel& checkedCamera(const CameraModel& cam) {
  if (cam.width <= 0 || cam.height <= 0)
    throw std::invalid_argument("frontend::Pipeline: camera size not set (" +
                                std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                                ")");
  return cam;
}
}  // namespace

Pipeline::Pipeline(const CameraModel& camera, const PipelineConfig& cfg)
    : impl_(std::make_unique<Impl>(checkedCamera(camera), cfg)) {
  if (cfg.event_slice == 0) throw std::invalid_argument("frontend::Pipeline: event_slice must be > 0");
}

Pipeline::~Pipeline() = default;

void Pipeline::drain() {
  Impl& I = *impl_;
  auto updates = I.tracker.takeUpdates();
  I.stats.tracker_updates += updates.size();
  if (I.cfg.record_updates) I.updates.insert(I.updates.end(), updates.begin(), updates.end());
  if (I.cfg.record_tracks) {
    for (const auto& u : updates) {
      auto [it, fresh] = I.live.try_emplace(u.feature_id);
      TrackRecord& r = it->second;
      if (fresh) r.feature_id = u.feature_id, r.first_t_ns = u.t_ns;
      r.last_t_ns = u.t_ns;
      r.last_pixel = u.pixel;
      ++r.updates;
    }
  }
  I.manager.add(updates);
  std::vector<std::pair<std::int64_t, TrackEnd>> ends;  // closed after this drain's release
  for (const auto& l : I.tracker.takeLost()) {
    I.manager.featureLost(l.feature_id);
    ++I.stats.tracks_lost;
    const TrackEnd e = l.reason == LossReason::LeftImage       ? TrackEnd::LeftImage
                       : l.reason == LossReason::Diverged      ? TrackEnd::Diverged
                       : l.reason == LossReason::FrameMismatch ? TrackEnd::FrameMismatch
                       : l.reason == LossReason::Killed        ? TrackEnd::StreamEnd
                                                               : TrackEnd::LowQuality;
    ends.emplace_back(l.feature_id, e);
  }
  for (const auto& r : I.manager.takeRejected()) {
    I.tracker.killFeature(r.feature_id, r.t_ns);
    ++I.stats.tracks_rejected;
    ends.emplace_back(r.feature_id, r.reason == RejectReason::Epipolar ? TrackEnd::Epipolar : TrackEnd::Smoothness);
  }
  for (const auto& l : I.tracker.takeLost()) {  // the kills just made
    I.manager.featureLost(l.feature_id);
    ++I.stats.tracks_lost;
  }
  auto ready = I.manager.takeReady();
  I.stats.observations_out += ready.size();
  I.out.insert(I.out.end(), ready.begin(), ready.end());
  if (I.cfg.record_tracks) {
    for (const auto& o : ready) {
      auto it = I.live.find(o.feature_id);
      if (it != I.live.end()) it->second.released = true;
    }
    for (const auto& [id, e] : ends) I.endTrack(id, e);
  }
  I.stats.tracks_born = I.tracker.stats().born;
  I.stats.tracks_released = I.manager.stats().tracks_released;
}

void Pipeline::addFrame(Timestamp t_ns, const ImageF& intensity) {
  if (impl_->finished) throw std::logic_error("frontend::Pipeline::addFrame after finish()");
  impl_->tracker.addFrame(t_ns, intensity);
  ++impl_->stats.frames;
  drain();  // the losses of the frame check reach the manager before the revivals
  for (const std::int64_t id : impl_->tracker.takeRevived()) impl_->manager.featureRevived(id);
}

void Pipeline::addEvents(const Event* ev, size_t n) {
  Impl& I = *impl_;
  if (I.finished) throw std::logic_error("frontend::Pipeline::addEvents after finish()");
  for (size_t s = 0; s < n; s += I.cfg.event_slice) {
    const size_t m = std::min(n - s, I.cfg.event_slice);
    I.tracker.addEvents(ev + s, m);
    I.stats.events += m;
    I.stats.last_event_t_ns = ev[s + m - 1].t_ns;
    drain();
  }
}

void Pipeline::finish() {
  Impl& I = *impl_;
  if (I.finished) return;
  drain();
  for (const auto& f : I.tracker.features()) I.tracker.killFeature(f.feature_id, I.stats.last_event_t_ns);
  drain();
  I.finished = true;
}

std::vector<FeatureObservation> Pipeline::takeObservations() {
  std::vector<FeatureObservation> o;
  o.swap(impl_->out);
  return o;
}

Timestamp Pipeline::outputTimeBound() const {
  const Impl& I = *impl_;
  if (I.finished) return std::numeric_limits<Timestamp>::max();
  Timestamp t = I.manager.oldestPendingTime();
  if (!I.out.empty())
    for (const auto& o : I.out) t = std::min(t, o.t_ns);
  if (I.stats.events > 0) t = std::min(t, I.tracker.pendingTimeBound());
  else t = std::numeric_limits<Timestamp>::min();
  return t;
}

std::vector<TrackRecord> Pipeline::takeEndedTracks() {
  std::vector<TrackRecord> r;
  r.swap(impl_->ended);
  return r;
}

std::vector<TrackUpdate> Pipeline::takeTrackerUpdates() {
  std::vector<TrackUpdate> r;
  r.swap(impl_->updates);
  return r;
}

std::vector<FeatureState> Pipeline::features() const { return impl_->tracker.features(); }
const PipelineStats& Pipeline::stats() const { return impl_->stats; }
const EventTracker& Pipeline::tracker() const { return impl_->tracker; }
const FeatureManager& Pipeline::manager() const { return impl_->manager; }

}  // namespace gpeio::frontend

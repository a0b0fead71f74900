#include "gpeio/frontend/pipeline.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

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
};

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
  I.manager.add(updates);
  for (const auto& l : I.tracker.takeLost()) {
    I.manager.featureLost(l.feature_id);
    ++I.stats.tracks_lost;
  }
  for (const auto& r : I.manager.takeRejected()) {
    I.tracker.killFeature(r.feature_id, r.t_ns);
    ++I.stats.tracks_rejected;
  }
  for (const auto& l : I.tracker.takeLost()) {  // the kills just made
    I.manager.featureLost(l.feature_id);
    ++I.stats.tracks_lost;
  }
  auto ready = I.manager.takeReady();
  I.stats.observations_out += ready.size();
  I.out.insert(I.out.end(), ready.begin(), ready.end());
  I.stats.tracks_born = I.tracker.stats().born;
  I.stats.tracks_released = I.manager.stats().tracks_released;
}

void Pipeline::addFrame(Timestamp t_ns, const ImageF& intensity) {
  if (impl_->finished) throw std::logic_error("frontend::Pipeline::addFrame after finish()");
  impl_->tracker.addFrame(t_ns, intensity);
  ++impl_->stats.frames;
  drain();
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

std::vector<FeatureState> Pipeline::features() const { return impl_->tracker.features(); }
const PipelineStats& Pipeline::stats() const { return impl_->stats; }
const EventTracker& Pipeline::tracker() const { return impl_->tracker; }
const FeatureManager& Pipeline::manager() const { return impl_->manager; }

}  // namespace gpeio::frontend

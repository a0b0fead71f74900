#include "tracker_worker.h"

#include <algorithm>
#include <cmath>

namespace gpeio::frontend::detail {

int initialBatchSize(const TrackedFeature& f, int half, const TrackerConfig& cfg) {
  const GradientImage& t = *f.tmpl;
  double s = 0;
  const int x0 = int(std::lround(f.c_ref.x())), y0 = int(std::lround(f.c_ref.y()));
  for (int y = y0 - half; y <= y0 + half; ++y)
    for (int x = x0 - half; x <= x0 + half; ++x)
      if (x >= 0 && y >= 0 && x < t.width && y < t.height) s += std::hypot(t.gx(x, y), t.gy(x, y));
  const double n = cfg.displacement_px * (2.0 / kPi) * s / cfg.contrast_hint;
  return std::clamp(int(std::lround(n)), cfg.min_batch_size, cfg.batch_size);
}

TrackerWorker::TrackerWorker(int width, int height, const TrackerConfig& cfg)
    : width_(width), height_(height), half_(cfg.patch_size / 2), cfg_(cfg) {
  cell_px_ = std::max(4, cfg.grid_cell_px);
  cells_x_ = (width + cell_px_ - 1) / cell_px_;
  cells_y_ = (height + cell_px_ - 1) / cell_px_;
  cells_.resize(size_t(cells_x_) * cells_y_);
  // Cell of every pixel row / column: no integer division per event.
  cell_of_x_.resize(size_t(width));
  for (int x = 0; x < width; ++x) cell_of_x_[size_t(x)] = x / cell_px_;
  cell_of_y_.resize(size_t(height));
  for (int y = 0; y < height; ++y) cell_of_y_[size_t(y)] = (y / cell_px_) * cells_x_;
  dE_.assign(size_t(cfg.patch_size) * cfg.patch_size, 0.f);
  hist_.assign(size_t(cfg.patch_size + 1) * (cfg.patch_size + 1), 0.f);
}

size_t TrackerWorker::numAlive() const {
  size_t n = 0;
  forEachAlive([&](const TrackedFeature&) { ++n; });
  return n;
}

size_t TrackerWorker::bufferedEvents() const {
  size_t n = 0;
  forEachAlive([&](const TrackedFeature& f) { n += f.count; });
  return n;
}

void TrackerWorker::addFeature(std::unique_ptr<TrackedFeature> f) {
  int slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
    slots_[slot] = std::move(f);
  } else {
    slot = int(slots_.size());
    slots_.push_back(std::move(f));
    centre_.emplace_back();
  }
  regrid(slot);
}

void TrackerWorker::unregister(int slot) {
  TrackedFeature& f = *slots_[slot];
  for (int cy = f.cell_y0; cy <= f.cell_y1; ++cy)
    for (int cx = f.cell_x0; cx <= f.cell_x1; ++cx) {
      auto& v = cells_[size_t(cy) * cells_x_ + cx];
      v.erase(std::remove(v.begin(), v.end(), slot), v.end());
    }
  f.cell_x0 = f.cell_y0 = 0;
  f.cell_x1 = f.cell_y1 = -1;
}

void TrackerWorker::regrid(int slot) {
  TrackedFeature& f = *slots_[slot];
  centre_[size_t(slot)] = {f.c.x(), f.c.y()};
  const double r = half_ + 1;
  const int x0 = std::clamp(int(std::floor((f.c.x() - r) / cell_px_)), 0, cells_x_ - 1);
  const int x1 = std::clamp(int(std::floor((f.c.x() + r) / cell_px_)), 0, cells_x_ - 1);
  const int y0 = std::clamp(int(std::floor((f.c.y() - r) / cell_px_)), 0, cells_y_ - 1);
  const int y1 = std::clamp(int(std::floor((f.c.y() + r) / cell_px_)), 0, cells_y_ - 1);
  if (x0 == f.cell_x0 && x1 == f.cell_x1 && y0 == f.cell_y0 && y1 == f.cell_y1) return;
  unregister(slot);
  for (int cy = y0; cy <= y1; ++cy)
    for (int cx = x0; cx <= x1; ++cx) cells_[size_t(cy) * cells_x_ + cx].push_back(slot);
  f.cell_x0 = x0;
  f.cell_x1 = x1;
  f.cell_y0 = y0;
  f.cell_y1 = y1;
}

void TrackerWorker::remove(int slot, Timestamp t_ns, LossReason why) {
  unregister(slot);
  TrackedFeature& f = *slots_[slot];
  // Frame mismatches and manager rejections (Killed) are bad tracks: never revived.
  const bool good = why == LossReason::LeftImage || why == LossReason::LowQuality ||
                    why == LossReason::Diverged;
  if (cfg_.reid.enabled && good && f.falign.valid && f.birth_tmpl &&
      f.frames_passed >= cfg_.reid.min_frames_passed) {
    BankedTrack b;
    b.id = f.id;
    b.t_ns = t_ns;
    b.c = f.c;
    b.birth_px = f.birth_px;
    b.birth_t_ns = f.birth_t_ns;
    b.falign = std::move(f.falign);
    b.A_last = f.A_last;
    b.frames_passed = f.frames_passed;
    banked.push_back(std::move(b));
  }
  lost.push_back({f.id, t_ns, why});
  slots_[slot].reset();  // frees the ring buffer and drops the template reference
  free_slots_.push_back(slot);
}

void TrackerWorker::kill(std::int64_t id, Timestamp t_ns) {
  for (size_t s = 0; s < slots_.size(); ++s)
    if (slots_[s] && slots_[s]->id == id) {
      remove(int(s), t_ns, LossReason::Killed);
      return;
    }
}

int TrackerWorker::buildPatch(const TrackedFeature& f, int n, Timestamp* t_first,
                              Timestamp* t_last, Timestamp* t_median) {
  const int P = cfg_.patch_size, Q = P + 1;
  const int m = int(std::min<size_t>(size_t(n), f.count));
  // Event pixels are integers, so every event of the batch has the same sub-pixel offset
  // (fx, fy) from the patch grid: sum the polarities per pixel first (histogram over the
  // grid cells ix, iy in [-1, P-1], exact small integers), then vote the histogram
  // bilinearly into dE in one dense, vectorisable pass. The same dE as voting every event,
  // up to the float rounding of the sums.
  const double ox = half_ - f.c.x(), oy = half_ - f.c.y();
  const double fox = std::floor(ox), foy = std::floor(oy);
  const int hx0 = int(fox) + 1, hy0 = int(foy) + 1;  // histogram column = e.x + hx0
  float* H = hist_.data();
  std::fill(hist_.begin(), hist_.end(), 0.f);
  int used = 0;
  // The m newest events are ring[head - m, head) modulo the capacity: at most two contiguous
  // runs. The histogram sums small integers (exact in float), so their order is free.
  const BufferedEvent* ring = f.ring.data();
  const size_t cap = f.ring.size(), mm = size_t(m);
  const size_t n1 = std::min(mm, f.head);  // [head - n1, head)
  auto vote = [&](const BufferedEvent* e, const BufferedEvent* end) {
    for (; e != end; ++e) {
      const int hx = e->x + hx0, hy = e->y + hy0;
      if (unsigned(hx) > unsigned(P) || unsigned(hy) > unsigned(P)) continue;
      H[hy * Q + hx] += float(e->p);
      ++used;
    }
  };
  vote(ring + (f.head - n1), ring + f.head);
  vote(ring + (cap - (mm - n1)), ring + cap);  // the older run, at the end of the ring
  const float fx = float(ox - fox), fy = float(oy - foy);
  const float w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
  // dE(X, Y) = w00 H(X, Y) + w10 H(X-1, Y) + w01 H(X, Y-1) + w11 H(X-1, Y-1), H(ix, iy) at
  // hist_[(iy + 1) Q + ix + 1].
  float* dE = dE_.data();
  for (int y = 0; y < P; ++y) {
    const float* __restrict h0 = H + size_t(y) * Q;  // iy = y - 1
    const float* __restrict h1 = h0 + Q;             // iy = y
    float* __restrict out = dE + size_t(y) * P;
    for (int x = 0; x < P; ++x)
      out[x] = w00 * h1[x + 1] + w10 * h1[x] + w01 * h0[x + 1] + w11 * h0[x];
  }
  if (m > 0) {
    *t_last = f.newest(0).t_ns;
    *t_first = f.newest(size_t(m - 1)).t_ns;
    *t_median = f.newest(size_t(m / 2)).t_ns;
  }
  return used;
}

PatchRect TrackerWorker::insideRect(const Eigen::Vector2d& c) const {
  // Grid pixel i is image column c.x + i - half: inside when both of its bilinear neighbours are.
  const int P = cfg_.patch_size;
  PatchRect r;
  r.x0 = std::max(0, int(std::ceil(half_ - c.x())));
  r.x1 = std::min(P - 1, int(std::floor(width_ - 1 + half_ - c.x())));
  r.y0 = std::max(0, int(std::ceil(half_ - c.y())));
  r.y1 = std::min(P - 1, int(std::floor(height_ - 1 + half_ - c.y())));
  if (r.x0 == 0 && r.y0 == 0 && r.x1 == P - 1 && r.y1 == P - 1) return PatchRect();
  return r;
}

bool TrackerWorker::update(int slot, std::uint64_t event_index, Timestamp trigger_t) {
  TrackedFeature& f = *slots_[slot];
  f.since_update = 0;
  Timestamp t0 = trigger_t, t1 = trigger_t, t_med = trigger_t;
  const int batch_events = buildPatch(f, f.n_e, &t0, &t1, &t_med);
  if (batch_events == 0) return false;
  Eigen::Vector4d q(0, 0, f.theta, f.phi);
  PatchSolveResult res;
  const bool linear = cfg_.solver == PatchSolver::Linearized;
  if (linear) {
    // A patch clipped by the border: the cost over the pixels inside the image only (no
    // events exist outside, so the template there would pull the fit off).
    const PatchRect rect = insideRect(f.c);
    if (rect.x1 >= 0) {
      const int P = cfg_.patch_size;
      for (int y = 0; y < P; ++y)
        for (int x = 0; x < P; ++x)
          if (x < rect.x0 || x > rect.x1 || y < rect.y0 || y > rect.y1) dE_[size_t(y) * P + x] = 0.f;
    }
    LinearPatchModel& lm = f.lin;
    if (!lm.valid || lm.d0.x() != 0 || lm.d0.y() != 0 || lm.valid_rect != rect ||
        std::abs(wrapAngle(f.theta - lm.theta0)) > cfg_.relinearize_theta) {
      buildLinearPatchModel(*f.tmpl, f.c_ref, half_, Eigen::Vector2d::Zero(), f.theta, &lm, rect);
      f.lag = std::nan("");  // the lag is the model's
      ++evaluations;
    }
    q[2] = lm.theta0 + wrapAngle(f.theta - lm.theta0);
    LinearPatchData d = accumulateLinearData(lm, dE_.data());
    if (!f.bootstrapped) {
      double phi;
      if (!bootstrapFlowAngleLinear(lm, d, &phi)) return false;
      q[3] = phi;
      f.bootstrapped = true;
    }
    res = solvePatchLinear(*f.tmpl, &lm, &d, dE_.data(), q,
                           cfg_.solver_options, cfg_.linear_options);
    evaluations += std::uint64_t(res.evaluations - 1);
  } else {
    if (!f.bootstrapped) {
      double phi;
      if (!bootstrapFlowAngle(*f.tmpl, f.c_ref, dE_.data(), half_, q, &phi)) return false;
      q[3] = phi;
      f.bootstrapped = true;
    }
    res = cfg_.solver == PatchSolver::Ceres
              ? solvePatchCeres(*f.tmpl, f.c_ref, dE_.data(), half_, q, cfg_.solver_options)
              : solvePatch(*f.tmpl, f.c_ref, dE_.data(), half_, q, cfg_.solver_options);
    evaluations += std::uint64_t(res.evaluations);
  }
  if (!res.valid) return false;
  f.quality = float(1.0 - res.cost / 2.0);
  if (f.quality < cfg_.quality_threshold) {
    remove(slot, trigger_t, LossReason::LowQuality);
    return true;
  }
  const double step = std::hypot(res.q[0], res.q[1]);
  if (!(step <= 0.5 * half_)) {  // also catches NaN
    remove(slot, trigger_t, LossReason::Diverged);
    return true;
  }
  f.theta = wrapAngle(res.q[2]);
  f.phi = wrapAngle(res.q[3]);
  const double ct = std::cos(f.theta), st = std::sin(f.theta);
  // c_new = c - R(theta)^T (dx, dy)
  const Eigen::Vector2d c_new(f.c.x() - (ct * res.q[0] + st * res.q[1]),
                              f.c.y() - (-st * res.q[0] + ct * res.q[1]));
  const double margin = linear ? std::min(cfg_.border_margin_px, double(half_)) : double(half_);
  bool left = patchLeavesImage(c_new, margin, width_, height_);
  if (!left && linear) {
    const PatchRect r = insideRect(c_new);
    const double P = cfg_.patch_size;
    left = r.x1 >= 0 && double(r.x1 - r.x0 + 1) * (r.y1 - r.y0 + 1) < cfg_.min_patch_fraction * P * P;
  }
  if (left) {
    remove(slot, trigger_t, LossReason::LeftImage);
    return true;
  }
  f.c = c_new;
  const double n = cfg_.displacement_px * res.abs_a_sum / cfg_.contrast_hint;
  f.n_e = std::clamp(int(std::lround(n)), cfg_.min_batch_size, cfg_.batch_size);
  if (f.n_obs == 0 && !f.first_resolved) {
    // The first solve started at the detector's integer corner, on all events since the birth
    // frame, with a batch size guessed before the flow was known: solve once more from its
    // result on the newest N_e events (N_e now adapted to the flow), and emit that one.
    f.first_resolved = true;
    regrid(slot);
    update(slot, event_index, trigger_t);
    return true;
  }
  // A track's first batch may span a change of speed (the birth of a track as the motion
  // starts): half of its events, hence of the displacement they show, precede the median
  // event, which the midpoint of the first and last event is at a constant rate only.
  Timestamp t_obs = f.n_obs == 0 ? t_med : t0 + (t1 - t0) / 2;
  if (t_obs <= f.last_obs_t_ns) t_obs = f.last_obs_t_ns + 1;  // keep per-feature order strict
  {  // track velocity (frame verification predicts the position at the frame time with it)
    const double dt = double(t_obs - f.last_obs_t_ns) * 1e-9;
    const Eigen::Vector2d v_inst = (f.c - f.last_obs_c) / dt;  // last_obs_c: birth position at first
    if (f.n_obs == 0) f.vel = v_inst;
    else f.vel += (1 - std::exp(-dt / std::max(1e-6, cfg_.verify.velocity_tau_s))) * (v_inst - f.vel);
  }
  f.last_obs_t_ns = t_obs;
  f.last_obs_c = f.c;
  ++f.n_obs;
  TrackUpdate u;
  u.feature_id = f.id;
  u.t_ns = t_obs;
  u.trigger_t_ns = trigger_t;
  u.pixel = f.c;
  if (cfg_.threshold_lag_contrast > 0) {
    // The event pattern trails the scene by the threshold's dead band (README section 2): emit
    // the position the pattern was fitted for, ahead along the flow by the model's own lag.
    // It takes a pass over the patch with a walk per pixel, so it is computed once per cached
    // model, at the flow angle of the model's first emitted update, and led along the flow
    // angle of each update (the exact solvers, with no cached model, compute it every update).
    if (std::isnan(f.lag) || !linear)
      f.lag = thresholdLagAlongFlow(*f.tmpl, f.c_ref, half_, Eigen::Vector2d::Zero(), f.theta, f.phi,
                                    cfg_.threshold_lag_contrast, linear ? f.lin.valid_rect : PatchRect(),
                                    cfg_.threshold_lag_max_px);  // exact once clamped, stops early
    double lead = f.lag;  // past ~0.3 px the predicted lag overshoots (track_set.md section 8)
    if (cfg_.threshold_lag_max_px > 0) lead = std::clamp(lead, -cfg_.threshold_lag_max_px, cfg_.threshold_lag_max_px);
    const double ca = std::cos(f.phi), sa = std::sin(f.phi);  // flow, template -> image frame
    u.pixel += lead * Eigen::Vector2d(ct * ca + st * sa, -st * ca + ct * sa);
  }
  u.quality = f.quality;
  u.flow_angle = float(f.phi);
  u.batch_events = batch_events;
  u.evaluations = res.evaluations;
  u.step_px = float(step);
  u.theta = float(f.theta);
  u.batch_span_s = float(double(t1 - t0) * 1e-9);
  u.age_s = float(double(t_obs - f.birth_t_ns) * 1e-9);
  u.frames_passed = f.frames_passed;
  u.check_ncc = f.check_ncc;
  u.check_quadrant_shift = f.check_quadrant_shift;
  u.check_deformation = f.check_deformation;
  updates.push_back({event_index, u});
  ++n_updates;
  return true;
}

void TrackerWorker::process(const Event* events, size_t n, std::uint64_t base) {
  const double r = half_ + 1;
  const int upd_every = std::max(1, cfg_.update_every_n_events);
  for (size_t i = 0; i < n; ++i) {
    const Event& e = events[i];
    const auto& list = cells_[size_t(cell_of_y_[e.y] + cell_of_x_[e.x])];
    if (list.empty()) continue;
    touched_.clear();
    for (const int slot : list) {
      const Centre& cc = centre_[size_t(slot)];  // contiguous: no TrackedFeature load
      if (std::abs(e.x - cc.x) >= r || std::abs(e.y - cc.y) >= r) continue;
      TrackedFeature& f = *slots_[slot];
      f.ring[f.head] = {e.t_ns, std::int16_t(e.x), std::int16_t(e.y), e.polarity};
      if (++f.head == f.ring.size()) f.head = 0;
      if (f.count < f.ring.size()) ++f.count;
      ++f.since_update;
      ++patch_events;
      // Before the bootstrap since_update counts from birth, so the first solve happens as
      // soon as the initial batch is full; a failed attempt waits for the next period.
      if (f.count >= size_t(f.n_e) && f.since_update >= std::min(upd_every, f.n_e))
        touched_.push_back(slot);
    }
    // Updates run after the routing loop: they may move features between cells (or remove
    // them), which would invalidate `list`. Features are independent, so the order is free.
    for (const int slot : touched_) {
      if (update(slot, base + i, e.t_ns) && slots_[slot]) regrid(slot);
    }
  }
}

}  // namespace gpeio::frontend::detail

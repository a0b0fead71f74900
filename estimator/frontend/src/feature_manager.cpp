#include "gpeio/frontend/feature_manager.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_map>

namespace gpeio::frontend {

bool fundamentalEightPoint(const std::vector<Eigen::Vector2d>& x1,
                           const std::vector<Eigen::Vector2d>& x2, Eigen::Matrix3d* F) {
  const size_t n = x1.size();
  if (n < 8 || x2.size() != n) return false;
  auto normaliser = [](const std::vector<Eigen::Vector2d>& x) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : x) c += p;
    c /= double(x.size());
    double d = 0;
    for (const auto& p : x) d += (p - c).norm();
    d /= double(x.size());
    const double s = d > 1e-15 ? std::sqrt(2.0) / d : 1.0;
    Eigen::Matrix3d T;
    T << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
    return T;
  };
  const Eigen::Matrix3d T1 = normaliser(x1), T2 = normaliser(x2);
  // Null vector of the n x 9 design matrix; fixed size (no heap) for the minimal sample of
  // RANSAC, dynamic otherwise.
  auto nullVector = [&](auto& A) -> Eigen::Matrix<double, 9, 1> {
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d a = T1 * x1[i].homogeneous(), b = T2 * x2[i].homogeneous();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) A(Eigen::Index(i), 3 * r + c) = b[r] * a[c];
    }
    Eigen::JacobiSVD<std::decay_t<decltype(A)>> svd(A, Eigen::ComputeFullV);
    return svd.matrixV().col(8);
  };
  Eigen::Matrix<double, 9, 1> f;
  if (n == 8) {
    Eigen::Matrix<double, 8, 9> A;
    f = nullVector(A);
  } else {
    Eigen::MatrixXd A(n, 9);
    f = nullVector(A);
  }
  Eigen::Matrix3d Fn;
  Fn << f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8];
  Eigen::JacobiSVD<Eigen::Matrix3d> s2(Fn, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d sv = s2.singularValues();
  sv[2] = 0;
  Fn = s2.matrixU() * sv.asDiagonal() * s2.matrixV().transpose();
  *F = T2.transpose() * Fn * T1;
  const double nrm = F->norm();
  if (!(nrm > 0) || !F->allFinite()) return false;
  *F /= nrm;
  return true;
}

double sampsonDistanceSq(const Eigen::Matrix3d& F, const Eigen::Vector2d& x1,
                         const Eigen::Vector2d& x2) {
  const Eigen::Vector3d a = x1.homogeneous(), b = x2.homogeneous();
  const Eigen::Vector3d Fa = F * a, Ftb = F.transpose() * b;
  const double e = b.dot(Fa);
  const double den = Fa[0] * Fa[0] + Fa[1] * Fa[1] + Ftb[0] * Ftb[0] + Ftb[1] * Ftb[1];
  return den > 0 ? e * e / den : 0.0;
}

namespace {

struct HistPoint {
  Timestamp t;
  Eigen::Vector2d px, pt;  // pixel, and the RANSAC coordinates (normalised or pixel)
};

struct Track {
  std::int64_t id = 0;
  bool released = false;
  bool checked = false;
  Timestamp first_t = 0, last_t = 0, gate_t = -1;
  Eigen::Vector2d first_px = Eigen::Vector2d::Zero();
  int n = 0;
  std::deque<FeatureObservation> pending;
  std::deque<HistPoint> hist;
  Eigen::Vector2d xf = Eigen::Vector2d::Zero(), vf = Eigen::Vector2d::Zero();
};

bool interpolate(const std::deque<HistPoint>& h, Timestamp t, Timestamp tol, HistPoint* out) {
  if (h.empty() || t < h.front().t - tol || t > h.back().t + tol) return false;
  if (t <= h.front().t) {
    *out = h.front();
    return true;
  }
  if (t >= h.back().t) {
    *out = h.back();
    return true;
  }
  const auto it = std::lower_bound(h.begin(), h.end(), t,
                                   [](const HistPoint& p, Timestamp tt) { return p.t < tt; });
  const HistPoint& b = *it;
  const HistPoint& a = *(it - 1);
  const double s = double(t - a.t) / double(std::max<Timestamp>(1, b.t - a.t));
  out->t = t;
  out->px = a.px + s * (b.px - a.px);
  out->pt = a.pt + s * (b.pt - a.pt);
  return true;
}

}  // namespace

struct FeatureManager::Impl {
  FeatureManagerConfig cfg;
  std::optional<CameraModel> cam;
  std::unordered_map<std::int64_t, Track> tracks;
  std::unordered_map<std::int64_t, Timestamp> dead;  // recently rejected/lost ids
  std::vector<FeatureObservation> ready;
  std::vector<RejectedTrack> rejected;
  FeatureManagerStats stats;
  std::mt19937_64 rng;
  Timestamp t_now = std::numeric_limits<Timestamp>::min();
  Timestamp last_round = std::numeric_limits<Timestamp>::min();

  void kill(std::int64_t id, Timestamp t, std::optional<RejectReason> why) {
    tracks.erase(id);
    dead[id] = t;
    if (why) {
      rejected.push_back({id, t, *why});
      if (*why == RejectReason::Smoothness) ++stats.rejected_smoothness;
      else ++stats.rejected_epipolar;
    }
  }

  void release(Track& tr) {
    tr.released = true;
    ++stats.tracks_released;
    for (auto& o : tr.pending) ready.push_back(o);
    stats.observations_out += tr.pending.size();
    tr.pending.clear();
  }

  // The window of a RANSAC check: the longest up to ransac_window_ns that at least
  // max(ransac_min_tracks, ransac_cover_fraction x tracks seen at t_b) tracks span, and never
  // shorter than ransac_min_window_ns. Where features live shorter than the full window
  // (fast motion), a fixed window would leave too few participants and no track verified.
  Timestamp ransacWindow(Timestamp tb, Timestamp tol) const {
    std::vector<Timestamp> spans;  // longest window each track alive at t_b can take part in
    for (const auto& [id, tr] : tracks)
      if (!tr.hist.empty() && tr.hist.front().t - tol <= tb && tr.hist.back().t + tol >= tb)
        spans.push_back(tb - (tr.hist.front().t - tol));
    const size_t need = std::max<size_t>(
        size_t(std::max(cfg.ransac_min_tracks, 8)),
        size_t(std::ceil(cfg.ransac_cover_fraction * double(spans.size()))));
    Timestamp w = cfg.ransac_min_window_ns;
    if (spans.size() >= need) {
      std::nth_element(spans.begin(), spans.begin() + std::ptrdiff_t(need - 1), spans.end(),
                       std::greater<Timestamp>());
      w = std::max(w, std::min(cfg.ransac_window_ns, spans[need - 1]));
    }
    return w;
  }

  void runRansac() {
    const Timestamp tb = t_now - cfg.ransac_lag_ns;
    const Timestamp tol = 5'000'000;
    const Timestamp ta = tb - ransacWindow(tb, tol);
    std::vector<std::int64_t> ids;
    std::vector<Eigen::Vector2d> xa, xb;
    std::vector<double> disp;
    for (auto& [id, tr] : tracks) {
      HistPoint pa, pb;
      if (!interpolate(tr.hist, ta, tol, &pa) || !interpolate(tr.hist, tb, tol, &pb)) continue;
      ids.push_back(id);
      xa.push_back(pa.pt);
      xb.push_back(pb.pt);
      disp.push_back((pb.px - pa.px).norm());
    }
    // Deterministic order regardless of hash-map iteration.
    std::vector<size_t> order(ids.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ids[a] < ids[b]; });
    auto permute = [&](auto& v) {
      auto c = v;
      for (size_t i = 0; i < order.size(); ++i) v[i] = c[order[i]];
    };
    permute(ids);
    permute(xa);
    permute(xb);
    permute(disp);
    const int min_tracks = std::max(cfg.ransac_min_tracks, 8);
    // "few": the scene has too few live tracks to ever verify; tracks younger than the
    // shortest window are not participants yet (then wait).
    const bool few = int(tracks.size()) < min_tracks;
    bool feasible = int(ids.size()) >= min_tracks;
    if (feasible) {
      std::vector<double> d = disp;
      std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
      feasible = d[d.size() / 2] >= cfg.ransac_min_disparity_px;
    }
    if (feasible) {
      const double thr = cam ? cfg.ransac_threshold_px / cam->fx : cfg.ransac_threshold_px;
      const double thr2 = thr * thr;
      const size_t n = ids.size();
      std::vector<char> best(n, 0);
      size_t best_count = 0;
      double best_score = std::numeric_limits<double>::infinity();
      std::uniform_int_distribution<size_t> U(0, n - 1);
      std::vector<Eigen::Vector2d> s1(8), s2(8);
      for (int it = 0; it < cfg.ransac_iterations; ++it) {
        size_t idx[8];
        for (int k = 0; k < 8; ++k) {
          bool dup;
          do {
            idx[k] = U(rng);
            dup = false;
            for (int j = 0; j < k; ++j) dup |= idx[j] == idx[k];
          } while (dup);
          s1[k] = xa[idx[k]];
          s2[k] = xb[idx[k]];
        }
        Eigen::Matrix3d F;
        if (!fundamentalEightPoint(s1, s2, &F)) continue;
        // MSAC score (truncated squared error): prefers the tight model over a degenerate
        // one that absorbs a few outliers with larger residuals.
        std::vector<char> in(n, 0);
        size_t cnt = 0;
        double score = 0;
        for (size_t i = 0; i < n; ++i) {
          const double d2 = sampsonDistanceSq(F, xa[i], xb[i]);
          if (d2 < thr2) in[i] = 1, ++cnt;
          score += std::min(d2, thr2);
        }
        if (score < best_score) best_score = score, best_count = cnt, best.swap(in);
      }
      if (best_count >= 8) {
        // Refit on all inliers, then classify once more.
        std::vector<Eigen::Vector2d> i1, i2;
        for (size_t i = 0; i < n; ++i)
          if (best[i]) i1.push_back(xa[i]), i2.push_back(xb[i]);
        Eigen::Matrix3d F;
        if (fundamentalEightPoint(i1, i2, &F)) {
          ++stats.ransac_rounds;
          for (size_t i = 0; i < n; ++i) {
            if (sampsonDistanceSq(F, xa[i], xb[i]) >= thr2) {
              kill(ids[i], t_now, RejectReason::Epipolar);
            } else {
              auto it = tracks.find(ids[i]);
              if (it != tracks.end() && it->second.gate_t >= 0) it->second.checked = true;
            }
          }
        } else {
          ++stats.ransac_skipped;
        }
      } else {
        ++stats.ransac_skipped;
      }
    } else {
      ++stats.ransac_skipped;
      // Too few live tracks to verify anything: release unverified ones (configurable) rather
      // than starve the back-end. Too little motion, or tracks too short-lived for even the
      // shortest window: wait (unverified, such tracks let wrong-direction ones through).
      if (few && cfg.release_unverified_if_few_tracks)
        for (auto& [id, tr] : tracks)
          if (tr.gate_t >= 0) tr.checked = true;
    }
    for (auto& [id, tr] : tracks)
      if (!tr.released && tr.checked) release(tr);
    // Forget dead ids after a second (their last observations have long arrived); one lost
    // before any observation time was known (min()) goes at once, without an overflowing
    // subtraction.
    for (auto it = dead.begin(); it != dead.end();) {
      const bool old = it->second == std::numeric_limits<Timestamp>::min() ||
                       (t_now > it->second && t_now - it->second > 1'000'000'000);
      it = old ? dead.erase(it) : std::next(it);
    }
    last_round = t_now;
  }
};

FeatureManager::FeatureManager(const FeatureManagerConfig& cfg, std::optional<CameraModel> camera)
    : impl_(std::make_unique<Impl>()) {
  if (cfg.min_track_length < 1 || cfg.min_parallax_px < 0 || cfg.max_pending < 1 ||
      cfg.ransac_iterations < 1 || cfg.ransac_window_ns <= 0 || cfg.ransac_interval_ns <= 0)
    throw std::invalid_argument("FeatureManager: bad config (lengths/iterations >= 1, windows > 0)");
  if (cfg.ransac_min_window_ns <= 0 || cfg.ransac_min_window_ns > cfg.ransac_window_ns)
    throw std::invalid_argument("FeatureManager: ransac_min_window_ns = " +
                                std::to_string(cfg.ransac_min_window_ns) +
                                " must be in (0, ransac_window_ns = " +
                                std::to_string(cfg.ransac_window_ns) + "]");
  if (!(cfg.ransac_cover_fraction >= 0 && cfg.ransac_cover_fraction <= 1))
    throw std::invalid_argument("FeatureManager: ransac_cover_fraction = " +
                                std::to_string(cfg.ransac_cover_fraction) + " must be in [0, 1]");
  impl_->cfg = cfg;
  impl_->cam = std::move(camera);
  impl_->rng.seed(cfg.seed);
}

FeatureManager::~FeatureManager() = default;

void FeatureManager::add(const FeatureObservation& in) {
  Impl& I = *impl_;
  const FeatureManagerConfig& c = I.cfg;
  ++I.stats.observations_in;
  if (I.dead.count(in.feature_id)) return;
  FeatureObservation obs = in;
  if (I.cam) obs.normalized = I.cam->undistortToNormalized(obs.pixel);
  auto [it, fresh] = I.tracks.try_emplace(obs.feature_id);
  Track& tr = it->second;
  if (fresh) {
    tr.id = obs.feature_id;
    tr.first_t = tr.last_t = obs.t_ns;
    tr.first_px = tr.xf = obs.pixel;
  } else {
    if (obs.t_ns <= tr.last_t)
      throw std::invalid_argument("FeatureManager::add: feature " + std::to_string(obs.feature_id) +
                                  " observation at t_ns=" + std::to_string(obs.t_ns) +
                                  " not after its previous one (" + std::to_string(tr.last_t) + ")");
    // Alpha-beta smoothness gate.
    const double dt = toSeconds(obs.t_ns - tr.last_t);
    const Eigen::Vector2d pred = tr.xf + tr.vf * dt;
    const Eigen::Vector2d innov = obs.pixel - pred;
    if (c.smoothness_check && obs.t_ns - tr.first_t > c.smooth_warmup_ns &&
        innov.norm() > c.max_innovation_px) {
      I.kill(obs.feature_id, obs.t_ns, RejectReason::Smoothness);
      return;
    }
    const Eigen::Vector2d xn = pred + (1 - std::exp(-dt / c.tau_pos_s)) * innov;
    const Eigen::Vector2d v_inst = (xn - tr.xf) / std::max(dt, 1e-6);
    tr.vf += (1 - std::exp(-dt / c.tau_vel_s)) * (v_inst - tr.vf);
    tr.xf = xn;
    tr.last_t = obs.t_ns;
  }
  ++tr.n;
  tr.hist.push_back({obs.t_ns, obs.pixel, I.cam ? obs.normalized : obs.pixel});
  const Timestamp keep = c.ransac_window_ns + c.ransac_lag_ns + 2 * c.ransac_interval_ns;
  while (tr.hist.size() > 2 && tr.hist.front().t < obs.t_ns - keep) tr.hist.pop_front();
  if (tr.released) {
    I.ready.push_back(obs);
    ++I.stats.observations_out;
  } else {
    tr.pending.push_back(obs);
    if (tr.pending.size() > c.max_pending) tr.pending.pop_front();
    if (tr.gate_t < 0 && tr.n >= c.min_track_length &&
        (obs.pixel - tr.first_px).norm() >= c.min_parallax_px)
      tr.gate_t = obs.t_ns;
    if (tr.gate_t >= 0 && !c.ransac) I.release(tr);
  }
  I.t_now = std::max(I.t_now, obs.t_ns);
  if (c.ransac && (I.last_round == std::numeric_limits<Timestamp>::min() ||
                   I.t_now - I.last_round >= c.ransac_interval_ns)) {
    if (I.last_round == std::numeric_limits<Timestamp>::min()) I.last_round = I.t_now;
    else I.runRansac();
  }
}

void FeatureManager::featureLost(std::int64_t id) {
  auto it = impl_->tracks.find(id);
  const Timestamp t = it != impl_->tracks.end() ? it->second.last_t : impl_->t_now;
  impl_->kill(id, t, std::nullopt);
}

void FeatureManager::featureRevived(std::int64_t id) {
  impl_->dead.erase(id);
  impl_->tracks.erase(id);
}

std::vector<FeatureObservation> FeatureManager::takeReady() {
  std::vector<FeatureObservation> out;
  out.swap(impl_->ready);
  return out;
}

std::vector<RejectedTrack> FeatureManager::takeRejected() {
  std::vector<RejectedTrack> out;
  out.swap(impl_->rejected);
  return out;
}

Timestamp FeatureManager::oldestPendingTime() const {
  Timestamp t = std::numeric_limits<Timestamp>::max();
  for (const auto& [id, tr] : impl_->tracks)
    if (!tr.released && !tr.pending.empty()) t = std::min(t, tr.pending.front().t_ns);
  return t;
}

size_t FeatureManager::numTracks() const { return impl_->tracks.size(); }

size_t FeatureManager::storedObservations() const {
  size_t n = 0;
  for (const auto& [id, tr] : impl_->tracks) n += tr.pending.size() + tr.hist.size();
  return n;
}

const FeatureManagerStats& FeatureManager::stats() const { return impl_->stats; }

}  // namespace gpeio::frontend

// Estimator: landmarks (attachment of observations, triangulation, removal) and the
// marginalization of the oldest knot.
//
// Marginalization strategy. When the oldest knot k0 leaves the window, the factors that
// touch it are the prior of the previous marginalization, the motion factors of [k0, k1] and
// the projection factors of observations inside [k0, k1]. Every landmark with an observation
// in [k0, k1] is marginalized together with k0, with ALL its observations: the vision
// information that ties the old trajectory to the current window is kept in the prior (without
// it the window's orientation would drift like the gyro alone). The prior therefore couples
// the knots that observed those landmarks, while the landmark block of the Hessian stays
// block-diagonal (each landmark is still eliminated independently by the Schur step). Later
// observations of a marginalized feature start a new landmark. The prior's Jacobian is fixed at
// the marginalization point (first-estimate linearisation of the prior).
// With marginalize_obs_horizon_knots = N > 0 (opt-in) a marginalized landmark takes only its
// observations within N knots of the leaving one into the prior; the later ones continue the
// feature as a new landmark (triangulated afresh), so the prior couples only the window's
// oldest N knots (reports/backend/ct_gyro_rotation.md: less overconfident, less accurate).
// With fej > 0 (opt-in, first_estimate.h) every factor on a knot the prior touches takes its
// Jacobians at the knot's first estimate (its value when it first entered a prior) and the
// prior is rebased onto those points, so all share one gauge null space
// (reports/backend/fej.md: no measurable gain, 1.13-1.15x the back-end CPU).
// With marginalize_min_parallax_deg = D > 0 (opt-in) a leaving landmark whose rays span less
// than D stays in the window; its leaving observations are dropped, or, with
// low_parallax_into_prior, marginalized into the prior with the landmark kept as a prior
// block (then eliminated densely, in the Ceres ordering's second group, when it later leaves).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "gpeio/backend/estimator.h"
#include "gpeio/backend/first_estimate.h"
#include "gpeio/backend/triangulation.h"
#include "gpeio/core/manifolds.h"

namespace gpeio::backend {

void Estimator::attachObservations(const Interval& iv) {
  const Timestamp min_gap = cfg_.knot_dt_ns / std::max(1, cfg_.max_obs_per_interval);
  // The factors of landmarks already in the problem are made once all of the interval's
  // observations are attached (each knows how many its landmark has in the interval), in
  // arrival order: the same order of residual blocks as adding each on arrival.
  std::vector<std::pair<Landmark*, std::size_t>> to_add;
  while (!pending_obs_.empty() && pending_obs_.front().t_ns < iv.t1_ns) {
    const FeatureObservation fo = pending_obs_.front();
    pending_obs_.pop_front();
    if (fo.t_ns < iv.t0_ns) continue;  // before the window (or before a restart)
    auto map_it = feature_to_landmark_.find(fo.feature_id);
    if (map_it == feature_to_landmark_.end())
      map_it = feature_to_landmark_.emplace(fo.feature_id, next_landmark_key_++).first;
    Landmark& l = landmarks_[map_it->second];
    l.id = map_it->second;
    l.feature_id = fo.feature_id;
    // Sub-sample: at most max_obs_per_interval per interval, at least min_gap apart.
    int in_this = 0;
    Timestamp last_t = -1;
    for (auto it = l.obs.rbegin(); it != l.obs.rend() && it->interval == iv.index; ++it) {
      ++in_this;
      last_t = std::max(last_t, it->t_ns);
    }
    if (in_this >= cfg_.max_obs_per_interval) continue;
    if (last_t >= 0 && fo.t_ns - last_t < min_gap) continue;
    Observation o;
    o.t_ns = fo.t_ns;
    o.xn = fo.normalized;
    if (cfg_.whiten_distortion) o.W = distortionWhitening(cfg_.calib.camera, o.xn, proj_.focal_px);
    if (cfg_.obs_corr_share > 0) {
      o.noise_scale = correlatedNoiseScale(l.obs, o.t_ns, cfg_.obs_corr_share, cfg_.obs_corr_time_s,
                                           toSeconds(min_gap));
      o.W /= std::sqrt(o.noise_scale);
    }
    o.interval = iv.index;
    l.obs.push_back(o);
    if (l.in_problem) to_add.emplace_back(&l, l.obs.size() - 1);
  }
  for (const auto& [l, index] : to_add) addProjection(*l, l->obs[index]);
}

double correlatedNoiseScale(const std::vector<Observation>& earlier, Timestamp t_ns,
                            double share, double time_s, double spacing_s) {
  // Row sum of the error correlation over the landmark's kept observations: the earlier ones
  // as they are, the later ones (not known yet) as a track that keeps being observed every
  // spacing_s, sum_k exp(-k spacing / T) = 1 / (exp(spacing / T) - 1).
  double sum = 1 / std::expm1(spacing_s / time_s);
  for (auto it = earlier.rbegin(); it != earlier.rend(); ++it) {
    const double term = std::exp(-toSeconds(t_ns - it->t_ns) / time_s);
    if (term < 1e-3) break;  // time-ordered: every earlier one is smaller still
    sum += term;
  }
  return 1 + share * sum;
}

void Estimator::addProjection(Landmark& l, Observation& o) {
  Interval* iv = intervalByIndex(o.interval);
  Knot* a = knotByIndex(o.interval);
  Knot* b = knotByIndex(o.interval + 1);
  if (!iv || !a || !b) return;
  o.interval_count = static_cast<int>(std::count_if(
      l.obs.begin(), l.obs.end(), [&](const Observation& x) { return x.interval == o.interval; }));
  FactorSpec f = model_->projectionFactor(*iv, *a, *b, l, o, landmarkPoint(l));
  if (auto anchor = anchors_.find(l.id); anchor != anchors_.end()) {
    const auto at = std::find(f.blocks.begin(), f.blocks.end(), l.p_w.data());
    f.cost = new InverseDepthCost(std::unique_ptr<ceres::CostFunction>(f.cost),
                                  static_cast<int>(at - f.blocks.begin()), anchor->second);
  }
  o.spec = withFirstEstimates(f, &l);
  o.spec.loss = huber_.get();
  o.residual = problem_->AddResidualBlock(o.spec.cost, o.spec.loss, o.spec.blocks);
}

void Estimator::tryTriangulate() {
  TriangulationConfig tc = cfg_.triangulation;
  tc.focal_px = proj_.focal_px;
  int active = activeLandmarks();
  // Longest tracks first, so the cap on active landmarks keeps the best-constrained ones.
  std::vector<std::pair<std::size_t, std::int64_t>> candidates;
  for (const auto& [id, l] : landmarks_)
    if (!l.in_problem && static_cast<int>(l.obs.size()) >= cfg_.min_track_obs)
      candidates.push_back({l.obs.size(), id});
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [n_obs, id] : candidates) {
    if (cfg_.max_landmarks > 0 && active >= cfg_.max_landmarks) break;
    Landmark& l = landmarks_.at(id);
    std::vector<RayObservation> rays;
    rays.reserve(l.obs.size());
    for (const Observation& o : l.obs) {
      if (const auto T_w_c = cameraPoseAt(o.t_ns)) rays.push_back({*T_w_c, o.xn});
    }
    auto res = triangulate(rays, tc);
    if (!res) continue;
    if (cfg_.landmark_truth_init)
      if (auto truth = landmark_truth_.find(l.feature_id); truth != landmark_truth_.end())
        res->p_w = truth->second;
    l.p_w = {res->p_w.x(), res->p_w.y(), res->p_w.z()};
    if (cfg_.landmark_inverse_depth) {
      // Anchored at the camera of its first observation (rays[0]), as now estimated.
      LandmarkAnchor anchor;
      anchor.p_w_a = rays.front().T_w_c.translation();
      anchor.R_w_a = rays.front().T_w_c.so3().matrix();
      if (!anchor.parameters(res->p_w, l.p_w.data())) continue;
      anchors_[l.id] = anchor;
    }
    l.triangulated = true;
    addLandmarkToProblem(l);
    ++active;
  }
}

void Estimator::addLandmarkToProblem(Landmark& l) {
  problem_->AddParameterBlock(l.p_w.data(), 3);
  l.in_problem = true;
  for (Observation& o : l.obs)
    if (!o.outlier && !o.residual) addProjection(l, o);
}

void Estimator::removeLandmark(std::int64_t key) {
  auto it = landmarks_.find(key);
  if (it == landmarks_.end()) return;
  if (it->second.in_problem) {
    // Residuals first, in observation order: RemoveParameterBlock would remove them in the
    // order of a pointer-hashed set, and the problem's residual order (hence the rounding of
    // every later solve) would depend on heap addresses.
    for (Observation& o : it->second.obs)
      if (o.residual) {
        problem_->RemoveResidualBlock(o.residual);
        o.residual = nullptr;
      }
    problem_->RemoveParameterBlock(it->second.p_w.data());
  }
  eraseLandmarkExtras(key);
  landmarks_.erase(it);
}

void Estimator::eraseLandmarkExtras(std::int64_t key) {
  anchors_.erase(key);
  landmark_first_estimates_.erase(key);  // after its factors: they point into it
}

void Estimator::declareKnot(Marginalizer& m, Knot& k) const {
  m.declareBlock({k.T.data(), 7, BlockKind::SE3});
  m.declareBlock({k.vel.data(), model_->velocitySize(), BlockKind::Euclidean});
  m.declareBlock({k.bias.data(), 6, BlockKind::Euclidean});
}

void Estimator::addPriorTo(Marginalizer& m) const {
  if (!prior_) return;
  for (const BlockSpec& b : prior_->blocks()) m.declareBlock(b);
  m.addResidual(prior_.get(), nullptr, prior_->parameterBlocks());
}

void Estimator::addLandmarkTo(Marginalizer& m, const Landmark& l, std::set<double*>* remove,
                              std::set<double*>* points, std::int64_t before_interval) const {
  double* p = const_cast<double*>(l.p_w.data());
  m.declareBlock({p, 3, BlockKind::Euclidean});
  for (const Observation& o : l.obs)
    if (o.residual && o.interval < before_interval)
      m.addResidual(o.spec.cost, o.spec.loss, o.spec.blocks);
  if (remove) remove->insert(p);
  // A landmark the prior touches shares a residual with other landmarks: eliminated densely.
  if (remove && points && !l.in_prior) points->insert(p);
}

bool Estimator::poseCovariances(const std::vector<const Knot*>& wanted,
                                std::vector<Mat6>* P) const {
  // The marginal covariance of the wanted poses: every other block (landmarks first, one by
  // one) is eliminated by the Schur complement of the window's Gauss-Newton system at the
  // current estimate; the joint information of the wanted poses is inverted.
  if (knots_.empty() || wanted.empty()) return false;
  Marginalizer m(denseFactorization());
  std::set<double*> remove, points;
  for (const auto& k : knots_) {
    declareKnot(m, *k);
    remove.insert({k->T.data(), k->vel.data(), k->bias.data()});
  }
  for (const Knot* k : wanted) remove.erase(const_cast<double*>(k->T.data()));
  addPriorTo(m);
  for (const Interval& iv : intervals_)
    for (const FactorSpec& f : iv.motion_specs) m.addResidual(f.cost, f.loss, f.blocks);
  for (const auto& [key, l] : landmarks_)
    if (l.in_problem) addLandmarkTo(m, l, &remove, &points);
  const auto prior = m.marginalize(remove, points);
  if (!prior || prior->blocks().size() != wanted.size()) return false;
  const Eigen::MatrixXd& H = prior->information();
  Eigen::LLT<Eigen::MatrixXd> llt(H);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd C = llt.solve(Eigen::MatrixXd::Identity(H.rows(), H.cols()));
  if (!C.allFinite()) return false;
  // The prior's blocks follow the declaration order (window order), as `wanted` does.
  P->clear();
  for (size_t i = 0; i < wanted.size(); ++i) {
    if (prior->blocks()[i].ptr != wanted[i]->T.data()) return false;
    P->push_back(C.block<6, 6>(6 * i, 6 * i));
  }
  return true;
}

void Estimator::marginalizeOldest(int n) {
  n = std::min<int>(n, static_cast<int>(knots_.size()) - 1);
  if (n <= 0) return;
  const std::int64_t first_iv = intervals_.front().index, end_iv = first_iv + n;
  auto leaving = [&](const Observation& o) { return o.interval >= first_iv && o.interval < end_iv; };
  Marginalizer m(denseFactorization());
  for (auto& k : knots_) declareKnot(m, *k);
  std::set<double*> remove;
  for (int i = 0; i < n; ++i)
    remove.insert({knots_[i]->T.data(), knots_[i]->vel.data(), knots_[i]->bias.data()});
  addPriorTo(m);
  for (int i = 0; i < n; ++i)
    for (const FactorSpec& f : intervals_[i].motion_specs) m.addResidual(f.cost, f.loss, f.blocks);

  // A marginalized landmark takes its observations up to the horizon into the prior; the later
  // ones (if a horizon is set) start a new landmark of the same feature.
  const std::int64_t horizon_iv = cfg_.marginalize_obs_horizon_knots > 0
                                      ? first_iv + std::max(n, cfg_.marginalize_obs_horizon_knots)
                                      : std::numeric_limits<std::int64_t>::max();
  std::vector<std::int64_t> marginalized, kept_low_parallax;
  std::set<double*> points;
  for (auto& [key, l] : landmarks_) {
    if (!l.in_problem || std::none_of(l.obs.begin(), l.obs.end(), leaving)) continue;
    if (cfg_.marginalize_min_parallax_deg > 0 &&
        !std::all_of(l.obs.begin(), l.obs.end(), leaving) &&
        landmarkParallaxDeg(l) < cfg_.marginalize_min_parallax_deg) {
      kept_low_parallax.push_back(key);  // stays; its leaving observations are dropped below
      continue;
    }
    addLandmarkTo(m, l, &remove, &points, horizon_iv);
    marginalized.push_back(key);
    if (const auto e = relativeDepthError(l)) depth_errors_.marginalized.add(*e);
  }
  low_parallax_kept_ += static_cast<std::int64_t>(kept_low_parallax.size());
  // low_parallax_into_prior: a kept landmark's leaving observations go into the prior, the
  // landmark staying as one of its blocks.
  if (cfg_.low_parallax_into_prior)
    for (std::int64_t key : kept_low_parallax) {
      Landmark& l = landmarks_.at(key);
      addLandmarkTo(m, l, nullptr, nullptr, end_iv);
      if (!l.in_prior)
        if (const auto e = relativeDepthError(l)) depth_errors_.into_prior.add(*e);
      l.in_prior = true;
    }
  std::unique_ptr<MarginalizationPrior> next = m.marginalize(remove, points);
  // The old prior may touch a landmark removed below (its row factors would go with it).
  if (cfg_.low_parallax_into_prior) removePrior();

  // Remove the marginalized landmarks and the leaving knots; every residual touching them goes
  // too (the old prior always touches the oldest knot: it was created when that knot was the
  // oldest kept one).
  for (std::int64_t key : marginalized) {
    Landmark& old = landmarks_.at(key);
    std::vector<Observation> later;
    for (Observation& o : old.obs)
      if (o.interval >= horizon_iv) {
        if (o.residual) problem_->RemoveResidualBlock(o.residual);
        o.residual = nullptr;
        o.spec = FactorSpec{};
        later.push_back(o);
      }
    feature_to_landmark_.erase(old.feature_id);
    if (!later.empty()) {
      const std::int64_t fresh = next_landmark_key_++;
      Landmark& l = landmarks_[fresh];
      l.id = fresh;
      l.feature_id = old.feature_id;
      l.outliers = old.outliers;
      l.obs = std::move(later);
      feature_to_landmark_[l.feature_id] = fresh;
    }
    removeLandmark(key);
  }
  // Landmarks kept for low parallax: their residuals on the leaving knots go first (the
  // observations themselves are erased with every landmark's leaving ones below).
  for (std::int64_t key : kept_low_parallax)
    for (Observation& o : landmarks_.at(key).obs)
      if (leaving(o) && o.residual) {
        problem_->RemoveResidualBlock(o.residual);
        o.residual = nullptr;
      }
  // Explicit, ordered removal (see removeLandmark): the prior, then the motion factors of the
  // leaving intervals, then the knots' blocks.
  removePrior();
  for (int i = 0; i < n; ++i) {
    for (ceres::ResidualBlockId id : intervals_[i].motion_factors) problem_->RemoveResidualBlock(id);
    intervals_[i].motion_factors.clear();
    problem_->RemoveParameterBlock(knots_[i]->T.data());
    problem_->RemoveParameterBlock(knots_[i]->vel.data());
    problem_->RemoveParameterBlock(knots_[i]->bias.data());
  }
  // Landmarks not in the problem lose their observations of the leaving intervals.
  for (auto it = landmarks_.begin(); it != landmarks_.end();) {
    auto& obs = it->second.obs;
    obs.erase(std::remove_if(obs.begin(), obs.end(), leaving), obs.end());
    if (obs.empty()) {
      feature_to_landmark_.erase(it->second.feature_id);
      if (it->second.in_problem) problem_->RemoveParameterBlock(it->second.p_w.data());
      eraseLandmarkExtras(it->first);
      it = landmarks_.erase(it);
    } else {
      ++it;
    }
  }
  for (int i = 0; i < n; ++i) {
    auto fe = first_estimates_.find(knots_.front()->index);
    if (fe != first_estimates_.end()) {
      if (fe->second.T_set) {
        const SE3d T_fe = se3FromParams(fe->second.T.data()), T = knots_.front()->pose();
        const double rot = (T_fe.so3().inverse() * T.so3()).log().norm();
        const double pos = (T.translation() - T_fe.translation()).norm();
        ++fe_drift_.knots;
        fe_drift_.rot_sq_sum += rot * rot;
        fe_drift_.pos_sq_sum += pos * pos;
        fe_drift_.rot_max = std::max(fe_drift_.rot_max, rot);
        fe_drift_.pos_max = std::max(fe_drift_.pos_max, pos);
      }
      first_estimates_.erase(fe);  // its factors are gone
    }
    intervals_.pop_front();
    knots_.pop_front();
  }
  installPrior(onFirstEstimates(std::move(next)));
}

double Estimator::landmarkParallaxDeg(const Landmark& l) const {
  const Vec3 p = landmarkPoint(l);
  std::vector<Vec3> dirs;
  for (const Observation& o : l.obs) {
    if (!o.residual) continue;
    if (const auto T_w_c = cameraPoseAt(o.t_ns))
      dirs.push_back((p - T_w_c->translation()).normalized());
  }
  return maxRayAngleDeg(dirs);
}

Vec3 Estimator::landmarkPoint(const Landmark& l) const {
  const auto anchor = anchors_.find(l.id);
  if (anchor == anchors_.end()) return Vec3(l.p_w[0], l.p_w[1], l.p_w[2]);
  return anchor->second.point(l.p_w.data());
}

std::optional<double> Estimator::relativeDepthError(const Landmark& l) const {
  const auto truth = landmark_truth_.find(l.feature_id);
  if (truth == landmark_truth_.end()) return std::nullopt;
  for (auto o = l.obs.rbegin(); o != l.obs.rend(); ++o) {
    if (!o->residual) continue;
    const auto T_w_c = cameraPoseAt(o->t_ns);
    if (!T_w_c) continue;
    const Vec3 c = T_w_c->translation();
    const double d_true = (truth->second - c).norm();
    if (!(d_true > 0)) return std::nullopt;
    return ((landmarkPoint(l) - c).norm() - d_true) / d_true;
  }
  return std::nullopt;
}

namespace {
/// Where a knot block's first estimate lives (value and flag), or nothing when the block gets
/// none at this fej level (see BackendConfig::fej).
struct KnotFirstEstimateRef {
  double* value = nullptr;
  bool* set = nullptr;
  BlockKind kind = BlockKind::Euclidean;
  int size = 0;
  FirstEstimateSlot slot() const { return {value, set, kind, size}; }
};
KnotFirstEstimateRef knotFirstEstimate(const Knot& k, KnotFirstEstimate& fe, const double* block,
                                       int fej, bool world_velocity) {
  if (block == k.T.data()) return {fe.T.data(), &fe.T_set, BlockKind::SE3, 7};
  if (block == k.vel.data() && (world_velocity || fej >= 2))
    return {fe.vel.data(), &fe.vel_set, BlockKind::Euclidean, world_velocity ? 3 : 6};
  if (block == k.bias.data() && fej >= 2)
    return {fe.bias.data(), &fe.bias_set, BlockKind::Euclidean, 6};
  return {};
}
}  // namespace

FactorSpec Estimator::withFirstEstimates(FactorSpec f, const Landmark* l) {
  if (cfg_.fej <= 0) return f;
  const bool world_velocity = cfg_.method == Method::GpImu;
  std::vector<FirstEstimateSlot> slots(f.blocks.size());
  for (size_t i = 0; i < f.blocks.size(); ++i) {
    if (l && cfg_.low_parallax_into_prior && f.blocks[i] == l->p_w.data()) {
      LandmarkFirstEstimate& fe = landmark_first_estimates_[l->id];
      slots[i] = {fe.p.data(), &fe.set, BlockKind::Euclidean, 3};
      continue;
    }
    for (auto& k : knots_) {
      const KnotFirstEstimateRef r = knotFirstEstimate(*k, first_estimates_[k->index],
                                                       f.blocks[i], cfg_.fej, world_velocity);
      if (r.set) {
        slots[i] = r.slot();
        break;
      }
    }
  }
  f.cost = new FirstEstimateCost(std::unique_ptr<ceres::CostFunction>(f.cost), std::move(slots));
  return f;
}

std::unique_ptr<MarginalizationPrior> Estimator::onFirstEstimates(
    std::unique_ptr<MarginalizationPrior> prior) {
  if (cfg_.fej <= 0 || !prior) return prior;
  const bool world_velocity = cfg_.method == Method::GpImu;
  const auto& blocks = prior->blocks();
  std::vector<const double*> x_fe(blocks.size(), nullptr);
  // A block entering a prior for the first time gets the prior's x0 as its first estimate.
  auto take = [&](size_t i, double* value, bool* set) {
    if (!*set) {
      const std::vector<double>& x0 = prior->linearizationPoint(i);
      std::copy(x0.begin(), x0.end(), value);
      *set = true;
    }
    x_fe[i] = value;
  };
  std::map<const double*, std::int64_t> prior_landmarks;  // block -> key
  for (const auto& [key, l] : landmarks_)
    if (l.in_prior) prior_landmarks[l.p_w.data()] = key;
  for (size_t i = 0; i < blocks.size(); ++i) {
    if (auto lm = prior_landmarks.find(blocks[i].ptr); lm != prior_landmarks.end()) {
      LandmarkFirstEstimate& fe = landmark_first_estimates_[lm->second];
      take(i, fe.p.data(), &fe.set);
      continue;
    }
    for (auto& k : knots_) {
      const KnotFirstEstimateRef r = knotFirstEstimate(*k, first_estimates_[k->index],
                                                       blocks[i].ptr, cfg_.fej, world_velocity);
      if (!r.set) continue;
      take(i, r.value, r.set);
      break;
    }
  }
  return prior->rebased(x_fe);
}

}  // namespace gpeio::backend

// Estimator: landmarks (attachment of observations, triangulation, removal) and the
// marginalization of the oldest knot.
//
// The marginalization policy (what leaves, when) is MarginalizationPolicy's
// (marginalization_policy.h); the Marginalizer does the Schur algebra.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "gpeio/backend/estimator.h"
#include "gpeio/backend/projection_factors.h"
#include "gpeio/backend/triangulation.h"
#include "marginalization_policy.h"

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
    if (cfg_.track_outlier_memory) {
      // A track dropped for its gated observations does not come back as a new landmark.
      const auto gated = feature_outliers_.find(fo.feature_id);
      if (gated != feature_outliers_.end() && gated->second.dropped) {
        gated->second.last_t_ns = fo.t_ns;
        continue;
      }
    }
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
    if (cfg_.obs_corr_share > 0 || cfg_.obs_offset_share > 0) {
      // The track offset's share is carried by the landmark block's offset, not by kappa.
      o.noise_scale = correlatedNoiseScale(l.obs, o.t_ns, cfg_.obs_corr_share, cfg_.obs_corr_time_s,
                                           toSeconds(min_gap)) -
                      cfg_.obs_offset_share;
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
  if (share <= 0) return 1;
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
  Eigen::Matrix2d W;
  o.spec = model_->projectionFactor(*iv, *a, *b, l, o, l.p_w(), &W);
  if (cfg_.obs_offset_share > 0) {
    // The offset enters in pixel sigmas: W = U o.W, o.W = W_dist / sqrt(noise_scale), and the
    // pixel error (W_dist r) and the offset share U / sqrt(noise_scale).
    const Eigen::Matrix2d M = W * o.W.inverse() / std::sqrt(o.noise_scale);
    o.spec.cost = new TrackOffsetFactor(o.spec.cost, M);
  }
  o.spec.loss = huber_.get();
  o.residual = problem_->AddResidualBlock(o.spec.cost, o.spec.loss, o.spec.blocks);
  if (record_obs_) obs_events_.push_back({ObservationEvent::Used, l.feature_id, o.t_ns, l.id, 0.0});
}

int Estimator::landmarkBlockSize() const { return cfg_.obs_offset_share > 0 ? 5 : 3; }

void Estimator::removeOffsetPrior(Landmark& l) {
  if (!l.offset_residual) return;
  problem_->RemoveResidualBlock(l.offset_residual);
  l.offset_residual = nullptr;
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
    l.x = {res->p_w.x(), res->p_w.y(), res->p_w.z(), 0.0, 0.0};
    l.triangulated = true;
    addLandmarkToProblem(l);
    ++active;
  }
}

void Estimator::addLandmarkToProblem(Landmark& l) {
  problem_->AddParameterBlock(l.x.data(), landmarkBlockSize());
  l.in_problem = true;
  if (cfg_.obs_offset_share > 0) {
    l.offset_prior = {new TrackOffsetPrior(cfg_.obs_offset_share), nullptr, {l.x.data()}};
    l.offset_residual = problem_->AddResidualBlock(l.offset_prior.cost, nullptr, l.offset_prior.blocks);
  }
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
    removeOffsetPrior(it->second);
    problem_->RemoveParameterBlock(it->second.x.data());
  }
  landmarks_.erase(it);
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
                              std::set<double*>* points) const {
  double* p = const_cast<double*>(l.x.data());
  m.declareBlock({p, landmarkBlockSize(), BlockKind::Euclidean});
  for (const Observation& o : l.obs)
    if (o.residual) m.addResidual(o.spec.cost, o.spec.loss, o.spec.blocks);
  if (l.offset_residual) m.addResidual(l.offset_prior.cost, nullptr, l.offset_prior.blocks);
  remove->insert(p);
  points->insert(p);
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

void Estimator::marginalizeOldest() {
  const std::int64_t first_interval = intervals_.empty() ? 0 : intervals_.front().index;
  const MarginalizationPlan plan = MarginalizationPolicy(cfg_.window_knots)
                                       .plan(static_cast<int>(knots_.size()), first_interval, landmarks_);
  const int n = plan.knots;
  if (n <= 0) return;
  Marginalizer m(denseFactorization());
  for (auto& k : knots_) declareKnot(m, *k);
  std::set<double*> remove;
  for (int i = 0; i < n; ++i)
    remove.insert({knots_[i]->T.data(), knots_[i]->vel.data(), knots_[i]->bias.data()});
  addPriorTo(m);
  for (int i = 0; i < n; ++i)
    for (const FactorSpec& f : intervals_[i].motion_specs) m.addResidual(f.cost, f.loss, f.blocks);
  std::set<double*> points;
  for (std::int64_t key : plan.into_prior) {
    const Landmark& l = landmarks_.at(key);
    addLandmarkTo(m, l, &remove, &points);
    if (const auto e = relativeDepthError(l)) depth_errors_.marginalized.add(*e);
  }
  std::unique_ptr<MarginalizationPrior> next = m.marginalize(remove, points);

  // Remove the marginalized landmarks and the leaving knots; every residual touching them goes
  // too (the old prior always touches the oldest knot: it was created when that knot was the
  // oldest kept one).
  for (std::int64_t key : plan.into_prior) {
    feature_to_landmark_.erase(landmarks_.at(key).feature_id);
    removeLandmark(key);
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
  // The other landmarks lose their observations of the leaving intervals.
  const auto leaving = [&plan](const Observation& o) { return plan.leaves(o); };
  for (auto& [key, l] : landmarks_)
    l.obs.erase(std::remove_if(l.obs.begin(), l.obs.end(), leaving), l.obs.end());
  for (std::int64_t key : plan.dropped) {
    Landmark& l = landmarks_.at(key);
    feature_to_landmark_.erase(l.feature_id);
    if (l.in_problem) {
      removeOffsetPrior(l);
      problem_->RemoveParameterBlock(l.x.data());
    }
    landmarks_.erase(key);
  }
  for (int i = 0; i < n; ++i) {
    intervals_.pop_front();
    knots_.pop_front();
  }
  installPrior(std::move(next));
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
    return ((l.p_w() - c).norm() - d_true) / d_true;
  }
  return std::nullopt;
}

}  // namespace gpeio::backend

// Estimator: data intake, the per-knot step, solve, outlier rejection, health and outputs.
// When and from what a window starts is decided by the Initializer (initializer.cpp); landmarks
// and marginalization are in estimator_window.cpp.
#include "gpeio/backend/estimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "gpeio/backend/solver_options.h"
#include "gpeio/core/manifolds.h"
#include "gpeio/inertial/preintegration.h"
#include "initializer.h"
#include "silent_ids.h"

namespace gpeio::backend {

namespace {
/// A residual on a pose block that is NaN: the testing fault (injectNonFiniteResidualForTesting).
struct NonFiniteResidual : ceres::SizedCostFunction<1, 7> {
  bool Evaluate(double const* const*, double* r, double** J) const override {
    r[0] = std::numeric_limits<double>::quiet_NaN();
    if (J && J[0]) std::fill(J[0], J[0] + 7, 0.0);
    return true;
  }
};

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

SE3d Knot::pose() const { return se3FromParams(T.data()); }
void Knot::setPose(const SE3d& T_w_b) { se3ToParams(T_w_b, T.data()); }

Estimator::Estimator(const BackendConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  init_ = std::make_unique<Initializer>(cfg_);
  proj_.T_b_c = cfg_.calib.T_b_c;
  proj_.focal_px = 0.5 * (cfg_.calib.camera.fx + cfg_.calib.camera.fy);
  proj_.sigma_px = cfg_.pixel_sigma;
  model_ = makeFusionModel(cfg_, proj_);
  se3_manifold_ = std::make_unique<SE3Manifold>();
  huber_ = std::make_unique<ceres::HuberLoss>(cfg_.huber_px);
  resetProblem();
}

Estimator::~Estimator() = default;

void Estimator::resetProblem() {
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = true;
  problem_ = std::make_unique<ceres::Problem>(po);  // deletes the old prior's row factors
  prior_.reset();
  prior_ids_.clear();
}

void Estimator::removePrior() {
  // In a fixed order (see removeLandmark) and before the prior they point into goes.
  for (ceres::ResidualBlockId id : prior_ids_) problem_->RemoveResidualBlock(id);
  prior_ids_.clear();
  prior_.reset();
}

void Estimator::installPrior(std::unique_ptr<MarginalizationPrior> prior) {
  removePrior();
  prior_ = std::move(prior);
  if (!prior_) return;
  for (FactorRows& f : prior_->rowFactors(cfg_.prior_rows_per_factor))
    prior_ids_.push_back(problem_->AddResidualBlock(f.cost, nullptr, f.blocks));
}

void Estimator::addImu(const ImuSample& s) {
  if (!s.gyro.allFinite() || !s.accel.allFinite()) {
    std::ostringstream os;
    os << "IMU sample at t_ns=" << s.t_ns << " is not finite";
    throw std::invalid_argument(os.str());
  }
  if (!imu_.empty() && s.t_ns <= imu_.back().t_ns) {
    std::ostringstream os;
    os << "IMU samples out of order: t_ns=" << s.t_ns << " after " << imu_.back().t_ns;
    throw std::invalid_argument(os.str());
  }
  imu_.push_back(s);
}

void Estimator::addObservation(const FeatureObservation& o) { addObservation(o, false); }

void Estimator::addUndistortedObservation(const FeatureObservation& o) {
  addObservation(o, true);
}

void Estimator::addObservation(const FeatureObservation& o, bool undistorted) {
  if (!o.pixel.allFinite()) {
    std::ostringstream os;
    os << "observation of feature " << o.feature_id << " at t_ns=" << o.t_ns << " is not finite";
    throw std::invalid_argument(os.str());
  }
  if (last_obs_t_ns_ > o.t_ns) {
    std::ostringstream os;
    os << "observations out of order: t_ns=" << o.t_ns << " after " << last_obs_t_ns_;
    throw std::invalid_argument(os.str());
  }
  last_obs_t_ns_ = o.t_ns;
  // Runs on event tracks are measured better without each track's first (most trusted) solve
  // (README "Observation model"); independent (simulated) tracks keep theirs.
  const bool drop_first = cfg_.drop_first_track_obs > 0 ||
                          (cfg_.drop_first_track_obs < 0 && cfg_.obs_corr_share > 0);
  if (drop_first) {
    const auto [it, fresh] = seen_features_.try_emplace(o.feature_id, o.t_ns);
    it->second = o.t_ns;
    forgetSilentIds(seen_features_, o.t_ns, kSeenFeatureMemoryNs, kSeenFeaturesPruneSize,
                    &seen_prune_at_, [](Timestamp t) { return t; });
    if (fresh) return;
  }
  if (undistorted) {
    pending_obs_.push_back(o);
    return;
  }
  FeatureObservation u = o;
  try {
    u.normalized = cfg_.calib.camera.undistortToNormalized(o.pixel);
  } catch (const std::exception&) {
    ++undistort_failures_;
    return;
  }
  pending_obs_.push_back(u);
}

void Estimator::setInitialState(const NavState& s) { init_->setGroundTruth(s); }

void Estimator::setLandmarkTruth(std::map<std::int64_t, Vec3> p_w_by_feature) {
  landmark_truth_ = std::move(p_w_by_feature);
}

void Estimator::requestTimes(const std::vector<Timestamp>& t_ns) {
  requested_.insert(requested_.end(), t_ns.begin(), t_ns.end());
  std::sort(requested_.begin(), requested_.end());
}

void Estimator::finish() { finished_ = true; }

int Estimator::update() {
  int steps = 0;
  while (true) {
    if (!initialized_) {
      const std::optional<WindowStart> start = init_->tryStart(imu_, pending_obs_, model_->imuMarginNs());
      if (!start) break;
      startWindow(*start);
      ++steps;
      continue;
    }
    if (!step()) break;
    ++steps;
  }
  // End of data: solve the knots still waiting for their solve (solve_every_knots > 1).
  if (finished_ && initialized_ && unsolved_knots_ > 0) {
    StepStats st;
    st.t_ns = knots_.back()->t_ns;
    solveWindow(st);
  }
  return steps;
}

std::vector<Estimate> Estimator::takeEstimates() { return std::exchange(estimates_, {}); }
std::vector<Estimate> Estimator::takeRequested() { return std::exchange(requested_out_, {}); }

Interval* Estimator::intervalByIndex(std::int64_t idx) {
  if (intervals_.empty()) return nullptr;
  const std::int64_t off = idx - intervals_.front().index;
  if (off < 0 || off >= static_cast<std::int64_t>(intervals_.size())) return nullptr;
  return &intervals_[off];
}
const Interval* Estimator::intervalByIndex(std::int64_t idx) const {
  return const_cast<Estimator*>(this)->intervalByIndex(idx);
}
Knot* Estimator::knotByIndex(std::int64_t idx) {
  if (knots_.empty()) return nullptr;
  const std::int64_t off = idx - knots_.front()->index;
  if (off < 0 || off >= static_cast<std::int64_t>(knots_.size())) return nullptr;
  return knots_[off].get();
}

std::optional<SE3d> Estimator::poseAt(Timestamp t) const {
  if (knots_.empty()) return std::nullopt;
  if (t == knots_.back()->t_ns) return knots_.back()->pose();
  for (const Interval& iv : intervals_) {
    if (t >= iv.t0_ns && t <= iv.t1_ns) {
      const std::int64_t off = iv.index - knots_.front()->index;
      return model_->poseAt(iv, *knots_[off], *knots_[off + 1], t);
    }
  }
  return std::nullopt;
}

std::optional<SE3d> Estimator::cameraPoseAt(Timestamp t) const {
  const auto T_w_b = poseAt(t);
  if (!T_w_b) return std::nullopt;
  return *T_w_b * cfg_.calib.T_b_c;
}

void Estimator::addKnotBlocks(Knot& k) {
  problem_->AddParameterBlock(k.T.data(), 7, se3_manifold_.get());
  problem_->AddParameterBlock(k.vel.data(), model_->velocitySize());
  problem_->AddParameterBlock(k.bias.data(), 6);
}

bool Estimator::step() {
  const auto t_start = std::chrono::steady_clock::now();
  Knot& a = *knots_.back();
  const Timestamp t1 = a.t_ns + cfg_.knot_dt_ns;
  const Timestamp need = t1 + model_->imuMarginNs();
  if (imu_.empty() || imu_.back().t_ns < need) return false;  // also after finish()
  // An IMU gap that ends inside the new interval or its IMU margin: report it and restart
  // after it. A gap that ends at knot a ended before the interval (a window restarted after it
  // starts there).
  for (size_t i = 1; i < imu_.size() && imu_[i - 1].t_ns < need; ++i) {
    if (imu_[i].t_ns <= a.t_ns) continue;
    if (toSeconds(imu_[i].t_ns - imu_[i - 1].t_ns) > cfg_.max_imu_gap_s) {
      restartAfterImuGap(imu_[i - 1].t_ns, imu_[i].t_ns);
      return true;
    }
  }
  StepStats st;
  st.t_ns = t1;

  // New interval and knot.
  const auto t_pre = std::chrono::steady_clock::now();
  intervals_.emplace_back();
  Interval& iv = intervals_.back();
  iv.index = a.index;
  iv.t0_ns = a.t_ns;
  iv.t1_ns = t1;
  model_->prepareInterval(iv, imu_, a);
  auto b = makeKnot(arena_);
  b->index = next_knot_index_++;
  b->t_ns = t1;
  b->bias = a.bias;
  model_->predict(iv, a, *b);
  st.t_preint_s = secondsSince(t_pre);
  addKnotBlocks(*b);
  Knot& bref = *b;
  knots_.push_back(std::move(b));
  for (const FactorSpec& f : model_->motionFactors(iv, a, bref)) {
    iv.motion_factors.push_back(problem_->AddResidualBlock(f.cost, f.loss, f.blocks));
    iv.motion_specs.push_back(f);
  }

  attachObservations(iv);
  ++unsolved_knots_;
  // One statistics row per solve: the knots added since the last one contribute their
  // preintegration and bookkeeping time to it.
  pending_preint_s_ += st.t_preint_s;
  pending_total_s_ += secondsSince(t_start);
  if (unsolved_knots_ >= cfg_.solve_every_knots) solveWindow(st);
  return true;
}

void Estimator::solveWindow(StepStats st) {
  const auto t_start = std::chrono::steady_clock::now();
  st.t_preint_s = std::exchange(pending_preint_s_, 0.0);
  const double t_before_s = std::exchange(pending_total_s_, 0.0);
  const Timestamp t1 = knots_.back()->t_ns;
  tryTriangulate();

  const auto t_solve = std::chrono::steady_clock::now();
  // An observation that cannot be evaluated at the starting point (its landmark at or behind
  // the camera at the predicted pose) would fail the whole solve: Ceres stops at once.
  st.outliers_removed = rejectOutliers(true);
  ceres::Solver::Summary summary;
  const bool solved = solve(&summary);
  if (solved && summary.termination_type == ceres::FAILURE) {
    // Nothing was optimised: the window's new knots are only the IMU's prediction.
    std::ostringstream os;
    os << "solver failure at t=" << toSeconds(t1) << " s (" << summary.message << "); "
       << invalidResidual() << ", window t=" << toSeconds(knots_.front()->t_ns) << ".."
       << toSeconds(t1) << " s";
    removeInjectedFault();
    restartAfterFailure(t1, os);
    return;
  }
  removeInjectedFault();
  // The next solve absorbs the gated observations' removal (a re-solve here only costs).
  st.outliers_removed += rejectOutliers(false);
  st.t_solve_s = secondsSince(t_solve);
  st.solver_iterations = static_cast<int>(summary.iterations.size());
  st.final_cost = summary.final_cost;

  std::string why;
  if (!healthy(&why)) {
    restartAt(t1, why);
    return;
  }
  // Vision lost: too few landmarks in a full window for vision_lost_s means the IMU alone
  // carries the state (it drifts); report it and start again from the data that follows.
  const bool window_full = static_cast<int>(knots_.size()) >= cfg_.window_knots;
  low_vision_knots_ = (window_full && activeLandmarks() < cfg_.min_landmarks)
                          ? low_vision_knots_ + unsolved_knots_
                          : 0;
  if (toSeconds(low_vision_knots_ * cfg_.knot_dt_ns) >= cfg_.vision_lost_s) {
    std::ostringstream os;
    os << "vision lost: fewer than " << cfg_.min_landmarks << " landmarks for "
       << cfg_.vision_lost_s << " s up to t=" << toSeconds(t1) << " s";
    low_vision_knots_ = 0;
    restartAfterFailure(t1, os);
    return;
  }
  const auto t_cov = std::chrono::steady_clock::now();
  emitEstimates(unsolved_knots_);
  unsolved_knots_ = 0;
  st.t_cov_s = secondsSince(t_cov);

  const auto t_marg = std::chrono::steady_clock::now();
  marginalizeOldest();
  st.t_marg_s = secondsSince(t_marg);
  trimBuffers();

  st.knots = static_cast<int>(knots_.size());
  for (const auto& [id, l] : landmarks_) {
    if (!l.in_problem) continue;
    ++st.landmarks;
    for (const Observation& o : l.obs) st.projection_factors += o.residual ? 1 : 0;
  }
  for (const Interval& i : intervals_) st.motion_factors += static_cast<int>(i.motion_factors.size());
  st.t_total_s = t_before_s + secondsSince(t_start);
  stats_.push_back(st);
}

int Estimator::activeLandmarks() const {
  int n = 0;
  for (const auto& [id, l] : landmarks_) n += l.in_problem ? 1 : 0;
  return n;
}

void Estimator::restartAfterFailure(Timestamp t1, std::ostringstream& why) {
  WarmStart warm;
  const bool warm_on =
      cfg_.warm_restart > 0 || (cfg_.warm_restart < 0 && cfg_.method == Method::GpImu);
  const bool have_warm = warm_on && newestWarmState(t1, &warm, why);
  restartAt(t1, why.str(), have_warm ? &warm : nullptr);
}

bool Estimator::solve(ceres::Solver::Summary* summary) {
  ceres::Solver::Options opt = windowSolverOptions(cfg_);
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (auto& [id, l] : landmarks_)
    if (l.in_problem) ordering->AddElementToGroup(l.x.data(), 0);
  for (auto& k : knots_) {
    ordering->AddElementToGroup(k->T.data(), 1);
    ordering->AddElementToGroup(k->vel.data(), 1);
    ordering->AddElementToGroup(k->bias.data(), 1);
  }
  opt.linear_solver_ordering.reset(ordering);
  if (ordering->NumElements() == 0) return false;
  if (fault_at_ns_ && knots_.back()->t_ns >= *fault_at_ns_) {
    fault_at_ns_.reset();
    fault_t_ns_ = knots_.back()->t_ns;
    fault_id_ =
        problem_->AddResidualBlock(new NonFiniteResidual, nullptr, knots_.back()->T.data());
  }
  ceres::Solve(opt, problem_.get(), summary);
  return true;
}

void Estimator::injectNonFiniteResidualForTesting(Timestamp t_ns) { fault_at_ns_ = t_ns; }

void Estimator::removeInjectedFault() {
  if (fault_id_) problem_->RemoveResidualBlock(fault_id_);
  fault_id_ = nullptr;
}

std::string Estimator::invalidResidual() const {
  // The first residual (prior, motion factors, observations) that cannot be evaluated at the
  // starting point of the failed solve, named by its state: where the fault is.
  const auto bad = [this](ceres::ResidualBlockId id) {
    const int n = problem_->GetCostFunctionForResidualBlock(id)->num_residuals();
    std::vector<double> r(n);
    double cost = 0;
    if (!problem_->EvaluateResidualBlock(id, false, &cost, r.data(), nullptr)) return true;
    const auto finite = [](double x) { return std::isfinite(x); };
    return !std::isfinite(cost) || !std::all_of(r.begin(), r.end(), finite);
  };
  std::ostringstream os;
  if (fault_id_ && bad(fault_id_)) {
    os << "non-finite residual injected for testing on the pose of the knot at t="
       << toSeconds(fault_t_ns_) << " s";
    return os.str();
  }
  for (ceres::ResidualBlockId id : prior_ids_)
    if (bad(id)) return "non-finite marginalization prior on the window's oldest knots";
  for (const Interval& iv : intervals_)
    for (ceres::ResidualBlockId id : iv.motion_factors)
      if (bad(id)) {
        os << "non-finite motion factor of the interval t=" << toSeconds(iv.t0_ns) << ".."
           << toSeconds(iv.t1_ns) << " s";
        return os.str();
      }
  for (const auto& [key, l] : landmarks_)
    for (const Observation& o : l.obs)
      if (o.residual && bad(o.residual)) {
        os << "non-finite projection of landmark " << key << " (feature " << l.feature_id
           << ") observed at t=" << toSeconds(o.t_ns) << " s";
        return os.str();
      }
  return "every residual is finite at the starting point (a linear-solver failure)";
}

int Estimator::rejectOutliers(bool unevaluable_only) {
  int removed = 0;
  std::vector<std::int64_t> drop;
  for (auto& [id, l] : landmarks_) {
    if (!l.in_problem) continue;
    for (Observation& o : l.obs) {
      if (!o.residual) continue;
      double cost = 0;
      double r[2];
      const bool ok = problem_->EvaluateResidualBlock(o.residual, false, &cost, r, nullptr);
      const double sq = o.noise_scale * (r[0] * r[0] + r[1] * r[1]);
      if (!ok || (!unevaluable_only && sq > cfg_.chi2_gate)) {
        problem_->RemoveResidualBlock(o.residual);
        o.residual = nullptr;
        o.outlier = true;
        ++l.outliers;
        if (record_obs_)
          obs_events_.push_back({ObservationEvent::Gated, l.feature_id, o.t_ns, id, ok ? sq : 0.0});
        if (cfg_.track_outlier_memory) {
          FeatureOutliers& f = feature_outliers_[l.feature_id];
          ++f.gated;
          f.last_t_ns = o.t_ns;
        }
        ++removed;
      }
    }
    if (gatedCount(l) > cfg_.max_outliers_per_track && windowGatedShare(l) > cfg_.max_outlier_share)
      drop.push_back(id);
  }
  // Bounded on a long run (a front-end's ids come back only by re-identification within 2 s).
  forgetSilentIds(feature_outliers_, last_obs_t_ns_, kSeenFeatureMemoryNs, kSeenFeaturesPruneSize,
                  &outliers_prune_at_, [](const FeatureOutliers& f) { return f.last_t_ns; });
  for (std::int64_t key : drop) {
    const Landmark& l = landmarks_.at(key);
    if (cfg_.track_outlier_memory) feature_outliers_[l.feature_id].dropped = true;
    if (record_obs_)
      obs_events_.push_back({ObservationEvent::TrackDropped, l.feature_id, l.obs.back().t_ns, key, 0.0});
    feature_to_landmark_.erase(l.feature_id);
    removeLandmark(key);
  }
  return removed;
}

double Estimator::windowGatedShare(const Landmark& l) const {
  if (cfg_.max_outlier_share <= 0) return 1.0;  // the count alone decides
  int tested = 0, gated = 0;
  for (const Observation& o : l.obs) {
    tested += (o.residual != nullptr || o.outlier) ? 1 : 0;
    gated += o.outlier ? 1 : 0;
  }
  return tested > 0 ? static_cast<double>(gated) / tested : 0.0;
}

int Estimator::gatedCount(const Landmark& l) const {
  if (!cfg_.track_outlier_memory) return l.outliers;
  const auto it = feature_outliers_.find(l.feature_id);
  return it == feature_outliers_.end() ? 0 : it->second.gated;
}

bool Estimator::healthy(std::string* why) const {
  std::ostringstream os;
  for (const auto& k : knots_) {
    const SE3d T = k->pose();
    const Vec3 v = model_->worldVelocity(*k);
    bool finite = T.translation().allFinite() && T.quat().coeffs().allFinite() && v.allFinite();
    for (double b : k->bias) finite = finite && std::isfinite(b);
    if (!finite) {
      os << "non-finite state at knot t=" << toSeconds(k->t_ns) << " s";
      *why = os.str();
      return false;
    }
    if (v.norm() > cfg_.max_speed) {
      os << "speed " << v.norm() << " m/s exceeds " << cfg_.max_speed << " at t=" << toSeconds(k->t_ns) << " s";
      *why = os.str();
      return false;
    }
    if (k->b_a().norm() > cfg_.max_bias_accel || k->b_g().norm() > cfg_.max_bias_gyro) {
      os << "bias out of range (|b_a|=" << k->b_a().norm() << ", |b_g|=" << k->b_g().norm()
         << ") at t=" << toSeconds(k->t_ns) << " s";
      *why = os.str();
      return false;
    }
  }
  return true;
}

bool Estimator::newestWarmState(Timestamp t, WarmStart* w, std::ostream& why) const {
  if (knots_.empty() || init_->warmRestartedWithin(t, cfg_.warm_min_interval_s)) return false;
  const NavState x = knotState(*knots_.back());
  if (!x.T_w_b.translation().allFinite() || !x.v_w.allFinite() || !(x.v_w.norm() < cfg_.max_speed))
    return false;
  *w = WarmStart{};
  w->state = x;
  // Its pose covariance carries the drift so far into the new window's first-knot prior.
  std::vector<Mat6> covs;
  if (poseCovariances({knots_.back().get()}, &covs)) w->pose_cov = covs.front();
  why << "; warm restart from the state at t=" << toSeconds(x.t_ns) << " s";
  return true;
}

void Estimator::restartAfterImuGap(Timestamp t_before, Timestamp t_after) {
  const double gap_s = toSeconds(t_after - t_before);
  std::ostringstream os;
  os << "IMU gap of " << gap_s << " s at t=" << toSeconds(t_before) << " s";
  WarmStart warm;
  const bool have_warm = cfg_.warm_restart != 0 && gap_s <= cfg_.warm_max_gap_s &&
                         newestWarmState(t_after, &warm, os);
  if (have_warm) {
    // Dead-reckoned across the gap now (on the straight line between the samples either side),
    // so that nothing after the restart needs a sample from before the gap.
    Preintegrator pre(cfg_.inertial.preintegration, warm.state.b_a, warm.state.b_g);
    pre.integrate(imu_, warm.state.t_ns, t_after);
    warm.state = pre.at(t_after).predict(warm.state, cfg_.inertial.gravity_w);
    warm.imu_gap_s = gap_s;
  }
  // The windows after the gap fit their IMU models (GP-IMU's regression, CT-IMU's adaptive Qc)
  // to samples after it only.
  const auto first_after = std::lower_bound(
      imu_.begin(), imu_.end(), t_after, [](const ImuSample& s, Timestamp t) { return s.t_ns < t; });
  imu_.erase(imu_.begin(), first_after);
  restartAt(t_after, os.str(), have_warm ? &warm : nullptr);
}

void Estimator::restartAt(Timestamp t_ns, const std::string& why, const WarmStart* warm) {
  // A failure soon after the previous restart (the same cause met again, or data that cannot
  // be used): the next attempt waits a back-off that doubles each time, so no failure is
  // re-entered at the same time and the restarts per second of data stay bounded.
  const Timestamp requested = t_ns;
  const bool rapid = last_restart_ns_ != std::numeric_limits<Timestamp>::min() &&
                     t_ns < last_restart_ns_ + fromSeconds(cfg_.restart_backoff_window_s);
  std::string what = why;
  if (rapid) {
    restart_backoff_ns_ = restart_backoff_ns_ == 0
                              ? cfg_.knot_dt_ns
                              : std::min(2 * restart_backoff_ns_, fromSeconds(cfg_.restart_backoff_max_s));
    t_ns = std::max(t_ns, last_restart_ns_) + restart_backoff_ns_;
    std::ostringstream os;
    os << why << "; again within " << cfg_.restart_backoff_window_s
       << " s of the last restart: the next attempt waits until t=" << toSeconds(t_ns) << " s";
    what = os.str();
  } else {
    restart_backoff_ns_ = 0;
  }
  last_restart_ns_ = t_ns;  // the back-off only moves it later
  failures_.push_back({requested, what});
  unsolved_knots_ = 0;
  landmarks_.clear();
  feature_to_landmark_.clear();
  intervals_.clear();
  knots_.clear();
  resetProblem();
  initialized_ = false;
  init_->restartAt(t_ns, warm ? std::optional<WarmStart>(*warm) : std::nullopt);
  // Observations before the restart are of no use any more.
  while (!pending_obs_.empty() && pending_obs_.front().t_ns < t_ns) pending_obs_.pop_front();
}

void Estimator::startWindow(const WindowStart& start) {
  const NavState& s0 = start.state;
  resetProblem();
  knots_.clear();
  intervals_.clear();
  model_->setStartTime(s0.t_ns);
  auto k = makeKnot(arena_);
  k->index = next_knot_index_++;
  k->t_ns = s0.t_ns;
  k->setPose(s0.T_w_b);
  // Angular rate at t0 from the IMU (bias-corrected) for the CT-IMU twist.
  Vec3 omega = Vec3::Zero();
  for (const ImuSample& s : imu_)
    if (s.t_ns >= s0.t_ns) {
      omega = s.gyro - s0.b_g;
      break;
    }
  model_->setVelocity(*k, s0.v_w, omega);
  for (int i = 0; i < 3; ++i) {
    k->bias[i] = s0.b_a[i];
    k->bias[3 + i] = s0.b_g[i];
  }
  addKnotBlocks(*k);
  // The prior on the first knot, in tangent coordinates [rho; phi | vel | b_a; b_g], expressed
  // as a MarginalizationPrior so that the marginalization carries it like any other prior.
  const int nv = model_->velocitySize();
  const int n = 6 + nv + 6;
  const Eigen::MatrixXd J = firstKnotPriorSqrtInformation(start, nv, cfg_);
  std::vector<BlockSpec> blocks = {{k->T.data(), 7, BlockKind::SE3},
                                   {k->vel.data(), nv, BlockKind::Euclidean},
                                   {k->bias.data(), 6, BlockKind::Euclidean}};
  std::vector<std::vector<double>> x0 = {std::vector<double>(k->T.begin(), k->T.end()),
                                         std::vector<double>(k->vel.begin(), k->vel.begin() + nv),
                                         std::vector<double>(k->bias.begin(), k->bias.end())};
  installPrior(std::make_unique<MarginalizationPrior>(blocks, x0, J, Eigen::VectorXd::Zero(n)));
  knots_.push_back(std::move(k));
  initialized_ = true;
  // Landmarks start afresh; observations before t0 are discarded.
  landmarks_.clear();
  feature_to_landmark_.clear();
  while (!pending_obs_.empty() && pending_obs_.front().t_ns < s0.t_ns) pending_obs_.pop_front();
  Estimate e;
  e.state = s0;
  estimates_.push_back(e);
}

NavState Estimator::knotState(const Knot& k) const {
  NavState s;
  s.t_ns = k.t_ns;
  s.T_w_b = k.pose();
  s.v_w = model_->worldVelocity(k);
  s.b_a = k.b_a();
  s.b_g = k.b_g();
  return s;
}

void Estimator::emitEstimates(int n) {
  const int nk = static_cast<int>(knots_.size());
  n = std::min(n, nk);
  std::vector<Mat6> covs;
  std::vector<const Knot*> newest;
  for (int i = nk - n; i < nk; ++i) newest.push_back(knots_[i].get());
  const bool have_cov = compute_cov_ && poseCovariances(newest, &covs);
  for (int i = 0; i < n; ++i) {
    const Knot& k = *newest[i];
    Estimate e;
    e.state = knotState(k);
    if (have_cov) {
      e.pose_cov = covs[i];
      e.has_covariance = true;
    }
    estimates_.push_back(e);
    // Requested times inside the interval that ends at this knot.
    const Interval* iv = intervalByIndex(k.index - 1);
    if (!iv) continue;
    const Knot& a = *knots_[nk - n + i - 1];
    while (!requested_.empty() && requested_.front() <= iv->t1_ns) {
      const Timestamp t = requested_.front();
      requested_.erase(requested_.begin());
      if (t < iv->t0_ns) continue;  // before the window: cannot be answered causally
      Estimate r;
      r.state.t_ns = t;
      r.state.T_w_b = model_->poseAt(*iv, a, k, t);
      r.state.b_a = k.b_a();
      r.state.b_g = k.b_g();
      requested_out_.push_back(r);
    }
  }
}

void Estimator::trimBuffers() {
  if (knots_.empty()) return;
  const Timestamp keep_from = knots_.front()->t_ns - 2 * model_->imuMarginNs() - cfg_.knot_dt_ns;
  size_t n = 0;
  while (n + 1 < imu_.size() && imu_[n + 1].t_ns < keep_from) ++n;
  if (n > 0) imu_.erase(imu_.begin(), imu_.begin() + n);
}

}  // namespace gpeio::backend

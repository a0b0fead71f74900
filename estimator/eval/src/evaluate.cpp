#include "gpeio/eval/evaluate.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gpeio::eval {

AbsoluteResult absoluteResult(const std::vector<StampedPose>& gt,
                              const std::vector<StampedPose>& est, const AlignmentConfig& cfg,
                              double path_length_m) {
  AbsoluteResult r;
  r.alignment = alignTrajectory(gt, est, cfg);
  const std::vector<StampedPose> al = applyAlignment(r.alignment, est);
  absoluteErrors(gt, al, &r.trans_per_pose_m, &r.rot_per_pose_deg);
  r.trans_m = computeStats(r.trans_per_pose_m);
  r.rot_deg = computeStats(r.rot_per_pose_deg);
  if (path_length_m > 0) {
    r.trans_rmse_pct = 100.0 * r.trans_m.rmse / path_length_m;
    r.trans_mean_pct = 100.0 * r.trans_m.mean / path_length_m;
  }
  return r;
}

namespace {

void requireFinite(double v, const std::string& metric) {
  if (!std::isfinite(v))
    throw std::runtime_error("evaluate: " + metric + " is " + std::to_string(v) +
                             " (not finite: an input pose or the alignment is out of range)");
}

void requireFinite(const ErrorStats& s, const std::string& metric) {
  requireFinite(s.rmse, metric + " RMSE");
  requireFinite(s.mean, metric + " mean");
  requireFinite(s.max, metric + " max");
}

void requireFinite(const AbsoluteResult& r, const std::string& name) {
  requireFinite(r.trans_m, name + " translation error");
  requireFinite(r.rot_deg, name + " rotation error");
  requireFinite(r.trans_rmse_pct, name + " translation RMSE % of the path");
  requireFinite(r.trans_mean_pct, name + " translation mean % of the path");
}

/// A metric that is inf or NaN must never be printed as a result.
void requireFiniteMetrics(const EvalResult& r) {
  requireFinite(r.path_length_m, "ground-truth path length");
  requireFinite(r.path_length_matched_m, "matched ground-truth path length");
  requireFinite(r.windowed, "windowed");
  requireFinite(r.ate, "ATE");
  for (const RelativeError& e : r.relative) {
    const std::string name = "relative error over " + std::to_string(e.length_m) + " m";
    requireFinite(e.trans_m, name + " translation");
    requireFinite(e.rot_deg, name + " rotation");
  }
  if (r.has_nees) {
    requireFinite(r.nees_summary.mean_pos, "mean position NEES");
    requireFinite(r.nees_summary.mean_ori, "mean orientation NEES");
    requireFinite(r.nees_summary.mean_pose, "mean pose NEES");
  }
}

}  // namespace

AlignMethod neesAlignMethod(AlignMethod headline, NeesAlignment mode) {
  if (mode == NeesAlignment::Headline || headline == AlignMethod::None) return headline;
  return AlignMethod::PosYawFirstPose;
}

EvalResult evaluate(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est,
                    const EvalConfig& cfg, const std::vector<StampedCovariance>* cov,
                    const std::vector<PoseRate>* gt_rates) {
  EvalResult r;
  const Association a = associate(gt, est, cfg.association, gt_rates);
  r.association_method = associationName(cfg.association.method, gt_rates != nullptr);
  r.n_est = est.size();
  r.n_gt = gt.size();
  r.n_matched = a.est.size();
  r.n_unmatched = a.n_unmatched;
  r.max_abs_dt_ns = a.max_abs_dt_ns;
  if (a.est.empty())
    throw std::invalid_argument(
        "evaluate: no estimate pose matched the ground truth (estimate " +
        std::to_string(est.front().t_ns) + ".." + std::to_string(est.back().t_ns) +
        " ns, ground truth " + std::to_string(gt.front().t_ns) + ".." +
        std::to_string(gt.back().t_ns) + " ns; wrong time base or offset?)");
  r.t_first_ns = a.gt.front().t_ns;
  r.t_last_ns = a.gt.back().t_ns;
  r.duration_s = toSeconds(r.t_last_ns - r.t_first_ns);
  r.path_length_m = pathLength(gt, r.t_first_ns, r.t_last_ns);
  r.path_length_matched_m = accumulatedDistance(a.gt).back();
  for (const auto& p : a.est) r.t_ns.push_back(p.t_ns);

  r.windowed = absoluteResult(a.gt, a.est, cfg.alignment, r.path_length_m);
  AlignmentConfig all;
  all.method = AlignMethod::SE3;
  all.window_ns = 0;
  all.min_extent_m = cfg.alignment.min_extent_m;
  all.allow_fallback = true;
  r.ate = absoluteResult(a.gt, a.est, all, r.path_length_m);

  if (cfg.compute_relative) {
    const auto lengths = relativeLengths(cfg.relative, r.path_length_m);
    for (std::size_t i = 0; i < lengths.size(); ++i) {
      if (!(lengths[i] > 0)) continue;
      RelativeError e = relativeError(a.gt, a.est, lengths[i],
                                      cfg.relative.max_dist_diff_frac * lengths[i],
                                      r.windowed.alignment.scale);
      if (cfg.relative.lengths_m.empty()) e.length_pct = cfg.relative.lengths_pct[i];
      r.relative.push_back(e);
    }
  }
  if (cov != nullptr) {
    AlignmentConfig nees_cfg = cfg.alignment;
    nees_cfg.method = neesAlignMethod(cfg.alignment.method, cfg.nees_alignment);
    r.nees_alignment = nees_cfg.method == cfg.alignment.method
                           ? r.windowed.alignment
                           : alignTrajectory(a.gt, a.est, nees_cfg);
    std::vector<StampedPose> gt_in_est(a.gt.size());
    for (std::size_t k = 0; k < a.gt.size(); ++k) {
      gt_in_est[k].t_ns = a.gt[k].t_ns;
      gt_in_est[k].T_w_b = r.nees_alignment.gtToEstimateFrame(a.gt[k].T_w_b);
    }
    r.nees = computeNees(gt_in_est, a.est, *cov, &r.nees_missing);
    r.nees_summary = summarizeNees(r.nees);
    r.has_nees = true;
  }
  requireFiniteMetrics(r);
  return r;
}

}  // namespace gpeio::eval

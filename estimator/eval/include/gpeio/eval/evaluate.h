// One-call trajectory evaluation: association, alignment, absolute and relative errors, NEES.
// The exact definitions are in estimator/eval/README.md.
#pragma once

#include <string>
#include <vector>

#include "gpeio/eval/alignment.h"
#include "gpeio/eval/association.h"
#include "gpeio/eval/metrics.h"
#include "gpeio/eval/nees.h"
#include "gpeio/eval/trajectory_io.h"

namespace gpeio::eval {

/// The alignment the NEES is computed under.
///   Gauge (default): the yaw and position of the first matched pose (PosYawFirstPose), the
///     gauge a visual-inertial estimator fixes at its first state (gpeio holds its first knot's
///     yaw and position to 1e-5 rad and 1e-5 m), so that its covariance is relative to that pose.
///     With a headline of None it is None. A fit over a window adds an error of its own that
///     no covariance holds: on the room flight (8 whole runs) yaw + position on the first 5 s
///     gives GP-IMU an orientation ANEES of 6.81, the first pose 2.72, and an SE(3) fit also
///     carries the early tilt error onto the whole run (one 59.5 s poster run: 1591 against
///     3.9).
///   Headline: the headline alignment, whatever it is.
enum class NeesAlignment { Gauge, Headline };

/// The alignment method NEES uses for a headline method under `mode`.
AlignMethod neesAlignMethod(AlignMethod headline, NeesAlignment mode);

struct EvalConfig {
  AssociationConfig association;  ///< default: interpolated ground truth (gaps <= 25 ms)
  AlignmentConfig alignment;      ///< headline alignment; default SE(3) on the first 5 s
  NeesAlignment nees_alignment = NeesAlignment::Gauge;
  RelativeErrorConfig relative;   ///< default 10..50 % of the path length
  bool compute_relative = true;
};

/// Absolute errors of the matched poses under one alignment.
struct AbsoluteResult {
  AlignmentResult alignment;
  ErrorStats trans_m, rot_deg;
  double trans_rmse_pct = 0;  ///< 100 * trans_m.rmse / path_length_m
  double trans_mean_pct = 0;  ///< 100 * trans_m.mean / path_length_m  (the peers' MPE %)
  std::vector<double> trans_per_pose_m, rot_per_pose_deg;
};

struct EvalResult {
  std::string association_method;  ///< "nearest", "hermite" or "linear"
  std::size_t n_est = 0, n_gt = 0, n_matched = 0, n_unmatched = 0;
  Timestamp t_first_ns = 0, t_last_ns = 0;  ///< matched span (estimate times + offset)
  Timestamp max_abs_dt_ns = 0;
  double duration_s = 0;
  double path_length_m = 0;          ///< raw ground truth between t_first and t_last
  double path_length_matched_m = 0;  ///< ground truth at the matched poses only
  std::vector<Timestamp> t_ns;       ///< matched estimate times (per-pose arrays follow these)
  AbsoluteResult windowed;           ///< configured alignment and window
  AbsoluteResult ate;                ///< SE(3) Umeyama on all matched poses (= evo APE -a)
  std::vector<RelativeError> relative;
  bool has_nees = false;
  std::size_t nees_missing = 0;      ///< matched poses without a covariance line
  AlignmentResult nees_alignment;    ///< the fit the NEES uses (EvalConfig::nees_alignment)
  std::vector<NeesSample> nees;      ///< ground truth mapped into the estimate frame by it
  NeesSummary nees_summary;
};

/// Throws std::invalid_argument when nothing can be matched (message says why). gt_rates: the
/// ground truth's velocities, one per sample (GroundTruthTrajectory::ratesOrNull()); with them
/// the default association interpolates by cubic Hermite.
EvalResult evaluate(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est,
                    const EvalConfig& cfg, const std::vector<StampedCovariance>* cov = nullptr,
                    const std::vector<PoseRate>* gt_rates = nullptr);

/// Absolute errors of matched pairs under a given alignment (percentages w.r.t. path_length_m).
AbsoluteResult absoluteResult(const std::vector<StampedPose>& gt,
                              const std::vector<StampedPose>& est, const AlignmentConfig& cfg,
                              double path_length_m);

/// JSON document (pretty-printed, 2-space indent). per_pose adds the per-pose arrays.
std::string toJson(const EvalResult& r, bool per_pose = false);
std::string toJson(const MonteCarloNees& mc, bool per_step = false);
/// Human-readable report (fixed-width table).
std::string toText(const EvalResult& r);
std::string toText(const MonteCarloNees& mc);

}  // namespace gpeio::eval

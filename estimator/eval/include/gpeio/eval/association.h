// Time association of an estimated trajectory with ground truth.
//   Interpolate (the default) : ground truth is interpolated at the estimate time between the
//                 two bracketing samples if they are at most max_gap_ns apart (default 25 ms);
//                 estimates outside the ground-truth span or across a larger gap are dropped.
//                 The default because the nearest sample can be several ms from the estimate:
//                 the GP-IMU grid starts 22 ms after the first IMU sample, 2 ms off a 200 Hz
//                 ground truth, which at 2 rad/s is a 0.2 deg "error" (it made the orientation
//                 NEES of a 10 s shapes run 20.7 instead of 2.0). The interpolant is cubic
//                 Hermite when the ground truth's velocities are given (PoseRate, e.g. the
//                 simulator's groundtruth_full.txt), else linear position / SLERP rotation.
//                 Linear/SLERP errs by O(dt^2 * angular acceleration): on the real ECD poster
//                 motion at 200 Hz that is 0.02-0.05 deg RMS at 2 ms off a sample, as large as
//                 the estimator's tilt sigma; Hermite errs by O(dt^4) (about 1e-3 deg there).
//   Linear      : always linear position / SLERP rotation (the interpolant before 2026-12-22;
//                 reproduces the tables computed then).
//   Nearest     : for each estimate time t (plus time_offset_ns), the ground-truth sample with
//                 the smallest |t_gt - t| is used if that gap is <= max_dt_ns (default 10 ms,
//                 evo's --t_max_diff); an exact tie goes to the earlier sample (numpy argmin, as
//                 evo). A ground-truth sample may serve several estimates (as in evo). evo
//                 iterates over whichever trajectory is shorter; this iterates over the estimate
//                 (identical when the ground truth is the denser one, the usual case). Use it for
//                 numbers compared with evo's (its default association).
// Estimates that find no partner are dropped and counted.
#pragma once

#include <cstddef>
#include <vector>

#include "gpeio/core/types.h"

namespace gpeio::eval {

enum class AssociationMethod { Nearest, Interpolate, Linear };

/// Time derivatives of a ground-truth sample: world-frame linear velocity (m/s) and body-frame
/// angular rate (rad/s, d/dt R_w_b = R_w_b [omega_b]x), as groundtruth_full.txt holds them.
struct PoseRate {
  Vec3 v_w = Vec3::Zero();
  Vec3 omega_b = Vec3::Zero();
};

struct AssociationConfig {
  AssociationMethod method = AssociationMethod::Interpolate;
  Timestamp max_dt_ns = 10'000'000;   ///< Nearest: largest accepted |t_gt - t_est|
  Timestamp max_gap_ns = 25'000'000;  ///< Interpolate: largest bracketing ground-truth gap
  Timestamp time_offset_ns = 0;       ///< added to estimate times before matching
};

/// Matched pairs: gt[k] and est[k] belong together; t_ns of both is the (offset) estimate time
/// (est[k].t_ns keeps the estimate's own stamp; gt[k].t_ns = est[k].t_ns + offset).
struct Association {
  std::vector<StampedPose> gt;
  std::vector<StampedPose> est;
  std::vector<std::size_t> est_index;  ///< index of est[k] in the input estimate vector
  std::size_t n_est_total = 0;
  std::size_t n_unmatched = 0;
  Timestamp max_abs_dt_ns = 0;  ///< Nearest: largest time gap used; Interpolate: largest bracket
  bool hermite = false;         ///< the ground truth was interpolated by cubic Hermite
};

/// "nearest", "hermite" or "linear": what associate() does with this method and these rates.
const char* associationName(AssociationMethod method, bool have_rates);

/// gt_rates (optional) holds one PoseRate per ground-truth sample; with Interpolate it selects
/// the Hermite interpolant. Throws std::invalid_argument if an input is empty or not strictly
/// increasing in time, or if gt_rates has the wrong size or a non-finite entry.
Association associate(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est,
                      const AssociationConfig& cfg = {},
                      const std::vector<PoseRate>* gt_rates = nullptr);

/// Pose at t between a (t_a <= t) and b (t <= t_b): linear position, SLERP rotation.
SE3d interpolatePose(const StampedPose& a, const StampedPose& b, Timestamp t_ns);

/// Pose at t between a and b by cubic Hermite interpolation with the samples' rates: position
/// p(u) = h00 p_a + h10 dt v_a + h01 p_b + h11 dt v_b, rotation
/// R(u) = R_a Exp(h10 dt w_a + h01 phi + h11 dt Jr^-1(phi) w_b), phi = Log(R_a^-1 R_b), with
/// u = (t - t_a) / dt and the Hermite basis h.. . It meets both samples' poses and rates exactly.
SE3d interpolatePoseHermite(const StampedPose& a, const PoseRate& rate_a, const StampedPose& b,
                            const PoseRate& rate_b, Timestamp t_ns);

/// Path length of a trajectory: sum of |p_{i+1} - p_i| over consecutive samples whose times lie
/// in [t_begin, t_end].
double pathLength(const std::vector<StampedPose>& traj, Timestamp t_begin, Timestamp t_end);

/// Cumulative distance d_k = sum_{i<k} |p_{i+1} - p_i| (d_0 = 0).
std::vector<double> accumulatedDistance(const std::vector<StampedPose>& traj);

}  // namespace gpeio::eval

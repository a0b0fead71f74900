// Time association of an estimated trajectory with ground truth.
//   Interpolate (the default) : ground truth is interpolated at the estimate time between the
//                 two bracketing samples (linear position, SLERP rotation) if they are at most
//                 max_gap_ns apart (default 25 ms); estimates outside the ground-truth span or
//                 across a larger gap are dropped. The default because the nearest sample can
//                 be several ms from the estimate: the GP-IMU grid starts 22 ms after the first
//                 IMU sample, 2 ms off a 200 Hz ground truth, which at 2 rad/s is a 0.2 deg
//                 "error" (it made the orientation NEES of a 10 s shapes run 20.7 instead of 2.0).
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

enum class AssociationMethod { Nearest, Interpolate };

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
};

/// Throws std::invalid_argument if an input is empty or not strictly increasing in time.
Association associate(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est,
                      const AssociationConfig& cfg = {});

/// Pose at t between a (t_a <= t) and b (t <= t_b): linear position, SLERP rotation.
SE3d interpolatePose(const StampedPose& a, const StampedPose& b, Timestamp t_ns);

/// Path length of a trajectory: sum of |p_{i+1} - p_i| over consecutive samples whose times lie
/// in [t_begin, t_end].
double pathLength(const std::vector<StampedPose>& traj, Timestamp t_begin, Timestamp t_end);

/// Cumulative distance d_k = sum_{i<k} |p_{i+1} - p_i| (d_0 = 0).
std::vector<double> accumulatedDistance(const std::vector<StampedPose>& traj);

}  // namespace gpeio::eval

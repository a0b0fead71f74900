// Aligning an estimated trajectory to ground truth: find (s, R, t) with
//   p_gt ~= s R p_est + t,  R_gt ~= R R_est          ("gt = s R est + t", as in
// rpg_trajectory_evaluation and evo), fitted on the matched poses of an alignment window.
//
// Methods (AlignMethod):
//   None            identity.
//   SE3             Umeyama on positions, scale 1 (evo -a, rpg se3).
//   Sim3            Umeyama on positions with scale (evo -as, rpg sim3).
//   PosYaw          4-DoF: rotation about world z + translation, least squares on positions
//                   (rpg posyaw with n > 1): yaw = atan2(C10 - C01, C00 + C11), C = sum y_c x_c^T.
//   SE3FirstPose    R = R_gt0 R_est0^T, t = p_gt0 - R p_est0 (rpg se3 n=1, evo --align_origin).
//   PosYawFirstPose yaw of R_gt0 R_est0^T, t = p_gt0 - R p_est0 (rpg posyaw n=1).
//
// Window: the poses with t_k - t_0 <= window_ns (t_0 = first matched time; window_ns <= 0
// means all poses, i.e. evo -a / rpg align_num_frames = -1).
//
// Degenerate window: a position-only fit cannot determine the rotation if the window's
// ground-truth positions are (nearly) a point or a line. With sigma_1 >= sigma_2 >= sigma_3 the
// principal standard deviations of the window's ground-truth positions (and sigma_xy the
// largest one of their horizontal projection), the fit is declared ill-conditioned when
//   SE3/Sim3: fewer than 3 poses or sigma_2 < min_extent_m;
//   PosYaw  : fewer than 2 poses or sigma_xy < min_extent_m.
// Then (if allow_fallback) a pose-based fit over the same window is used instead: the rotation
// is the chordal mean of R_gt,k R_est,k^T over the window (projected to SO(3), or to its best
// yaw for PosYaw), scale 1, and t = mean(p_gt) - R mean(p_est). AlignmentResult says so.
//
// Rotation check of a position fit (SE3, Sim3, PosYaw on more than one pose): a window that
// passes the rule above can still fix its rotation poorly when its spread is small against the
// estimate's own position errors there (the slow first 5 s of poster_6dof span 0.17 x 0.05 x
// 0.01 m). The fit's rotation then follows those errors, and every later pose carries the
// tilt or yaw it put in. rotation_vs_orientations_deg is the angle between the fit's R and the
// rotation the window's orientations give, the chordal mean of R_gt,k R_est,k^T projected to
// SO(3) (to its best yaw for PosYaw): the rotation error the fit adds as far as the
// orientations, which a visual-inertial estimate has to a fraction of a degree, can tell.
// fit_residual_m is the fit's position residual RMS.
#pragma once

#include <string>
#include <vector>

#include "gpeio/core/types.h"

namespace gpeio::eval {

enum class AlignMethod { None, SE3, Sim3, PosYaw, SE3FirstPose, PosYawFirstPose };

/// "none" | "se3" | "sim3" | "posyaw" | "se3-first" | "posyaw-first" (throws otherwise).
AlignMethod parseAlignMethod(const std::string& name);
const char* toString(AlignMethod m);

struct AlignmentConfig {
  AlignMethod method = AlignMethod::SE3;  ///< SE3 on [0, 5 s] is the peers' protocol
  Timestamp window_ns = 5 * kSToNs;       ///< <= 0: use all matched poses
  double min_extent_m = 0.05;             ///< see the degeneracy rule above
  bool allow_fallback = true;             ///< false: throw on a degenerate window instead
};

/// p_gt ~= scale * T_gt_est.so3() * p_est + T_gt_est.translation().
struct AlignmentResult {
  AlignMethod requested = AlignMethod::None;
  std::string method_used = "none";  ///< e.g. "se3-umeyama", "se3-orientation-fallback"
  bool fallback = false;
  std::string note;                  ///< why a fallback was taken (empty otherwise)
  double scale = 1.0;
  SE3d T_gt_est;
  std::size_t n_used = 0;            ///< poses in the fit
  Timestamp t_begin_ns = 0, t_end_ns = 0;  ///< window actually used
  Vec3 principal_std_m = Vec3::Zero();     ///< sigma_1..3 of the window's gt positions
  double horizontal_std_m = 0.0;           ///< sigma_xy
  double fit_residual_m = 0.0;             ///< RMS of p_gt - (s R p_est + t) over the window
  double rotation_vs_orientations_deg = 0.0;  ///< see above (0: not a multi-pose position fit)

  Vec3 applyToPoint(const Vec3& p_est) const;
  SE3d applyToPose(const SE3d& T_w_b_est) const;  ///< (s R p + t, R R_est)
  /// Ground-truth pose expressed in the estimate's world: p = R^T (p_gt - t) / s, R^T R_gt.
  SE3d gtToEstimateFrame(const SE3d& T_w_b_gt) const;
};

/// Closed-form Umeyama (1991) similarity p_dst ~= s R p_src + t (least squares). With
/// with_scale = false, s = 1. yaw_only restricts R to a rotation about z (scale is then 1).
/// Needs >= 1 point; the rotation is arbitrary for degenerate sets (callers check conditioning).
struct Similarity {
  double s = 1.0;
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
};
Similarity umeyama(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, bool with_scale,
                   bool yaw_only = false);

/// Best rotation about z approximating M in the Frobenius sense (maximises trace(Rz^T M)).
double bestYaw(const Mat3& M);
Mat3 rotZ(double yaw);

/// Fits the alignment on the matched pairs (gt[k], est[k]) (same length, time-sorted).
/// Throws std::invalid_argument on empty/mismatched input, or on a degenerate window when
/// allow_fallback is false.
AlignmentResult alignTrajectory(const std::vector<StampedPose>& gt,
                                const std::vector<StampedPose>& est, const AlignmentConfig& cfg);

/// Applies the alignment to every pose of est.
std::vector<StampedPose> applyAlignment(const AlignmentResult& a,
                                        const std::vector<StampedPose>& est);

}  // namespace gpeio::eval

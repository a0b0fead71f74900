// Frame-based verification of event-tracked features: at each intensity frame, the
// feature's template patch (log intensity of its anchor frame, P x P around c_ref) is aligned
// to the new frame by inverse-compositional Gauss-Newton (Baker & Matthews 2004) with an affine
// warp and an additive log-intensity bias (a global brightness gain):
//   x_img = W(x; p) = c + A x,   x = template offset from c_ref (integer grid, |x|, |y| <= half),
//   residual e(x) = L_frame(W(x; p)) - b - T(x),  T(x) = L_anchor(c_ref + x).
// c is then the image of the keypoint c_ref in the new frame, and A tells how the patch has
// deformed (scale, shear) since the anchor. Starting point: the event tracker's position and
// rotation (A = R(theta)^T, the inverse of the event warp's rotation).
// The template side (T, its gradient, the 7 x 7 Gauss-Newton matrix) is computed once per
// anchor and cached (FrameAlignTemplate), so one iteration costs one bilinear sample and a
// 7-vector accumulation per pixel.
// Quality: zero-normalised cross-correlation (NCC) of the aligned frame patch with T. A patch
// straddling an occlusion boundary (foreground and background moving differently) cannot be
// aligned by one affine warp and gets a low NCC.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "gpeio/frontend/patch_cost.h"

namespace gpeio::frontend {

struct FrameAlignOptions {
  int max_iterations = 8;
  double step_tol_px = 0.01;   ///< stop when the position moves less than this ...
  double shape_tol = 1e-3;     ///< ... and the affine increment is below this (Frobenius)
  double max_shift_px = 4.0;   ///< fail if the position moves farther than this from the start
  double min_quadrant_var = 1e-3;  ///< log-intensity variance below which a quadrant is flat
  double quadrant_damping = 0.1;   ///< quadrant step: (H + damping trace(H)/2 I)^-1 g
  /// Least fraction of the warped patch inside the frame; the points outside are left out of
  /// the fit and the scores (1: the whole patch must be inside).
  double min_inside_fraction = 1.0;
};

/// Cached template side of one anchor (rebuilt when the anchor changes).
struct FrameAlignTemplate {
  bool valid = false;
  int half = 0;
  Eigen::Vector2d c_ref = Eigen::Vector2d::Zero();
  std::vector<float> T, gx, gy;  ///< P*P, row-major grid
  double mean_T = 0, var_T = 0;  ///< mean and variance of T (NCC)
  Eigen::Matrix<double, 7, 7> Hinv = Eigen::Matrix<double, 7, 7>::Zero();
};

/// Samples the anchor's log intensity (GradientImage::L) and gradient at c_ref + x with
/// bilinear interpolation. valid = false if the patch is not inside the image (1 px margin),
/// T is flat (variance ~ 0) or the Gauss-Newton matrix is singular.
void buildFrameAlignTemplate(const GradientImage& anchor, const Eigen::Vector2d& c_ref, int half,
                             FrameAlignTemplate* t);

struct FrameAlignResult {
  bool valid = false;      ///< converged inside the image and within max_shift_px
  Eigen::Vector2d c = Eigen::Vector2d::Zero();    ///< image of c_ref in the frame
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();  ///< template offset -> frame offset
  double bias = 0;         ///< log-intensity offset frame - template
  bool out_of_image = false;  ///< failed because the warped patch left the frame
  double ncc = 0;          ///< zero-normalised cross-correlation at the solution, [-1, 1]
  /// Smallest NCC of the four quadrants of the patch (those with template contrast), 1 if none:
  /// a patch over an occlusion boundary can keep a high overall NCC while one side slides.
  double ncc_min_quadrant = 1;
  /// Largest translation (px, template frame) that one quadrant would take on its own from the
  /// solution (one regularised Gauss-Newton step on that quadrant's residual): two surfaces
  /// moving differently inside the patch (a T-junction at an occlusion boundary) pull the
  /// quadrants apart although the whole patch still correlates well.
  double max_quadrant_shift = 0;
  int iterations = 0;
};

/// Aligns t to `frame` (a GradientImage with L filled; only L is read) from (c0, A0).
FrameAlignResult alignToFrame(const FrameAlignTemplate& t, const GradientImage& frame,
                              const Eigen::Vector2d& c0, const Eigen::Matrix2d& A0,
                              const FrameAlignOptions& opt);

namespace detail {
/// True if every grid point c + A u (|ux|, |uy| <= half) of the warped patch is inside a
/// width x height frame for bilinear sampling (alignToFrame's per-point test), from the four
/// corners: then alignToFrame samples the patch without testing each point.
bool warpedPatchInside(const Eigen::Vector2d& c, const Eigen::Matrix2d& A, int half, int width,
                       int height);
}  // namespace detail

/// Largest deviation of the singular values of A from 1 (0 for a rotation): how much the
/// patch has been scaled or sheared since the anchor.
double affineDeformation(const Eigen::Matrix2d& A);

}  // namespace gpeio::frontend

// Linearised EKLT patch model: the fast solver of the event tracker.
//
// The exact cost (patch_cost.h) re-samples the template B-spline at every pixel for every LM
// evaluation (about 130 flops x P^2 per evaluation). But at the start of every update the
// template is sampled at the same points W0(u) = c_ref + d0 + R(theta0) u (the feature is
// re-centred after each update, so d0 = 0, and theta changes slowly). So the template side is
// cached per feature, and the warp is linearised around (d0, theta0):
//   a(u; q) = v_hat^T B(u) z,   z = [1, dx - d0x, dy - d0y, theta - theta0],
//   B(u) = [g, H e_x, H e_y, H dW/dtheta]  (2 x 4; g, H = template gradient and its Jacobian
//          at W0(u), from the same quadratic B-spline as the exact cost),
// which is exact in phi (v_hat = (cos phi, sin phi)) and first order in (d, theta). Then every
// sum of the cost is a small quadratic form:
//   sum a^2 = z^T G(v, v) z,  G(v, w) = vx wx S00 + vx wy S01 + vy wx S01^T + vy wy S11,
//   S_ij = sum_u b_i b_j^T (b_0, b_1 = rows of B), built once per model;
//   sum a dE = v^T Q z,  Q = sum_u dE(u) B(u) (one pass over the non-zero pixels of dE);
// so an LM iteration costs ~200 flops instead of a pass over the patch. The model is rebuilt
// (one pass like one exact evaluation) when theta drifts more than a tolerance from theta0, and
// the solver re-linearises (rebuilds at the current estimate) when the translation leaves a
// trust radius, so large steps (bootstrap) are solved on the exact cost surface.
// At z = [1, 0, 0, 0] the model equals the exact cost (tests/frontend/test_patch_linear.cpp).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "gpeio/frontend/patch_cost.h"

namespace gpeio::frontend {

/// Patch pixels [x0, x1] x [y0, y1] (grid indices 0..P-1) that the cost uses: a patch clipped
/// by the image border uses only the pixels inside the image (no events exist outside).
struct PatchRect {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  ///< x1 < 0: the whole patch
  bool operator==(const PatchRect& o) const {
    return x0 == o.x0 && y0 == o.y0 && x1 == o.x1 && y1 == o.y1;
  }
  bool operator!=(const PatchRect& o) const { return !(*this == o); }
};

/// Cached template side of one feature's patch at (d0, theta0).
struct LinearPatchModel {
  bool valid = false;
  int half = 0;
  Eigen::Vector2d c_ref = Eigen::Vector2d::Zero();
  Eigen::Vector2d d0 = Eigen::Vector2d::Zero();
  double theta0 = 0;
  PatchRect valid_rect;  ///< pixels outside it have B = 0
  /// b[j][k] = B(u_k)(0, j), b[4 + j][k] = B(u_k)(1, j); k = row-major patch pixel.
  std::vector<float> b[8];
  Eigen::Matrix4d S00 = Eigen::Matrix4d::Zero(), S01 = Eigen::Matrix4d::Zero(),
                  S11 = Eigen::Matrix4d::Zero();
};

/// (Re)builds m at W0(u) = c_ref + d0 + R(theta0) u; reuses m's storage. Pixels whose W0 is
/// within 1.5 px of the template border, or outside `valid`, get B = 0 (as the exact cost).
void buildLinearPatchModel(const GradientImage& tmpl, const Eigen::Vector2d& c_ref, int half,
                           const Eigen::Vector2d& d0, double theta0, LinearPatchModel* m,
                           const PatchRect& valid = PatchRect());

/// The threshold lag of the event pattern (frontend README, section 2, "Threshold lag"): a
/// pixel fires only once its log intensity has moved by the contrast threshold C past the last
/// extremum it saw, so the expected increment is a(u) 1[D(u) > C], D(u) the log-intensity
/// change since that extremum (the template integrated along +v_hat, where the pixel's past
/// lies, to the first sign change of a = grad L . v_hat). Returns the shift s along
/// v_hat (template frame, px) that fitting the template to that masked pattern gives,
/// s = -sum (1 - m) a a_v / sum a_v^2, a_v = d a / d v_hat, at W(u) = c_ref + d + R(theta) u
/// over the pixels of `valid`; negative: the fit trails the scene. 0 if the patch has no
/// texture along v_hat. With `max_abs` > 0 (the caller clamps the lag to +-max_abs) it stops
/// walking once the lag is known to lie beyond the clamp and returns a value beyond it on the
/// same side, so the clamped lag equals the clamped full computation exactly; within the clamp
/// the value is the full computation's, bit for bit.
double thresholdLagAlongFlow(const GradientImage& tmpl, const Eigen::Vector2d& c_ref, int half,
                             const Eigen::Vector2d& d, double theta, double phi, double contrast,
                             const PatchRect& valid = PatchRect(), double max_abs = 0);

/// The measurement side: Q = sum dE(u) B(u) (2 x 4) and See = sum dE^2.
struct LinearPatchData {
  Eigen::Matrix<double, 2, 4> Q = Eigen::Matrix<double, 2, 4>::Zero();
  double See = 0;
};
/// dE: P*P values (row-major), every pixel (the tracker votes into a dense patch): one pass
/// with vectorised float partial sums, reduced in double (relative rounding ~1e-7).
LinearPatchData accumulateLinearData(const LinearPatchModel& m, const float* dE);

/// Cost, J^T J and J^T r of the linearised model at q = [dx, dy, theta, phi] (same meaning and
/// formulas as evaluatePatch; abs_a_sum is not filled, see linearAbsSum).
PatchEval evaluateLinearPatch(const LinearPatchModel& m, const LinearPatchData& d,
                              const Eigen::Vector4d& q);
/// sum_u |a(u; q)| of the linearised model (for the adaptive batch size), one pass.
double linearAbsSum(const LinearPatchModel& m, const Eigen::Vector4d& q);

/// Least-squares flow angle from the model at z = [1, 0, 0, 0] (= bootstrapFlowAngle at
/// q = [d0, theta0, .]). False if singular or dE is empty.
bool bootstrapFlowAngleLinear(const LinearPatchModel& m, const LinearPatchData& d, double* phi);

struct LinearSolverOptions {
  int max_iterations = 10;       ///< LM iterations on the model (cheap)
  double trust_radius_px = 1.0;  ///< re-linearise when |d - d0| exceeds this ...
  int max_relinearizations = 2;  ///< ... at most this many times per solve
};

/// LM on the linearised model from q0 (same acceptance and stopping rules as solvePatch).
/// May rebuild *m (re-linearisation) and then needs dE again (as for accumulateLinearData).
/// res.evaluations counts model rebuilds + 1 (the passes over the patch).
PatchSolveResult solvePatchLinear(const GradientImage& tmpl, LinearPatchModel* m,
                                  LinearPatchData* d, const float* dE,
                                  const Eigen::Vector4d& q0, const PatchSolverOptions& opt,
                                  const LinearSolverOptions& lopt);

}  // namespace gpeio::frontend

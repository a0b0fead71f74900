// EKLT generative-model cost for one feature patch, with analytic derivatives, and the small
// Levenberg-Marquardt solver that replaces the per-update Ceres problem of rpg_eklt.
//
// Model (Gehrig et al., IJCV 2019, eq. 7; rpg_eklt include/error.h):
//   measured brightness increment  dE(u): polarity of the last N_e events, voted bilinearly on
//                                   a P x P grid (P = 2 half + 1) centred on the feature;
//   predicted increment            dL(u) = -grad L(W(u; q)) . v
//   residual per grid pixel        r(u) = dE(u)/||dE|| + a(u)/||a||,  a(u) = grad L(W(u)) . v_hat
// so only the flow direction v_hat = (cos phi, sin phi) is estimated (contrast and speed drop
// out). The warp maps a patch offset u (pixels, relative to the current feature position c)
// into the template (birth) frame:
//   W(u; q) = c_ref + (dx, dy) + R(theta) u,     q = [dx, dy, theta, phi].
// With q the current estimate, the keypoint c_ref is seen at c - R(theta)^T (dx, dy).
// cost = 1/2 ||r||^2 in [0, 2], quality = 1 - cost/2 in [0, 1] (1 = perfect alignment).
//
// Template gradients are interpolated with a quadratic B-spline (9 taps, C1, a slight
// symmetric blur of variance 1/4 px^2); the Jacobian is the exact derivative of that
// interpolant (rpg_eklt uses bicubic). Bilinear interpolation makes the cost kinked at integer
// offsets, where every update starts (the feature is re-centred), and LM then sometimes
// refuses every step; the spline avoids that (tracking accuracy in the tests was the same).
// Warped points within 1.5 px of the template border contribute a(u) = 0.
//
// The fast path never forms r or J: with D = da/dq (N x 4), A = ||a||, E = ||dE||,
//   J = (1/A)(I - a_hat a_hat^T) D,  J^T J = (D^T D - (D^T a)(D^T a)^T / A^2) / A^2,
//   J^T r = (D^T dE / E - (D^T a / A)(a . dE)/(A E)) / A,  ||r||^2 = 2 + 2 (a . dE)/(A E),
// so one pass over the patch accumulates everything (about 60 flops per pixel).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "gpeio/core/image.h"
#include "gpeio/core/types.h"

namespace gpeio::frontend {

/// Log-intensity gradient of one intensity frame (the "template" of the features born on it).
/// g holds interleaved (gx, gy) per pixel, row-major; units: log intensity per pixel.
struct GradientImage {
  int width = 0;
  int height = 0;
  Timestamp t_ns = 0;
  std::vector<float> g;  ///< 2 * width * height values
  std::vector<float> L;  ///< log(I + log_eps), width * height (frame alignment, frame_align.h)
  float gx(int x, int y) const { return g[2 * (size_t(y) * width + x)]; }
  float gy(int x, int y) const { return g[2 * (size_t(y) * width + x) + 1]; }
  size_t bytes() const { return (g.size() + L.size()) * sizeof(float); }
};

/// Gradient of log(I + log_eps) with the 3x3 Sobel kernel divided by 8 (rpg_eklt), border
/// replicated; L keeps the log image itself. Throws std::invalid_argument on an empty image.
std::shared_ptr<const GradientImage> makeLogGradient(const ImageF& intensity, double log_eps,
                                                     Timestamp t_ns);

/// Sums of one evaluation of the cost at q (fast path).
struct PatchEval {
  bool valid = false;   ///< false if ||a|| or ||dE|| is (near) zero
  double cost = 2.0;    ///< 1/2 ||r||^2
  Eigen::Matrix4d JtJ = Eigen::Matrix4d::Zero();
  Eigen::Vector4d Jtr = Eigen::Vector4d::Zero();
  double abs_a_sum = 0;  ///< sum |a(u)| = || grad L . v_hat ||_1 (for the adaptive batch size)
  double a_sq_sum = 0;   ///< sum a(u)^2
};

/// One evaluation. dE: P*P values, row-major (row = y offset), P = 2*half+1, not normalised.
PatchEval evaluatePatch(const GradientImage& tmpl, const Eigen::Vector2d& c_ref, const float* dE,
                        int half, const Eigen::Vector4d& q);

/// Slow reference path (tests): explicit residual r (P*P) and Jacobian J (P*P x 4).
/// Returns false in the same cases evaluatePatch reports valid = false.
bool patchResidual(const GradientImage& tmpl, const Eigen::Vector2d& c_ref, const float* dE,
                   int half, const Eigen::Vector4d& q, Eigen::VectorXd* r,
                   Eigen::Matrix<double, Eigen::Dynamic, 4>* J);

struct PatchSolverOptions {
  int max_iterations = 3;      ///< evaluations after the first; warm-started, 3 was as accurate
                               ///< as 10 in bench-frontend and 2-3x cheaper (rpg_eklt: 10)
  double initial_lambda = 1e-4;  ///< LM damping on diag(J^T J)
  double step_tol_px = 5e-3;   ///< stop when the translation step (px) and angle steps (rad) are below
  double angle_tol = 1e-3;
  double cost_tol = 1e-4;      ///< ... or an accepted step lowers the cost by less than this (relative)
};

struct PatchSolveResult {
  bool valid = false;
  Eigen::Vector4d q = Eigen::Vector4d::Zero();
  double cost = 2.0;
  double abs_a_sum = 0;   ///< sum |a| at the solution
  double abs_a_sum2 = 0;  ///< sum a^2 at the solution
  int evaluations = 0;
};

/// Levenberg-Marquardt from q0 (accepts a step only if the cost decreases).
PatchSolveResult solvePatch(const GradientImage& tmpl, const Eigen::Vector2d& c_ref,
                            const float* dE, int half, const Eigen::Vector4d& q0,
                            const PatchSolverOptions& opt);

/// Same problem solved with Ceres (AutoDiff over the same B-spline model, DENSE_QR,
/// non-monotonic steps, 1 thread): the rpg_eklt way, kept as a speed/accuracy baseline.
PatchSolveResult solvePatchCeres(const GradientImage& tmpl, const Eigen::Vector2d& c_ref,
                                 const float* dE, int half, const Eigen::Vector4d& q0,
                                 const PatchSolverOptions& opt);

/// Events-based bootstrap (rpg_eklt `bootstrap=events`): least-squares flow
/// v = -(G^T G)^-1 G^T dE with G the template gradient at W(u; q). Returns the flow angle
/// atan2(vy, vx), or false if G^T G is singular or dE is empty.
bool bootstrapFlowAngle(const GradientImage& tmpl, const Eigen::Vector2d& c_ref, const float* dE,
                        int half, const Eigen::Vector4d& q, double* phi);

}  // namespace gpeio::frontend

// The Levenberg-Marquardt loop shared by the exact (patch_cost.cpp) and the linearised
// (patch_linear.cpp) patch solvers, so both follow one set of damping, acceptance and
// stopping rules (PatchSolverOptions).
#pragma once

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "gpeio/frontend/patch_cost.h"

namespace gpeio::frontend::detail {

/// What the solver does after a step was accepted (the hook's answer).
enum class AfterAccept {
  kStopIfConverged,  ///< the usual test: stop on a small step or a flat cost
  kContinue,         ///< go on without the test (the caller rebuilt its model at *q)
  kAbort,            ///< give up (the cost at *q became invalid)
};

/// Runs at most max_iterations damped steps from *q, whose evaluation is *cur (valid):
/// damping lambda diag(J^T J) (floor 1e-9), a step is accepted only if the cost does not
/// rise (lambda / 4, floor 1e-7), else rejected (lambda x 10, stop above 1e4); stops on a
/// non-finite step, or when the step is below opt's tolerances, or an accepted step lowers
/// the cost by less than opt.cost_tol (relative). evaluate(q) returns the PatchEval at q;
/// after_accept() is called with *q and *cur already moved to the accepted point and may
/// replace *cur. Returns false if after_accept aborted.
template <typename Evaluate, typename OnAccept>
bool runPatchLevenbergMarquardt(const PatchSolverOptions& opt, int max_iterations,
                                Eigen::Vector4d* q, PatchEval* cur, Evaluate&& evaluate,
                                OnAccept&& after_accept) {
  double lambda = opt.initial_lambda;
  for (int it = 0; it < max_iterations; ++it) {
    Eigen::Matrix4d A = cur->JtJ;
    for (int d = 0; d < 4; ++d) A(d, d) += lambda * std::max(cur->JtJ(d, d), 1e-9);
    const Eigen::Vector4d step = A.ldlt().solve(-cur->Jtr);
    if (!step.allFinite()) break;
    const Eigen::Vector4d qn = *q + step;
    const PatchEval next = evaluate(qn);
    const bool small = std::hypot(step[0], step[1]) < opt.step_tol_px &&
                       std::abs(step[2]) < opt.angle_tol && std::abs(step[3]) < opt.angle_tol;
    if (next.valid && next.cost <= cur->cost) {
      const bool flat = cur->cost - next.cost < opt.cost_tol * cur->cost;
      *q = qn;
      *cur = next;
      lambda = std::max(lambda * 0.25, 1e-7);
      const AfterAccept then = after_accept();
      if (then == AfterAccept::kAbort) return false;
      if (then == AfterAccept::kContinue) continue;
      if (small || flat) break;
    } else {
      lambda *= 10;
      if (small || lambda > 1e4) break;
    }
  }
  return true;
}

}  // namespace gpeio::frontend::detail

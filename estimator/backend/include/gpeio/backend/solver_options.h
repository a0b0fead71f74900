#pragma once
// The window solve's Ceres options (BackendConfig's solver section).

#include <ceres/ceres.h>

#include "gpeio/backend/backend_config.h"

namespace gpeio::backend {

/// Ends a solve once a successful step lowered the cost by less than an absolute amount
/// (BackendConfig::absolute_cost_tolerance; Ceres' cost is half the whitened chi-square).
/// Iteration 0, the initial evaluation, never ends it.
class AbsoluteCostTolerance : public ceres::IterationCallback {
 public:
  explicit AbsoluteCostTolerance(double tolerance) : tolerance_(tolerance) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override;

 private:
  double tolerance_;
};

/// Linear solver, iteration cap, tolerances and Levenberg-Marquardt's initial trust region of
/// the window solve. `absolute` (may be null: then absolute_cost_tolerance is not applied) is
/// registered as a callback when absolute_cost_tolerance > 0 and must outlive the solve. The
/// caller sets the parameter ordering.
ceres::Solver::Options windowSolverOptions(const BackendConfig& cfg, int max_iterations,
                                           AbsoluteCostTolerance* absolute);

}  // namespace gpeio::backend

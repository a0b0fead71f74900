#pragma once
// The window solve's Ceres options (BackendConfig's solver section).

#include <ceres/ceres.h>

#include "gpeio/backend/backend_config.h"

namespace gpeio::backend {

/// Linear solver, iteration cap, tolerance and Levenberg-Marquardt's initial trust region of
/// the window solve. The caller sets the parameter ordering.
ceres::Solver::Options windowSolverOptions(const BackendConfig& cfg);

}  // namespace gpeio::backend

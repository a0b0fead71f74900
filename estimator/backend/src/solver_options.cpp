#include "gpeio/backend/solver_options.h"

namespace gpeio::backend {

ceres::Solver::Options windowSolverOptions(const BackendConfig& cfg) {
  ceres::Solver::Options opt;
  opt.linear_solver_type = cfg.linear_solver;
  opt.dense_linear_algebra_library_type = cfg.dense_linear_algebra;
  if (cfg.linear_solver == ceres::ITERATIVE_SCHUR) opt.preconditioner_type = ceres::SCHUR_JACOBI;
  opt.max_num_iterations = cfg.max_iterations;
  opt.max_solver_time_in_seconds = cfg.max_solver_time_s;
  opt.num_threads = cfg.num_threads;
  opt.minimizer_progress_to_stdout = false;
  opt.logging_type = ceres::SILENT;
  opt.function_tolerance = cfg.function_tolerance;
  opt.initial_trust_region_radius = cfg.initial_trust_region_radius;
  return opt;
}

}  // namespace gpeio::backend

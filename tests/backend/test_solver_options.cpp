// The window solve's options (solver_options.h) on a problem shaped like the window's: strong
// relative constraints (vision, IMU) between the states, a weak absolute one along their common
// mode (the window's yaw and position), and a large cost no step can lower (the noise).
//   * Ceres' initial trust region (1e4) damps the common mode so much that the relative
//     function tolerance ends the solve with it barely moved: the failure this guards against;
//   * a large initial trust region (the default, 1e8) moves it most of the way in one step.
#include <cmath>

#include "gpeio/backend/solver_options.h"
#include <gtest/gtest.h>

namespace gpeio::backend {
namespace {

constexpr int kStates = 10;
constexpr double kStrong = 1e3;  // weight of the relative constraints
constexpr double kNoiseCost = 1e3;

/// r = [kStrong (x_{i+1} - x_i)]_i, x_0 - 1, x_{n-1} - 1, and a constant sqrt(2 kNoiseCost).
struct WindowLike {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int i = 0; i + 1 < kStates; ++i) r[i] = kStrong * (x[i + 1] - x[i]);
    r[kStates - 1] = x[0] - 1.0;
    r[kStates] = x[kStates - 1] - 1.0;
    r[kStates + 1] = T(std::sqrt(2 * kNoiseCost)) + 0.0 * x[0];
    return true;
  }
};

struct Solved {
  double max_error = 0;  ///< max |x_i - 1|: the optimum is x = 1
  int iterations = 0;
  bool usable = false;
};

Solved solveWindowLike(const BackendConfig& cfg) {
  double x[kStates] = {};
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<WindowLike, kStates + 2, kStates>(new WindowLike), nullptr, x);
  ceres::Solver::Options opt = windowSolverOptions(cfg);
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  Solved s;
  for (double xi : x) s.max_error = std::max(s.max_error, std::abs(xi - 1.0));
  s.iterations = static_cast<int>(summary.iterations.size()) - 1;
  s.usable = summary.IsSolutionUsable();
  return s;
}

BackendConfig smallProblemConfig() {
  BackendConfig cfg;
  cfg.linear_solver = ceres::DENSE_QR;  // one parameter block: nothing to eliminate
  return cfg;
}

TEST(SolverOptions, CeresDefaultTrustRegionStallsTheWeakDirection) {
  BackendConfig cfg = smallProblemConfig();
  cfg.initial_trust_region_radius = 1e4;
  const Solved s = solveWindowLike(cfg);
  ASSERT_TRUE(s.usable);
  EXPECT_GT(s.max_error, 0.9) << "the common mode moved: the guard below tests nothing";
}

TEST(SolverOptions, LargeInitialTrustRegionConvergesTheWeakDirection) {
  const BackendConfig cfg = smallProblemConfig();
  EXPECT_GE(cfg.initial_trust_region_radius, 1e8);  // the default
  const Solved s = solveWindowLike(cfg);
  ASSERT_TRUE(s.usable);
  // One step takes the common mode from 1 to ~0.08 (measured 0.083); the relative test then
  // ends the solve, as it may once a step would lower the cost by < 1e-4 of its 1e3.
  EXPECT_LT(s.max_error, 0.1);
  EXPECT_LE(s.iterations, 5);
}

}  // namespace
}  // namespace gpeio::backend

// EKLT patch cost: analytic Jacobian vs numeric differentiation, fast sums vs the explicit
// residual, and the LM / Ceres solvers recovering a known warp and flow direction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "gpeio/frontend/patch_cost.h"
#include "gpeio/frontend/synthetic_events.h"
#include "patch_test_util.h"
#include "test_support.h"

namespace gpeio::frontend {
namespace {

using test_util::kHalf;
using test_util::kP;
using test_util::textureFrame;

// dE that the generative model predicts exactly for warp q_true: dE(u) = -a(u; q_true).
std::vector<float> predictedIncrement(const GradientImage& g, const Eigen::Vector2d& c_ref,
                                      const Eigen::Vector4d& q_true) {
  std::vector<float> ones(kP * kP, 1.f);
  Eigen::VectorXd r;
  EXPECT_TRUE(patchResidual(g, c_ref, ones.data(), kHalf, q_true, &r, nullptr));
  // r = 1/||1|| + a/||a||  =>  a/||a|| = r - 1/kP
  std::vector<float> dE(kP * kP);
  for (int k = 0; k < kP * kP; ++k) dE[k] = float(-(r[k] - 1.0 / kP) * 7.0);
  return dE;
}

TEST(PatchCost, AnalyticJacobianMatchesNumeric) {
  const auto g = makeLogGradient(textureFrame(80, 70, 3), 1e-2, 0);
  const Eigen::Vector2d c_ref(40.2, 33.7);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<float> dE(kP * kP);
  for (auto& v : dE) v = float(U(rng));
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Vector4d q(0.37 * U(rng), 0.41 * U(rng), 0.2 * U(rng) + 0.013, 3.0 * U(rng));
    Eigen::VectorXd r;
    Eigen::Matrix<double, Eigen::Dynamic, 4> J;
    ASSERT_TRUE(patchResidual(*g, c_ref, dE.data(), kHalf, q, &r, &J));
    const Eigen::MatrixXd Jn = test::numericJacobian(
        [&](const Eigen::VectorXd& d) {
          Eigen::VectorXd rr;
          patchResidual(*g, c_ref, dE.data(), kHalf, q + Eigen::Vector4d(d), &rr, nullptr);
          return rr;
        },
        4, 1e-7);
    // The B-spline interpolant is C1, so every row must match.
    int bad = 0;
    for (int k = 0; k < J.rows(); ++k)
      if ((J.row(k) - Jn.row(k)).norm() > 1e-5 * (1.0 + Jn.row(k).norm())) ++bad;
    EXPECT_EQ(bad, 0) << "trial " << trial;
    EXPECT_LT((J - Jn).norm(), 1e-3 * Jn.norm()) << "trial " << trial;
    EXPECT_GT(Jn.norm(), 1e-3);
  }
}

TEST(PatchCost, FastSumsEqualExplicitResidual) {
  const auto g = makeLogGradient(textureFrame(80, 70, 4), 1e-2, 0);
  const Eigen::Vector2d c_ref(35.0, 30.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<float> dE(kP * kP);
  for (auto& v : dE) v = float(U(rng));
  const Eigen::Vector4d q(0.3, -0.2, 0.05, 0.7);
  Eigen::VectorXd r;
  Eigen::Matrix<double, Eigen::Dynamic, 4> J;
  ASSERT_TRUE(patchResidual(*g, c_ref, dE.data(), kHalf, q, &r, &J));
  const PatchEval e = evaluatePatch(*g, c_ref, dE.data(), kHalf, q);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.cost, 0.5 * r.squaredNorm(), 1e-9);
  EXPECT_LT((e.JtJ - J.transpose() * J).norm(), 1e-9 * (J.transpose() * J).norm());
  EXPECT_LT((e.Jtr - J.transpose() * r).norm(), 1e-9 * (1 + (J.transpose() * r).norm()));
  EXPECT_GE(e.cost, 0.0);
  EXPECT_LE(e.cost, 2.0);
}

TEST(PatchCost, SolversRecoverKnownWarpAndFlowAngle) {
  const auto g = makeLogGradient(textureFrame(90, 80, 6), 1e-2, 0);
  const Eigen::Vector2d c_ref(45.0, 40.0);
  const Eigen::Vector4d q_true(0.63, -0.48, 0.04, 2.1);
  const auto dE = predictedIncrement(*g, c_ref, q_true);
  const Eigen::Vector4d q0(0, 0, 0, 2.1 + 0.35);
  PatchSolverOptions opt;
  opt.max_iterations = 30;
  for (const bool ceres : {false, true}) {
    const PatchSolveResult res = ceres ? solvePatchCeres(*g, c_ref, dE.data(), kHalf, q0, opt)
                                       : solvePatch(*g, c_ref, dE.data(), kHalf, q0, opt);
    ASSERT_TRUE(res.valid) << "ceres=" << ceres;
    EXPECT_LT((res.q.head<2>() - q_true.head<2>()).norm(), 0.02) << "ceres=" << ceres;
    EXPECT_NEAR(res.q[2], q_true[2], 5e-3) << "ceres=" << ceres;
    EXPECT_NEAR(std::remainder(res.q[3] - q_true[3], 2 * M_PI), 0.0, 5e-3) << "ceres=" << ceres;
    EXPECT_GT(1.0 - res.cost / 2.0, 0.999) << "ceres=" << ceres;  // quality
    EXPECT_GT(res.abs_a_sum, 0.0);
  }
  // Far from the truth the quality is clearly lower (the loss criterion relies on this).
  const PatchEval off = evaluatePatch(*g, c_ref, dE.data(), kHalf, Eigen::Vector4d(0, 0, 0, 2.1 + 1.6));
  ASSERT_TRUE(off.valid);
  EXPECT_LT(1.0 - off.cost / 2.0, 0.8);
}

TEST(PatchCost, EventsBootstrapFindsFlowDirection) {
  const auto g = makeLogGradient(textureFrame(90, 80, 8), 1e-2, 0);
  const Eigen::Vector2d c_ref(45.0, 40.0);
  for (const double phi_true : {-2.5, -0.4, 0.9, 2.8}) {
    const auto dE = predictedIncrement(*g, c_ref, Eigen::Vector4d(0, 0, 0, phi_true));
    double phi = 0;
    ASSERT_TRUE(bootstrapFlowAngle(*g, c_ref, dE.data(), kHalf, Eigen::Vector4d::Zero(), &phi));
    EXPECT_NEAR(std::remainder(phi - phi_true, 2 * M_PI), 0.0, 1e-6);
  }
  std::vector<float> zero(kP * kP, 0.f);
  double phi = 0;
  EXPECT_FALSE(bootstrapFlowAngle(*g, c_ref, zero.data(), kHalf, Eigen::Vector4d::Zero(), &phi));
  EXPECT_FALSE(evaluatePatch(*g, c_ref, zero.data(), kHalf, Eigen::Vector4d::Zero()).valid);
}

TEST(PatchCost, LogGradientIsSobelOfLogImage) {
  ImageF img(10, 8, 0.5f);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) img.at(x, y) = float(std::exp(0.1 * x - 0.05 * y)) * 0.3f;
  const auto g = makeLogGradient(img, 0.0, 42);
  EXPECT_EQ(g->t_ns, 42);
  // log I = 0.1 x - 0.05 y + const: Sobel/8 gives the exact slope inside the image.
  EXPECT_NEAR(g->gx(4, 4), 0.1, 1e-5);
  EXPECT_NEAR(g->gy(4, 4), -0.05, 1e-5);
  EXPECT_THROW(makeLogGradient(ImageF(), 1e-2, 0), std::invalid_argument);
}

TEST(PatchCost, LogGradientEqualsAPlainClampedSobelAtEveryPixelBitForBit) {
  // makeLogGradient reads interior pixels without clamping; the reference clamps every read.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  for (const auto& [w, h] : {std::pair{23, 17}, std::pair{2, 5}, std::pair{3, 2}}) {
    ImageF img(w, h, 0.f);
    for (auto& v : img.data) v = U(rng);
    const auto g = makeLogGradient(img, 1e-2, 0);
    auto L = [&](int x, int y) {
      x = std::clamp(x, 0, w - 1);
      y = std::clamp(y, 0, h - 1);
      return g->L[size_t(y) * w + x];
    };
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float gx = (L(x + 1, y - 1) + 2 * L(x + 1, y) + L(x + 1, y + 1)) -
                         (L(x - 1, y - 1) + 2 * L(x - 1, y) + L(x - 1, y + 1));
        const float gy = (L(x - 1, y + 1) + 2 * L(x, y + 1) + L(x + 1, y + 1)) -
                         (L(x - 1, y - 1) + 2 * L(x, y - 1) + L(x + 1, y - 1));
        ASSERT_EQ(g->gx(x, y), gx / 8.f) << w << "x" << h << " at " << x << "," << y;
        ASSERT_EQ(g->gy(x, y), gy / 8.f) << w << "x" << h << " at " << x << "," << y;
      }
  }
}

}  // namespace
}  // namespace gpeio::frontend

// Linearised patch model (patch_linear.h): equals the exact cost at its linearisation point,
// J^T r is the gradient of its cost (numeric check), it approximates the exact cost near that
// point, and its solver recovers a known warp and flow direction (with re-linearisation); the
// threshold lag's walks and early stop against the plain one-pass computation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gpeio/frontend/patch_linear.h"
#include "gpeio/frontend/synthetic_events.h"
#include "patch_test_util.h"
#include "spline_sample.h"
#include "test_support.h"

namespace gpeio::frontend {
namespace {

using test_util::kHalf;
using test_util::kP;
using test_util::textureFrame;

std::vector<float> randomIncrement(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<float> dE(kP * kP);
  for (auto& v : dE) v = float(U(rng));
  return dE;
}

// thresholdLagAlongFlow as one pass: every sampled pixel walked with the full sampler, the
// numerator summed as it goes.
double plainThresholdLag(const GradientImage& t, const Eigen::Vector2d& c, int half, double theta,
                         double phi, double contrast, const PatchRect& valid) {
  const int P = 2 * half + 1, max_steps = half;
  const bool full = valid.x1 < 0;
  const double ct = std::cos(theta), st = std::sin(theta), vx = std::cos(phi), vy = std::sin(phi);
  double g[2], H[4], num = 0, den = 0;
  for (int j = 0; j < P; j += 3)
    for (int i = 0; i < P; i += 3) {
      if (!full && (i < valid.x0 || i > valid.x1 || j < valid.y0 || j > valid.y1)) continue;
      const double ux = i - half, uy = j - half;
      const double wx = c.x() + ct * ux - st * uy, wy = c.y() + st * ux + ct * uy;
      if (!detail::sampleGrad(t, wx, wy, g, H)) continue;
      const double av = vx * (H[0] * vx + H[1] * vy) + vy * (H[2] * vx + H[3] * vy);
      const double a = g[0] * vx + g[1] * vy;
      den += av * av;
      const double sgn = a > 0 ? 1.0 : -1.0;
      double D = 0, a_prev = a;
      bool dead = true;
      for (int k = 1; k <= max_steps; ++k) {
        if (!detail::sampleGrad(t, wx + k * vx, wy + k * vy, g, H)) {
          dead = false;
          break;
        }
        const double a_next = g[0] * vx + g[1] * vy;
        D += 0.5 * sgn * (a_prev + a_next);
        a_prev = a_next;
        if (D >= contrast) {
          dead = false;
          break;
        }
        if (D < 0) break;
      }
      if (dead) num += a * av;
    }
  return den > 1e-12 ? -num / den : 0.0;
}

TEST(PatchLinear, ThresholdLagEqualsThePlainPassBitForBitAndItsClampedValueWhenItStopsEarly) {
  const auto g = makeLogGradient(textureFrame(80, 70, 4), 1e-2, 0);
  PatchRect clipped;
  clipped.x0 = 3, clipped.y0 = 0, clipped.x1 = kP - 1, clipped.y1 = kP - 5;
  int within = 0, beyond = 0, stopped = 0;
  for (int n = 0; n < 40; ++n) {
    const Eigen::Vector2d c(20.0 + 1.37 * n, 14.0 + 0.91 * n);  // the last ones reach the border
    const double theta = -0.4 + 0.02 * n, phi = -3.0 + 0.15 * n;
    for (const double C : {0.1, 0.3, 0.6})
      for (const PatchRect& rect : {PatchRect(), clipped}) {
        const double plain = plainThresholdLag(*g, c, kHalf, theta, phi, C, rect);
        EXPECT_EQ(thresholdLagAlongFlow(*g, c, kHalf, Eigen::Vector2d::Zero(), theta, phi, C, rect),
                  plain);
        for (const double m : {0.05, 0.15, 0.3}) {
          const double fast =
              thresholdLagAlongFlow(*g, c, kHalf, Eigen::Vector2d::Zero(), theta, phi, C, rect, m);
          EXPECT_EQ(std::clamp(fast, -m, m), std::clamp(plain, -m, m)) << n << " C " << C << " m " << m;
          if (std::abs(plain) < m) {
            EXPECT_EQ(fast, plain);  // within the clamp: the same bits
          }
          within += std::abs(plain) < m;
          beyond += std::abs(plain) > m;
          stopped += fast != plain;
        }
      }
  }
  printf("lags within the clamp %d, beyond %d, stopped early %d\n", within, beyond, stopped);
  EXPECT_GT(within, 50);  // both sides of the clamp are exercised, and the early stop
  EXPECT_GT(beyond, 50);
  EXPECT_GT(stopped, 20);
}

TEST(PatchLinear, EqualsExactCostAtLinearisationPoint) {
  const auto g = makeLogGradient(textureFrame(80, 70, 4), 1e-2, 0);
  const Eigen::Vector2d c_ref(35.0, 30.0), d0(0.3, -0.2);
  const double theta0 = 0.05;
  const auto dE = randomIncrement(5);
  LinearPatchModel m;
  buildLinearPatchModel(*g, c_ref, kHalf, d0, theta0, &m);
  const LinearPatchData d = accumulateLinearData(m, dE.data());
  for (const double phi : {-2.0, 0.7, 2.9}) {
    const Eigen::Vector4d q(d0.x(), d0.y(), theta0, phi);
    const PatchEval ex = evaluatePatch(*g, c_ref, dE.data(), kHalf, q);
    const PatchEval li = evaluateLinearPatch(m, d, q);
    ASSERT_TRUE(ex.valid && li.valid);
    // float storage of B: agreement to ~1e-6 relative
    EXPECT_NEAR(li.cost, ex.cost, 1e-5);
    EXPECT_NEAR(li.a_sq_sum, ex.a_sq_sum, 1e-5 * ex.a_sq_sum);
    EXPECT_LT((li.JtJ - ex.JtJ).norm(), 1e-4 * ex.JtJ.norm());
    EXPECT_LT((li.Jtr - ex.Jtr).norm(), 1e-4 * (1e-3 + ex.Jtr.norm()));
    EXPECT_NEAR(linearAbsSum(m, q), ex.abs_a_sum, 1e-4 * ex.abs_a_sum);
  }
  // The vectorised float accumulation against plain double sums over every pixel.
  const LinearPatchData dd = accumulateLinearData(m, dE.data());
  Eigen::Matrix<double, 2, 4> Q_ref = Eigen::Matrix<double, 2, 4>::Zero();
  double See_ref = 0;
  for (int k = 0; k < kP * kP; ++k) {
    const double e = dE[k];
    See_ref += e * e;
    for (int c = 0; c < 4; ++c) {
      Q_ref(0, c) += e * m.b[c][size_t(k)];
      Q_ref(1, c) += e * m.b[4 + c][size_t(k)];
    }
  }
  EXPECT_LT((dd.Q - Q_ref).norm(), 1e-6 * (1 + Q_ref.norm()));
  EXPECT_NEAR(dd.See, See_ref, 1e-6 * See_ref);
  EXPECT_GT(dd.See, 1.0);  // the comparison is not vacuous
}

TEST(PatchLinear, ModelSumsAreExactlySymmetricAndEqualPlainSumsOverItsPlanes) {
  // buildLinearPatchModel accumulates S_ij by 4-lane rows; the reference: plain sums of the
  // plane products b_i b_j^T (float planes: agreement to ~1e-6 relative).
  const auto g = makeLogGradient(textureFrame(80, 70, 4), 1e-2, 0);
  LinearPatchModel m;
  PatchRect clipped;
  clipped.x0 = 2, clipped.y0 = 0, clipped.x1 = kP - 1, clipped.y1 = kP - 4;
  for (const PatchRect& rect : {PatchRect(), clipped}) {
    buildLinearPatchModel(*g, Eigen::Vector2d(35.0, 30.0), kHalf, Eigen::Vector2d(0.4, -0.3), 0.2,
                          &m, rect);
    Eigen::Matrix4d S00 = Eigen::Matrix4d::Zero(), S01 = S00, S11 = S00;
    for (int k = 0; k < kP * kP; ++k)
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
          S00(r, c) += double(m.b[r][size_t(k)]) * m.b[c][size_t(k)];
          S01(r, c) += double(m.b[r][size_t(k)]) * m.b[4 + c][size_t(k)];
          S11(r, c) += double(m.b[4 + r][size_t(k)]) * m.b[4 + c][size_t(k)];
        }
    EXPECT_EQ(m.S00, m.S00.transpose());
    EXPECT_EQ(m.S11, m.S11.transpose());
    EXPECT_LT((m.S00 - S00).norm(), 1e-6 * S00.norm());
    EXPECT_LT((m.S01 - S01).norm(), 1e-6 * S01.norm());
    EXPECT_LT((m.S11 - S11).norm(), 1e-6 * S11.norm());
    EXPECT_GT(S00(0, 0), 1.0);  // not vacuous
  }
}

TEST(PatchLinear, GradientMatchesNumericAndApproximatesExactCost) {
  const auto g = makeLogGradient(textureFrame(80, 70, 3), 1e-2, 0);
  const Eigen::Vector2d c_ref(40.2, 33.7);
  const auto dE = randomIncrement(11);
  LinearPatchModel m;
  buildLinearPatchModel(*g, c_ref, kHalf, Eigen::Vector2d::Zero(), 0.02, &m);
  const LinearPatchData d = accumulateLinearData(m, dE.data());
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Vector4d q(0.1 * U(rng), 0.1 * U(rng), 0.02 + 0.004 * U(rng), 3.0 * U(rng));
    const PatchEval li = evaluateLinearPatch(m, d, q);
    ASSERT_TRUE(li.valid);
    const Eigen::MatrixXd grad = test::numericJacobian(
        [&](const Eigen::VectorXd& dq) {
          Eigen::VectorXd c(1);
          c[0] = evaluateLinearPatch(m, d, q + Eigen::Vector4d(dq)).cost;
          return c;
        },
        4, 1e-6);
    EXPECT_LT((li.Jtr - grad.row(0).transpose()).norm(), 1e-5 * (1e-3 + grad.norm()))
        << "trial " << trial << " analytic " << li.Jtr.transpose() << " numeric " << grad;
    // First-order model: close to the exact cost within 0.1 px / 0.004 rad.
    const PatchEval ex = evaluatePatch(*g, c_ref, dE.data(), kHalf, q);
    EXPECT_NEAR(li.cost, ex.cost, 5e-3 * ex.cost) << "trial " << trial;
  }
}

TEST(PatchLinear, SolverRecoversKnownWarpAndFlowAngle) {
  const auto g = makeLogGradient(textureFrame(90, 80, 6), 1e-2, 0);
  const Eigen::Vector2d c_ref(45.0, 40.0);
  // dE that the generative model predicts exactly for q_true: dE = -a(u; q_true).
  const Eigen::Vector4d q_true(0.63, -0.48, 0.04, 2.1);
  std::vector<float> ones(kP * kP, 1.f);
  Eigen::VectorXd r;
  ASSERT_TRUE(patchResidual(*g, c_ref, ones.data(), kHalf, q_true, &r, nullptr));
  std::vector<float> dE(kP * kP);
  for (int k = 0; k < kP * kP; ++k) dE[k] = float(-(r[k] - 1.0 / kP) * 7.0);
  LinearPatchModel m;
  buildLinearPatchModel(*g, c_ref, kHalf, Eigen::Vector2d::Zero(), 0.0, &m);
  LinearPatchData d = accumulateLinearData(m, dE.data());
  double phi_boot = 0;
  ASSERT_TRUE(bootstrapFlowAngleLinear(m, d, &phi_boot));
  double phi_exact = 0;
  ASSERT_TRUE(bootstrapFlowAngle(*g, c_ref, dE.data(), kHalf, Eigen::Vector4d::Zero(), &phi_exact));
  EXPECT_NEAR(phi_boot, phi_exact, 1e-5);
  PatchSolverOptions opt;
  LinearSolverOptions lopt;
  lopt.max_iterations = 40;
  lopt.max_relinearizations = 4;
  lopt.trust_radius_px = 0.5;
  const Eigen::Vector4d q0(0, 0, 0, 2.1 + 0.35);
  const PatchSolveResult res =
      solvePatchLinear(*g, &m, &d, dE.data(), q0, opt, lopt);
  ASSERT_TRUE(res.valid);
  EXPECT_GE(res.evaluations, 2);  // 0.8 px away: at least one re-linearisation
  EXPECT_LT((res.q.head<2>() - q_true.head<2>()).norm(), 0.02);
  EXPECT_NEAR(res.q[2], q_true[2], 5e-3);
  EXPECT_NEAR(std::remainder(res.q[3] - q_true[3], 2 * M_PI), 0.0, 5e-3);
  EXPECT_GT(1.0 - res.cost / 2.0, 0.999);
  EXPECT_GT(res.abs_a_sum, 0.0);
  std::vector<float> zero(kP * kP, 0.f);
  const LinearPatchData dz = accumulateLinearData(m, zero.data());
  EXPECT_FALSE(evaluateLinearPatch(m, dz, q0).valid);
  EXPECT_FALSE(bootstrapFlowAngleLinear(m, dz, &phi_boot));
}

}  // namespace
}  // namespace gpeio::frontend

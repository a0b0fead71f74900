// First-estimate Jacobians (first_estimate.h, MarginalizationPrior::rebased):
//   * without a first estimate the wrapper is its inner cost, bit for bit;
//   * with one, the residual is the inner cost's at the current values and the Jacobian is the
//     numeric derivative at the first estimate, carried into the solver's tangent at x;
//   * a rebased prior has the same residual and Jacobian at its old point and passes Ceres'
//     gradient checker;
//   * on a pose graph whose estimate moved after a marginalization, the window's Gauss-Newton
//     matrix keeps the gauge (6 dof) null space with first-estimate Jacobians and gains
//     spurious information along it without them.
#include <ceres/gradient_checker.h>

#include <Eigen/Eigenvalues>

#include "gpeio/backend/first_estimate.h"
#include "gpeio/backend/marginalization.h"
#include "gpeio/core/manifolds.h"
#include "pose_factors.h"
#include "test_support.h"

namespace gpeio::backend {
namespace {

using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Pose = std::array<double, 7>;

Pose poseParams(const SE3d& T) {
  Pose p;
  se3ToParams(T, p.data());
  return p;
}

SE3d testPose(double a) {
  Vec6 xi;
  xi << 0.3 * a, -0.2, 0.1 * a, 0.2, -0.1 * a, 0.3;
  return SE3d::exp(xi);
}

ceres::CostFunction* relCost(const SE3d& Z, double sigma) {
  return new ceres::AutoDiffCostFunction<PoseRel, 6, 7, 7>(new PoseRel(Z, sigma));
}

/// Tangent Jacobians (right perturbation at the given values) of a cost, and its residual.
void tangentJacobians(const ceres::CostFunction& cost, const std::vector<double*>& x,
                      Eigen::VectorXd* r, std::vector<Eigen::MatrixXd>* J) {
  const int m = cost.num_residuals();
  r->resize(m);
  std::vector<RowMatX> Ja(x.size(), RowMatX(m, 7));
  std::vector<double*> jp;
  for (auto& j : Ja) jp.push_back(j.data());
  std::vector<const double*> xp(x.begin(), x.end());
  ASSERT_TRUE(cost.Evaluate(xp.data(), r->data(), jp.data()));
  J->clear();
  for (size_t i = 0; i < x.size(); ++i)
    J->push_back(Ja[i] * blockPlusJacobian({x[i], 7, BlockKind::SE3}, x[i]));
}

TEST(FirstEstimate, WithoutAFirstEstimateTheWrapperIsItsInnerCost) {
  const SE3d Z = testPose(0.5);
  Pose a = poseParams(testPose(1.0)), b = poseParams(testPose(2.0));
  const bool unset = false;
  std::unique_ptr<ceres::CostFunction> inner(relCost(Z, 0.1));
  FirstEstimateCost wrapped(std::unique_ptr<ceres::CostFunction>(relCost(Z, 0.1)),
                            {{a.data(), &unset, BlockKind::SE3, 7}, {}});
  const double* x[2] = {a.data(), b.data()};
  double r1[6], r2[6], ja1[42], jb1[42], ja2[42], jb2[42];
  double* j1[2] = {ja1, jb1};
  double* j2[2] = {ja2, jb2};
  ASSERT_TRUE(inner->Evaluate(x, r1, j1));
  ASSERT_TRUE(wrapped.Evaluate(x, r2, j2));
  for (int i = 0; i < 6; ++i) EXPECT_EQ(r1[i], r2[i]);
  for (int i = 0; i < 42; ++i) {
    EXPECT_EQ(ja1[i], ja2[i]);
    EXPECT_EQ(jb1[i], jb2[i]);
  }
  // A slot whose size differs from its block is refused.
  EXPECT_THROW(FirstEstimateCost(std::unique_ptr<ceres::CostFunction>(relCost(Z, 0.1)),
                                 {{a.data(), &unset, BlockKind::SE3, 6}, {}}),
               std::invalid_argument);
}

TEST(FirstEstimate, JacobianIsTakenAtTheFirstEstimateInItsChart) {
  const SE3d Z = testPose(0.5);
  const Pose a_fe = poseParams(testPose(1.0));
  Vec6 u;
  u << 0.05, -0.08, 0.03, 0.04, -0.06, 0.02;  // the estimate moved from its first value
  Pose a = poseParams(testPose(1.0) * SE3d::exp(u)), b = poseParams(testPose(2.0));
  const bool set = true;
  FirstEstimateCost wrapped(std::unique_ptr<ceres::CostFunction>(relCost(Z, 0.1)),
                            {{a_fe.data(), &set, BlockKind::SE3, 7}, {}});
  std::unique_ptr<ceres::CostFunction> inner(relCost(Z, 0.1));

  Eigen::VectorXd r, r_inner;
  std::vector<Eigen::MatrixXd> J, J_inner_cur, J_fe;
  tangentJacobians(wrapped, {a.data(), b.data()}, &r, &J);
  tangentJacobians(*inner, {a.data(), b.data()}, &r_inner, &J_inner_cur);
  EXPECT_LT((r - r_inner).norm(), 1e-12) << "the residual is the one at the current values";

  // Numeric d r(a_fe ⊞ v, b) / dv at v = 0, times du/d delta = Jr^-1(u) at a.
  const SE3d A_fe = se3FromParams(a_fe.data());
  Eigen::Matrix<double, 6, 6> Jnum;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vec6 d = Vec6::Zero();
    d[k] = h;
    Pose ap = poseParams(A_fe * SE3d::exp(d)), am = poseParams(A_fe * SE3d::exp(-d));
    double rp[6], rm[6];
    const double* xp[2] = {ap.data(), b.data()};
    const double* xm[2] = {am.data(), b.data()};
    ASSERT_TRUE(inner->Evaluate(xp, rp, nullptr));
    ASSERT_TRUE(inner->Evaluate(xm, rm, nullptr));
    for (int i = 0; i < 6; ++i) Jnum(i, k) = (rp[i] - rm[i]) / (2 * h);
  }
  const Eigen::MatrixXd expected = Jnum * SE3d::rightJacobianInverse(u);
  EXPECT_LT((J[0] - expected).norm(), 1e-6 * expected.norm());
  EXPECT_GT((J[0] - J_inner_cur[0]).norm(), 1e-3 * J_inner_cur[0].norm())
      << "the first estimate must make a difference here";
  // The other block's Jacobian is the inner one's at (a_fe, b).
  Eigen::VectorXd r_fe;
  tangentJacobians(*inner, {const_cast<double*>(a_fe.data()), b.data()}, &r_fe, &J_fe);
  EXPECT_LT((J[1] - J_fe[1]).norm(), 1e-12 * J_fe[1].norm());
}

/// A prior on poses 1 and 2 of a small graph, by marginalizing pose 0.
std::unique_ptr<MarginalizationPrior> priorOnPoses12(std::vector<Pose>& T,
                                                     std::vector<std::unique_ptr<ceres::CostFunction>>* own) {
  Marginalizer m;
  for (Pose& p : T) m.declareBlock({p.data(), 7, BlockKind::SE3});
  own->emplace_back(relCost(testPose(0.3), 0.05));
  m.addResidual(own->back().get(), nullptr, {T[0].data(), T[1].data()});
  own->emplace_back(relCost(testPose(0.7), 0.05));
  m.addResidual(own->back().get(), nullptr, {T[0].data(), T[2].data()});
  own->emplace_back(new ceres::AutoDiffCostFunction<PoseAbs, 6, 7>(new PoseAbs(testPose(0.1), 0.1)));
  m.addResidual(own->back().get(), nullptr, {T[0].data()});
  return m.marginalize({T[0].data()});
}

TEST(FirstEstimate, RebasedPriorAgreesAtItsPointAndPassesTheGradientCheck) {
  std::vector<Pose> T = {poseParams(testPose(0.0)), poseParams(testPose(1.0)),
                         poseParams(testPose(2.0))};
  std::vector<std::unique_ptr<ceres::CostFunction>> own;
  const auto prior = priorOnPoses12(T, &own);
  ASSERT_TRUE(prior);
  ASSERT_EQ(prior->blocks().size(), 2u);
  Vec6 u;
  u << -0.04, 0.07, 0.02, -0.05, 0.03, 0.06;
  const Pose fe1 = poseParams(testPose(1.0) * SE3d::exp(u));  // another linearisation point
  const auto reb = prior->rebased({fe1.data(), nullptr});
  EXPECT_EQ(reb->linearizationPoint(0), std::vector<double>(fe1.begin(), fe1.end()));
  EXPECT_EQ(reb->linearizationPoint(1), prior->linearizationPoint(1));

  Eigen::VectorXd r0, r1;
  std::vector<Eigen::MatrixXd> J0, J1;
  tangentJacobians(*prior, {T[1].data(), T[2].data()}, &r0, &J0);
  tangentJacobians(*reb, {T[1].data(), T[2].data()}, &r1, &J1);
  EXPECT_LT((r1 - r0).norm(), 1e-9 * (1 + r0.norm()));
  for (int i = 0; i < 2; ++i) EXPECT_LT((J1[i] - J0[i]).norm(), 1e-9 * J0[i].norm());
  // Its H and b are J^T J and J^T r at its own point (the linearize() fast path uses them).
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  reb->linearize(&H, &g);
  Eigen::MatrixXd Jfull(12, 12);
  Jfull << J1[0], J1[1];
  EXPECT_LT((H - Jfull.transpose() * Jfull).norm(), 1e-8 * H.norm());
  EXPECT_LT((g - Jfull.transpose() * r1).norm(), 1e-8 * (1 + g.norm()));

  SE3Manifold manifold;
  std::vector<const ceres::Manifold*> manifolds = {&manifold, &manifold};
  ceres::GradientChecker checker(reb.get(), &manifolds, ceres::NumericDiffOptions());
  ceres::GradientChecker::ProbeResults res;
  Vec6 d;
  d << 0.02, -0.01, 0.03, 0.01, 0.02, -0.02;
  // Both blocks away from their points (at a point itself the zero triangle of J stays exactly
  // zero and the numeric noise there fails the relative test).
  Pose p1 = poseParams(se3FromParams(T[1].data()) * SE3d::exp(d)),
       p2 = poseParams(se3FromParams(T[2].data()) * SE3d::exp(-d));
  const double* x[2] = {p1.data(), p2.data()};
  EXPECT_TRUE(checker.Probe(x, 1e-6, &res)) << res.error_log;
  EXPECT_THROW(prior->rebased({fe1.data()}), std::invalid_argument);
}

/// Smallest over largest eigenvalue of the Gauss-Newton matrix of `costs` at the current T.
double smallestEigenRatio(const std::vector<std::pair<const ceres::CostFunction*, std::vector<int>>>& costs,
                          std::vector<Pose>& T, int first_pose) {
  const int n = static_cast<int>(T.size()) - first_pose;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (const auto& [cost, idx] : costs) {
    std::vector<double*> x;
    for (int i : idx) x.push_back(T[i].data());
    Eigen::VectorXd r;
    std::vector<Eigen::MatrixXd> J;
    tangentJacobians(*cost, x, &r, &J);
    for (size_t a = 0; a < idx.size(); ++a)
      for (size_t b = 0; b < idx.size(); ++b)
        H.block<6, 6>(6 * (idx[a] - first_pose), 6 * (idx[b] - first_pose)) +=
            J[a].transpose() * J[b];
  }
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues();
  // The gauge is 6 dof: the 6th smallest eigenvalue is the smallest that may be non-zero.
  EXPECT_GT(ev[6], 1e-6 * ev.maxCoeff()) << "the graph must constrain all but the gauge";
  return ev[5] / ev.maxCoeff();
}

TEST(FirstEstimate, KeepsTheGaugeNullSpaceAfterTheEstimateMoves) {
  // Poses 0..3, relative-pose factors only (the gauge is a global SE(3) transformation).
  // Pose 0 is marginalized into a prior on poses 1 and 2; the solver then moves them (as the
  // window's next solves do); factors 1-2 and 2-3 are added. Linearised at the moved values,
  // their null space is no longer the prior's: the sum sees the gauge. With first estimates
  // of poses 1 and 2 (their values in the prior) it does not.
  std::vector<Pose> T = {poseParams(testPose(0.0)), poseParams(testPose(1.0)),
                         poseParams(testPose(2.0)), poseParams(testPose(3.0))};
  std::vector<std::unique_ptr<ceres::CostFunction>> own;
  Marginalizer m;
  for (Pose& p : T) m.declareBlock({p.data(), 7, BlockKind::SE3});
  for (int j : {1, 2}) {
    own.emplace_back(relCost(testPose(0.4 * j), 0.05));
    m.addResidual(own.back().get(), nullptr, {T[0].data(), T[j].data()});
  }
  const auto prior = m.marginalize({T[0].data()});
  ASSERT_TRUE(prior);
  const std::vector<Pose> fe = {T[0], T[1], T[2], T[3]};
  Vec6 d1, d2;
  d1 << 0.08, -0.05, 0.1, 0.06, -0.04, 0.05;
  d2 << -0.06, 0.09, -0.04, -0.05, 0.07, -0.03;
  T[1] = poseParams(se3FromParams(T[1].data()) * SE3d::exp(d1));
  T[2] = poseParams(se3FromParams(T[2].data()) * SE3d::exp(d2));

  const bool set = true;
  auto slot = [&](int i) { return FirstEstimateSlot{fe[i].data(), &set, BlockKind::SE3, 7}; };
  std::unique_ptr<ceres::CostFunction> f12(relCost(testPose(0.9), 0.05));
  std::unique_ptr<ceres::CostFunction> f23(relCost(testPose(1.1), 0.05));
  FirstEstimateCost f12_fe(std::unique_ptr<ceres::CostFunction>(relCost(testPose(0.9), 0.05)),
                           {slot(1), slot(2)});
  FirstEstimateCost f23_fe(std::unique_ptr<ceres::CostFunction>(relCost(testPose(1.1), 0.05)),
                           {slot(2), {}});
  const auto rebased = prior->rebased({fe[1].data(), fe[2].data()});

  const double without = smallestEigenRatio(
      {{prior.get(), {1, 2}}, {f12.get(), {1, 2}}, {f23.get(), {2, 3}}}, T, 1);
  const double with = smallestEigenRatio(
      {{rebased.get(), {1, 2}}, {&f12_fe, {1, 2}}, {&f23_fe, {2, 3}}}, T, 1);
  std::cout << "smallest gauge eigenvalue / largest: without FEJ " << without << ", with "
            << with << "\n";
  EXPECT_GT(without, 1e-5);
  EXPECT_LT(with, 1e-9);
}

}  // namespace
}  // namespace gpeio::backend

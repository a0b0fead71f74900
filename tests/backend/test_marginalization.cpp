// Marginalization: marginalizing at the batch optimum and re-solving the reduced problem from
// a perturbed start returns the batch solution (exact for linear problems, to solver tolerance
// for SE(3) pose graphs); the prior's Jacobians pass Ceres' gradient checker through the
// manifolds; the prior's information equals the inverse of the batch marginal covariance.
#include <ceres/gradient_checker.h>

#include "gpeio/backend/marginalization.h"
#include "gpeio/core/manifolds.h"
#include "pose_factors.h"
#include "test_support.h"

namespace gpeio::backend {
namespace {

// r = (x_j - x_i - d) / sigma
struct RelFactor {
  RelFactor(Vec3 d, double s) : d_(d), s_(s) {}
  template <typename T>
  bool operator()(const T* xi, const T* xj, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = (xj[k] - xi[k] - T(d_[k])) / T(s_);
    return true;
  }
  Vec3 d_;
  double s_;
};
struct AbsFactor {
  AbsFactor(Vec3 z, double s) : z_(z), s_(s) {}
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = (x[k] - T(z_[k])) / T(s_);
    return true;
  }
  Vec3 z_;
  double s_;
};
ceres::Solver::Options tightOptions() {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.function_tolerance = 1e-16;
  o.gradient_tolerance = 1e-16;
  o.parameter_tolerance = 1e-16;
  o.max_num_iterations = 100;
  return o;
}

TEST(Marginalization, LinearChainReproducesBatch) {
  std::vector<std::array<double, 3>> x(4);
  const std::vector<Vec3> d = {Vec3(1, 0, 0), Vec3(1, 0.2, 0), Vec3(0.9, -0.1, 0.3)};
  std::vector<ceres::CostFunction*> rel, abs;
  for (int i = 0; i < 3; ++i)
    rel.push_back(new ceres::AutoDiffCostFunction<RelFactor, 3, 3, 3>(new RelFactor(d[i], 0.1)));
  abs.push_back(new ceres::AutoDiffCostFunction<AbsFactor, 3, 3>(new AbsFactor(Vec3(0, 0, 0), 0.05)));
  abs.push_back(new ceres::AutoDiffCostFunction<AbsFactor, 3, 3>(new AbsFactor(Vec3(3.1, 0.0, 0.2), 0.2)));

  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem batch(po);
  for (int i = 0; i < 3; ++i) batch.AddResidualBlock(rel[i], nullptr, x[i].data(), x[i + 1].data());
  batch.AddResidualBlock(abs[0], nullptr, x[0].data());
  batch.AddResidualBlock(abs[1], nullptr, x[3].data());
  ceres::Solver::Summary sum;
  ceres::Solve(tightOptions(), &batch, &sum);
  const auto x_batch = x;

  // Marginalize x0 (its prior and the factor x0-x1) at the optimum.
  Marginalizer m;
  for (auto& xi : x) m.declareBlock({xi.data(), 3, BlockKind::Euclidean});
  m.addResidual(abs[0], nullptr, {x[0].data()});
  m.addResidual(rel[0], nullptr, {x[0].data(), x[1].data()});
  auto prior = m.marginalize({x[0].data()});
  ASSERT_TRUE(prior);
  ASSERT_EQ(prior->blocks().size(), 1u);

  for (int i = 1; i < 4; ++i)
    for (double& v : x[i]) v += 0.37;
  ceres::Problem reduced(po);
  reduced.AddResidualBlock(prior.get(), nullptr, prior->parameterBlocks());
  for (int i = 1; i < 3; ++i) reduced.AddResidualBlock(rel[i], nullptr, x[i].data(), x[i + 1].data());
  reduced.AddResidualBlock(abs[1], nullptr, x[3].data());
  ceres::Solve(tightOptions(), &reduced, &sum);
  for (int i = 1; i < 4; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(x[i][k], x_batch[i][k], 1e-9);

  // The prior information equals the inverse marginal covariance of x1 in the sub-problem.
  // Sub-problem {abs0, rel0}: cov(x1) = cov(x0) + cov(rel) = (0.05^2 + 0.1^2) I.
  const Eigen::MatrixXd H = prior->information();
  EXPECT_NEAR((H - Eigen::Matrix3d::Identity() / (0.05 * 0.05 + 0.1 * 0.1)).norm(), 0, 1e-6);
  for (auto* c : rel) delete c;
  for (auto* c : abs) delete c;
}

TEST(Marginalization, SE3PoseGraphReproducesBatchAndPassesGradientCheck) {
  SE3Manifold manifold;
  std::vector<std::array<double, 7>> T(4);
  Vec6 step;
  step << 0.5, 0.1, -0.05, 0.05, 0.2, -0.1;
  SE3d truth;
  for (int i = 0; i < 4; ++i) {
    se3ToParams(truth, T[i].data());
    truth = truth * SE3d::exp(step);
  }
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  Vec6 noise;
  noise << 0.01, -0.02, 0.015, 0.01, -0.005, 0.02;
  std::vector<ceres::CostFunction*> rel;
  for (int i = 0; i < 3; ++i)
    rel.push_back(new ceres::AutoDiffCostFunction<PoseRel, 6, 7, 7>(
        new PoseRel(SE3d::exp(step + (i + 1) * noise), 0.05)));
  auto* abs0 = new ceres::AutoDiffCostFunction<PoseAbs, 6, 7>(new PoseAbs(SE3d(), 0.01));
  auto* loop = new ceres::AutoDiffCostFunction<PoseRel, 6, 7, 7>(
      new PoseRel(SE3d::exp(step) * SE3d::exp(step) * SE3d::exp(step), 0.1));

  ceres::Problem batch(po);
  for (int i = 0; i < 3; ++i) batch.AddResidualBlock(rel[i], nullptr, T[i].data(), T[i + 1].data());
  batch.AddResidualBlock(abs0, nullptr, T[0].data());
  batch.AddResidualBlock(loop, nullptr, T[0].data(), T[3].data());
  for (auto& t : T) batch.SetManifold(t.data(), &manifold);
  ceres::Solver::Summary sum;
  ceres::Solve(tightOptions(), &batch, &sum);
  const auto T_batch = T;

  Marginalizer m;
  for (auto& t : T) m.declareBlock({t.data(), 7, BlockKind::SE3});
  m.addResidual(abs0, nullptr, {T[0].data()});
  m.addResidual(rel[0], nullptr, {T[0].data(), T[1].data()});
  m.addResidual(loop, nullptr, {T[0].data(), T[3].data()});
  auto prior = m.marginalize({T[0].data()});
  ASSERT_TRUE(prior);
  ASSERT_EQ(prior->blocks().size(), 2u);  // T1 and T3

  // Gradient check of the prior away from its linearisation point.
  Vec6 dp;
  dp << 0.03, -0.02, 0.01, 0.02, 0.01, -0.03;
  std::array<double, 7> T1p, T3p;
  se3ToParams(se3FromParams(T[1].data()) * SE3d::exp(dp), T1p.data());
  se3ToParams(se3FromParams(T[3].data()) * SE3d::exp(-dp), T3p.data());
  std::vector<const ceres::Manifold*> mans = {&manifold, &manifold};
  ceres::NumericDiffOptions ndo;
  ceres::GradientChecker checker(prior.get(), &mans, ndo);
  ceres::GradientChecker::ProbeResults res;
  const double* pp[2] = {T1p.data(), T3p.data()};
  EXPECT_TRUE(checker.Probe(pp, 1e-6, &res)) << res.error_log;

  // Re-solve from a perturbed start: returns the batch optimum.
  for (int i = 1; i < 4; ++i) {
    std::array<double, 7> tmp;
    se3ToParams(se3FromParams(T[i].data()) * SE3d::exp(dp * i), tmp.data());
    T[i] = tmp;
  }
  ceres::Problem reduced(po);
  reduced.AddResidualBlock(prior.get(), nullptr, prior->parameterBlocks());
  for (int i = 1; i < 3; ++i) reduced.AddResidualBlock(rel[i], nullptr, T[i].data(), T[i + 1].data());
  for (int i = 1; i < 4; ++i) reduced.SetManifold(T[i].data(), &manifold);
  ceres::Solve(tightOptions(), &reduced, &sum);
  for (int i = 1; i < 4; ++i) {
    const Vec6 e = (se3FromParams(T_batch[i].data()).inverse() * se3FromParams(T[i].data())).log();
    EXPECT_LT(e.norm(), 1e-7) << "pose " << i;
  }

  // The prior split into row factors (as the estimator adds it): one factor per block's rows;
  // the Cholesky factor is upper triangular, so the second touches T3 only. Their stacked
  // residuals equal the prior's, each passes the gradient check, and re-solving with them
  // returns the batch optimum too.
  const std::vector<FactorRows> rows = prior->rowFactors(6);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].blocks.size(), 2u);
  ASSERT_EQ(rows[1].blocks.size(), 1u);
  EXPECT_EQ(rows[1].blocks[0], T[3].data());
  double r_all[12], r_part[12];
  ASSERT_TRUE(prior->Evaluate(pp, r_all, nullptr));
  ASSERT_TRUE(rows[0].cost->Evaluate(pp, r_part, nullptr));
  const double* pp3[1] = {T3p.data()};
  ASSERT_TRUE(rows[1].cost->Evaluate(pp3, r_part + 6, nullptr));
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(r_all[i], r_part[i], 1e-12) << i;
  ceres::GradientChecker check_rows0(rows[0].cost, &mans, ndo);
  EXPECT_TRUE(check_rows0.Probe(pp, 1e-6, &res)) << res.error_log;
  std::vector<const ceres::Manifold*> mans1 = {&manifold};
  ceres::GradientChecker check_rows1(rows[1].cost, &mans1, ndo);
  EXPECT_TRUE(check_rows1.Probe(pp3, 1e-6, &res)) << res.error_log;
  for (int i = 1; i < 4; ++i) {
    std::array<double, 7> tmp;
    se3ToParams(se3FromParams(T_batch[i].data()) * SE3d::exp(-dp * i), tmp.data());
    T[i] = tmp;
  }
  ceres::Problem split(po);
  for (const FactorRows& f : rows) split.AddResidualBlock(f.cost, nullptr, f.blocks);
  for (int i = 1; i < 3; ++i) split.AddResidualBlock(rel[i], nullptr, T[i].data(), T[i + 1].data());
  for (int i = 1; i < 4; ++i) split.SetManifold(T[i].data(), &manifold);
  ceres::Solve(tightOptions(), &split, &sum);
  for (int i = 1; i < 4; ++i) {
    const Vec6 e = (se3FromParams(T_batch[i].data()).inverse() * se3FromParams(T[i].data())).log();
    EXPECT_LT(e.norm(), 1e-7) << "pose " << i << " (row factors)";
  }
  for (const FactorRows& f : rows) delete f.cost;
  for (auto* c : rel) delete c;
  delete abs0;
  delete loop;
}

// A window-like problem: three SE3 "knots" with relative factors, a prior from an earlier
// marginalization, and point landmarks seen from several knots (point-to-pose offsets).
struct PointObs {
  PointObs(Vec3 z) : z_(z) {}
  template <typename T>
  bool operator()(const T* pose, const T* l, T* r) const {
    const SE3<T> Tp = se3FromParams(pose);
    const Vec3T<T> p = Tp.inverse() * Vec3T<T>(l[0], l[1], l[2]);
    for (int i = 0; i < 3; ++i) r[i] = (p[i] - T(z_[i])) / T(0.02);
    return true;
  }
  Vec3 z_;
};

TEST(Marginalization, PointBlocksFirstAndPriorFastPathMatchDenseElimination) {
  std::vector<std::array<double, 7>> T(3);
  Vec6 step;
  step << 0.3, -0.1, 0.05, 0.02, 0.1, -0.05;
  SE3d pose;
  for (int i = 0; i < 3; ++i) {
    se3ToParams(pose, T[i].data());
    pose = pose * SE3d::exp(step);
  }
  std::vector<std::array<double, 3>> L = {{1, 0.5, 3}, {-0.5, 0.2, 2.5}, {0.3, -0.4, 4}};
  std::vector<ceres::CostFunction*> owned;
  Marginalizer m;
  for (auto& t : T) m.declareBlock({t.data(), 7, BlockKind::SE3});
  for (auto& l : L) m.declareBlock({l.data(), 3, BlockKind::Euclidean});
  auto* abs0 = new ceres::AutoDiffCostFunction<PoseAbs, 6, 7>(new PoseAbs(SE3d(), 0.01));
  owned.push_back(abs0);
  m.addResidual(abs0, nullptr, {T[0].data()});
  // As in the estimator, only the factors touching the removed blocks (T0 and landmark 0).
  auto* rel01 = new ceres::AutoDiffCostFunction<PoseRel, 6, 7, 7>(
      new PoseRel(SE3d::exp(step * 1.01), 0.05));
  owned.push_back(rel01);
  m.addResidual(rel01, nullptr, {T[0].data(), T[1].data()});
  for (int j = 0; j < 1; ++j)
    for (int i = 0; i < 3; ++i) {
      const Vec3 z = se3FromParams(T[i].data()).inverse() * Vec3(L[j][0], L[j][1], L[j][2]) +
                     Vec3(0.01 * i, -0.005 * j, 0.002);
      auto* f = new ceres::AutoDiffCostFunction<PointObs, 3, 7, 3>(new PointObs(z));
      owned.push_back(f);
      m.addResidual(f, nullptr, {T[i].data(), L[j].data()});
    }
  // A first marginalization (T0 and landmark 0) gives a prior; perturb the state so the
  // prior is evaluated away from its linearisation point in the second one.
  std::set<double*> rm1 = {T[0].data(), L[0].data()};
  auto dense1 = m.marginalize(rm1);
  auto fast1 = m.marginalize(rm1, {L[0].data()});
  ASSERT_TRUE(dense1 && fast1);
  ASSERT_EQ(fast1->blocks().size(), 2u);  // T1, T2
  EXPECT_LT((dense1->information() - fast1->information()).norm(),
            1e-8 * dense1->information().norm());

  Vec6 d;
  d << 0.01, -0.02, 0.005, 0.01, 0.003, -0.004;
  for (int i = 1; i < 3; ++i) {
    std::array<double, 7> tmp;
    se3ToParams(se3FromParams(T[i].data()) * SE3d::exp(d * i), tmp.data());
    T[i] = tmp;
  }
  Marginalizer m2;
  for (int i = 1; i < 3; ++i) m2.declareBlock({T[i].data(), 7, BlockKind::SE3});
  for (int j = 1; j < 3; ++j) m2.declareBlock({L[j].data(), 3, BlockKind::Euclidean});
  for (const BlockSpec& b : fast1->blocks()) m2.declareBlock(b);
  m2.addResidual(fast1.get(), nullptr, fast1->parameterBlocks());
  for (int j = 1; j < 3; ++j)
    for (int i = 1; i < 3; ++i) {
      auto* f = new ceres::AutoDiffCostFunction<PointObs, 3, 7, 3>(
          new PointObs(se3FromParams(T[i].data()).inverse() * Vec3(L[j][0], L[j][1], L[j][2])));
      owned.push_back(f);
      m2.addResidual(f, nullptr, {T[i].data(), L[j].data()});
    }
  // Reference: the same system through the generic dense path, with the prior wrapped so
  // the fast path does not recognise it.
  struct Wrapped final : ceres::CostFunction {
    explicit Wrapped(const ceres::CostFunction* c) : c_(c) {
      set_num_residuals(c->num_residuals());
      *mutable_parameter_block_sizes() = c->parameter_block_sizes();
    }
    bool Evaluate(double const* const* p, double* r, double** J) const override {
      return c_->Evaluate(p, r, J);
    }
    const ceres::CostFunction* c_;
  } wrapped(fast1.get());
  Marginalizer m3;
  for (int i = 1; i < 3; ++i) m3.declareBlock({T[i].data(), 7, BlockKind::SE3});
  for (int j = 1; j < 3; ++j) m3.declareBlock({L[j].data(), 3, BlockKind::Euclidean});
  for (const BlockSpec& b : fast1->blocks()) m3.declareBlock(b);
  m3.addResidual(&wrapped, nullptr, fast1->parameterBlocks());
  for (int j = 1; j < 3; ++j)
    for (int i = 1; i < 3; ++i)
      m3.addResidual(owned[owned.size() - 4 + (j - 1) * 2 + (i - 1)], nullptr,
                     {T[i].data(), L[j].data()});
  std::set<double*> rm2 = {T[1].data(), L[1].data(), L[2].data()};
  auto fast2 = m2.marginalize(rm2, {L[1].data(), L[2].data()});
  auto dense2 = m3.marginalize(rm2);
  ASSERT_TRUE(fast2 && dense2);
  ASSERT_EQ(fast2->blocks().size(), 1u);  // T2 only
  EXPECT_LT((fast2->information() - dense2->information()).norm(),
            1e-8 * dense2->information().norm());
  // Same cost at the kept block (the priors agree in information and in r0).
  double r_fast[6], r_dense[6];
  const double* pp[1] = {T[2].data()};
  ASSERT_TRUE(fast2->Evaluate(pp, r_fast, nullptr));
  ASSERT_TRUE(dense2->Evaluate(pp, r_dense, nullptr));
  const Eigen::Map<Vec6> rf(r_fast), rd(r_dense);
  EXPECT_NEAR(rf.squaredNorm(), rd.squaredNorm(), 1e-6 * (1.0 + rd.squaredNorm()));
  for (auto* c : owned) delete c;
}

TEST(Marginalization, LapackAndEigenFactorisationsGiveTheSamePrior) {
  // A 30-pose SE(3) chain with loop-like long factors, the first 10 poses removed: both dense
  // factorisations (of H_mm and of the Schur complement) run at sizes where LAPACK's blocked
  // code paths are used.
  const int n = 30;
  std::vector<std::array<double, 7>> T(n);
  Vec6 step;
  step << 0.2, -0.05, 0.03, 0.02, 0.05, -0.03;
  SE3d pose;
  for (int i = 0; i < n; ++i) {
    se3ToParams(pose, T[i].data());
    pose = pose * SE3d::exp(step);
  }
  std::vector<ceres::CostFunction*> owned;
  Marginalizer m_eigen(DenseFactorization::Eigen), m_lapack(DenseFactorization::Lapack);
  auto add = [&](ceres::CostFunction* f, std::vector<double*> blocks) {
    owned.push_back(f);
    m_eigen.addResidual(f, nullptr, blocks);
    m_lapack.addResidual(f, nullptr, blocks);
  };
  for (auto& t : T) {
    m_eigen.declareBlock({t.data(), 7, BlockKind::SE3});
    m_lapack.declareBlock({t.data(), 7, BlockKind::SE3});
  }
  add(new ceres::AutoDiffCostFunction<PoseAbs, 6, 7>(new PoseAbs(SE3d(), 0.01)), {T[0].data()});
  for (int i = 0; i + 1 < n; ++i)
    for (int j = i + 1; j < std::min(n, i + 12); j += 1 + (i % 3)) {
      const SE3d Z = se3FromParams(T[i].data()).inverse() * se3FromParams(T[j].data()) *
                     SE3d::exp(Vec6::Constant(1e-3 * (i - j)));
      add(new ceres::AutoDiffCostFunction<PoseRel, 6, 7, 7>(new PoseRel(Z, 0.05 + 0.01 * j)),
          {T[i].data(), T[j].data()});
    }
  std::set<double*> rm;
  for (int i = 0; i < 10; ++i) rm.insert(T[i].data());
  const auto pe = m_eigen.marginalize(rm), pl = m_lapack.marginalize(rm);
  ASSERT_TRUE(pe && pl);
  ASSERT_EQ(pe->blocks().size(), pl->blocks().size());
  EXPECT_GT(pe->information().rows(), 60);
  EXPECT_LT((pe->information() - pl->information()).norm(), 1e-10 * pe->information().norm());
  // Same residual (hence cost and gradient) away from the linearisation point.
  for (int i = 10; i < n; ++i) {
    std::array<double, 7> tmp;
    se3ToParams(se3FromParams(T[i].data()) * SE3d::exp(step * 0.01 * (i % 4)), tmp.data());
    T[i] = tmp;
  }
  const auto blocks = pe->parameterBlocks();
  std::vector<const double*> params(blocks.begin(), blocks.end());
  Eigen::VectorXd re(pe->num_residuals()), rl(pl->num_residuals());
  ASSERT_TRUE(pe->Evaluate(params.data(), re.data(), nullptr));
  ASSERT_TRUE(pl->Evaluate(params.data(), rl.data(), nullptr));
  EXPECT_GT(re.norm(), 0.1);
  EXPECT_LT((re - rl).norm(), 1e-9 * re.norm());
  // Both square-root factors are upper triangular, so the row split touches blocks i..n only.
  const auto fe = pe->rowFactors(6), fl = pl->rowFactors(6);
  ASSERT_EQ(fe.size(), fl.size());
  for (size_t k = 0; k < fe.size(); ++k) {
    EXPECT_EQ(fe[k].blocks, fl[k].blocks);
    // Row block k of the upper-triangular factor touches blocks k..n-1 only.
    EXPECT_EQ(fl[k].blocks.front(), pl->blocks()[k].ptr);
    EXPECT_LE(fl[k].blocks.size(), fl.size() - k);
  }
  for (const auto& f : fe) delete f.cost;
  for (const auto& f : fl) delete f.cost;
  for (auto* c : owned) delete c;
}

TEST(Marginalization, RejectsUndeclaredBlocks) {
  Marginalizer m;
  double x[3] = {0, 0, 0};
  auto* f = new ceres::AutoDiffCostFunction<AbsFactor, 3, 3>(new AbsFactor(Vec3::Zero(), 1));
  EXPECT_THROW(m.addResidual(f, nullptr, {x}), std::logic_error);
  delete f;
}

}  // namespace
}  // namespace gpeio::backend

// Marginalization by Schur complement into a linear prior factor.
//
// A Marginalizer collects the residual blocks that touch the states to be removed, linearises
// them at the current estimate (in the tangent spaces of the project's right-perturbation
// manifolds), eliminates the removed blocks by a Schur complement and returns a
// MarginalizationPrior on the kept blocks:
//
//     r(x) = J* · (x ⊟ x0) + r0,     J*^T J* = H*,  J*^T r0 = b*,
//
// where H* = H_kk − H_km H_mm^-1 H_mk and b* = b_k − H_km H_mm^-1 b_m are the Schur complements
// of the Gauss-Newton system (b = J^T r, the gradient). The Jacobian J* is fixed at the
// marginalization point x0 (first-estimate linearisation of the prior); the residual's
// dependence on x uses the exact right Jacobian of x0^-1 x, so the factor passes numeric
// Jacobian checks anywhere. Robust losses are applied as Ceres does to first order
// (residual and Jacobian scaled by sqrt(rho'(s))).
#pragma once

#include <ceres/ceres.h>

#include <map>
#include <memory>
#include <set>
#include <vector>

namespace gpeio::backend {

/// Kinds of parameter blocks the marginalizer understands (their tangent/minus maps).
enum class BlockKind { Euclidean, SE3, SO3 };

struct BlockSpec {
  double* ptr = nullptr;
  int ambient_size = 0;
  BlockKind kind = BlockKind::Euclidean;
  int tangentSize() const {
    return kind == BlockKind::SE3 ? 6 : (kind == BlockKind::SO3 ? 3 : ambient_size);
  }
};

class MarginalizationPrior;

/// Some rows of a MarginalizationPrior, on the blocks those rows touch (see rowFactors()).
class MarginalizationPriorRows final : public ceres::CostFunction {
 public:
  MarginalizationPriorRows(const MarginalizationPrior* prior, int row0, int rows,
                           std::vector<int> block_indices);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const MarginalizationPrior* prior_;
  int row0_, rows_;
  std::vector<int> blocks_;  // indices into prior_->blocks()
};

struct FactorRows {
  MarginalizationPriorRows* cost = nullptr;  ///< owned by whoever adds it to a problem
  std::vector<double*> blocks;
};

/// The prior left by marginalization: a linear residual on the kept blocks.
class MarginalizationPrior final : public ceres::CostFunction {
 public:
  MarginalizationPrior(std::vector<BlockSpec> blocks, std::vector<std::vector<double>> x0,
                       Eigen::MatrixXd J, Eigen::VectorXd r0);
  /// Same, with H = J^T J and b = J^T r0 already known (saves an O(n^3) product).
  MarginalizationPrior(std::vector<BlockSpec> blocks, std::vector<std::vector<double>> x0,
                       Eigen::MatrixXd J, Eigen::VectorXd r0, Eigen::MatrixXd H,
                       Eigen::VectorXd b);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  const std::vector<BlockSpec>& blocks() const { return blocks_; }
  std::vector<double*> parameterBlocks() const;
  /// The same residual split into one factor per kept block's rows (J* is upper triangular
  /// when it comes from a Cholesky factor, so row block i touches blocks i..n only). Added to
  /// a Ceres problem instead of the whole prior, the split costs about a third of the
  /// Schur-complement work of one dense 585-row block. The factors point into this prior,
  /// which must outlive them; ownership passes to the caller (a Ceres problem).
  std::vector<FactorRows> rowFactors(int min_rows) const;
  /// Information (H*) of the prior, in the tangent spaces at x0.
  const Eigen::MatrixXd& information() const { return H_; }
  /// Gauss-Newton contribution at the current values of its blocks, in their tangent spaces:
  /// H = D^T H* D, g = D^T (H* dx + b*), with dx = x ⊟ x0 and D = d(x ⊟ x0)/d(delta)
  /// block-diagonal. O(n^2) instead of the O(n^3) of forming (J* D)^T (J* D).
  void linearize(Eigen::MatrixXd* H, Eigen::VectorXd* g) const;

 private:
  friend class MarginalizationPriorRows;
  std::vector<BlockSpec> blocks_;
  std::vector<std::vector<double>> x0_;
  std::vector<int> offsets_;
  Eigen::MatrixXd J_;
  Eigen::VectorXd r0_;
  Eigen::MatrixXd H_;  // J^T J
  Eigen::VectorXd b_;  // J^T r0
};

/// How the Marginalizer factorises its large dense systems: Eigen's LLT, or the system's
/// LAPACK (dpotrf/dpotrs; faster where it is an optimised BLAS such as OpenBLAS). Both give
/// the same result up to rounding.
enum class DenseFactorization { Eigen, Lapack };

class Marginalizer {
 public:
  explicit Marginalizer(DenseFactorization dense = DenseFactorization::Eigen) : dense_(dense) {}
  /// Declares a parameter block (needed for every block of every added residual).
  void declareBlock(const BlockSpec& spec);
  /// Adds a residual block (the cost function and loss are not owned and must outlive
  /// marginalize()).
  void addResidual(const ceres::CostFunction* cost, const ceres::LossFunction* loss,
                   const std::vector<double*>& blocks);
  /// Eliminates `remove` and returns the prior on all other blocks of the added residuals.
  /// Returns nullptr when no block is kept. Uses Cholesky factorisations; for a singular
  /// system it falls back to an eigen-decomposition dropping eigenvalues below eps * max.
  std::unique_ptr<MarginalizationPrior> marginalize(const std::set<double*>& remove,
                                                    double eps = 1e-10) const;
  /// Same, but the blocks in `point_blocks` (each a subset of `remove`, e.g. landmarks: every
  /// residual touches at most one of them) are eliminated one by one first, exploiting the
  /// block-diagonal structure of their Hessian; the remaining removed blocks are eliminated
  /// densely. Same result as marginalize() up to rounding, much cheaper with many points.
  std::unique_ptr<MarginalizationPrior> marginalize(const std::set<double*>& remove,
                                                    const std::set<double*>& point_blocks,
                                                    double eps = 1e-10) const;

 private:
  struct Residual {
    const ceres::CostFunction* cost;
    const ceres::LossFunction* loss;
    std::vector<double*> blocks;
  };
  DenseFactorization dense_;
  std::map<double*, BlockSpec> specs_;
  std::vector<Residual> residuals_;
};

/// Tangent difference x ⊟ x0 and its Jacobian d(x ⊟ x0)/d(delta) for x ⊞ delta, delta = 0.
void blockMinus(const BlockSpec& spec, const double* x, const double* x0, double* out,
                Eigen::MatrixXd* J_tangent);
/// d(x ⊞ delta)/d(delta) at 0 (ambient x tangent), row-major into a MatrixXd.
Eigen::MatrixXd blockPlusJacobian(const BlockSpec& spec, const double* x);
/// d(x ⊟ y)/dx-ambient pseudo-inverse used to express tangent Jacobians in ambient form.
Eigen::MatrixXd blockMinusJacobian(const BlockSpec& spec, const double* x);

}  // namespace gpeio::backend

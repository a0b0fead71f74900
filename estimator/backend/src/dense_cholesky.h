// Dense Cholesky factorisation of the back-end's large symmetric systems (the marginalization
// and covariance Schur complements, 600-800 rows), by Eigen or by the system's LAPACK.
//
// Eigen is compiled for the baseline x86-64 target here (no -march), so its blocked LLT runs
// on SSE2; Debian's OpenBLAS (libopenblas0-serial, installed by tools/setup.sh) dispatches
// at run time to the CPU's AVX2/AVX-512 kernels. Measured by `gpeio bench-backend --variant
// dense_linear_algebra=lapack`.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "gpeio/backend/marginalization.h"

namespace gpeio::backend::detail {

/// A = L L^T for a symmetric A (only its lower triangle is read), by Eigen's LLT or LAPACK's
/// dpotrf/dpotrs, as `how` says.
class DenseCholesky {
 public:
  DenseCholesky(const Eigen::MatrixXd& A, DenseFactorization how);
  /// False when A is not numerically positive definite (then nothing else may be called).
  bool ok() const { return ok_; }
  /// B <- A^-1 B.
  void solveInPlace(Eigen::MatrixXd* B) const;
  /// A^-1 b.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  /// L^-1 b.
  Eigen::VectorXd solveL(const Eigen::VectorXd& b) const;
  /// L^T (upper triangular, zero below the diagonal).
  Eigen::MatrixXd matrixU() const;

 private:
  void lapackSolve(double* B, int rows, int nrhs, int ldb) const;  // dpotrs, in place

  DenseFactorization how_;
  bool ok_ = false;
  Eigen::LLT<Eigen::MatrixXd> llt_;  // Eigen
  Eigen::MatrixXd L_;                // LAPACK: L, strict upper triangle zero
};

}  // namespace gpeio::backend::detail

#include "dense_cholesky.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

// LAPACK's Fortran interface; the trailing arguments are the hidden lengths of the character
// arguments (gfortran's convention; C implementations such as OpenBLAS ignore them).
extern "C" {
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info,
             std::size_t uplo_len);
void dpotrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             double* b, const int* ldb, int* info, std::size_t uplo_len);
}

namespace gpeio::backend::detail {

DenseCholesky::DenseCholesky(const Eigen::MatrixXd& A, DenseFactorization how) : how_(how) {
  if (A.rows() != A.cols()) throw std::logic_error("DenseCholesky: not square");
  if (how_ == DenseFactorization::Eigen) {
    llt_.compute(A);
    ok_ = llt_.info() == Eigen::Success;
    return;
  }
  L_ = A;
  const int n = static_cast<int>(L_.rows());
  const int lda = std::max(1, static_cast<int>(L_.outerStride()));
  int info = 0;
  if (n > 0) dpotrf_("L", &n, L_.data(), &lda, &info, 1);
  ok_ = info == 0;
  if (ok_) L_.triangularView<Eigen::StrictlyUpper>().setZero();
}

void DenseCholesky::lapackSolve(double* B, int rows, int nrhs, int ldb) const {
  if (!ok_) throw std::logic_error("DenseCholesky: solve after a failed factorisation");
  if (rows != L_.rows()) throw std::logic_error("DenseCholesky: dimensions do not match");
  const int n = static_cast<int>(L_.rows());
  if (n == 0 || nrhs == 0) return;
  const int lda = static_cast<int>(L_.outerStride());
  int info = 0;
  dpotrs_("L", &n, &nrhs, L_.data(), &lda, B, &ldb, &info, 1);
  if (info != 0) throw std::logic_error("DenseCholesky: invalid argument to dpotrs");
}

void DenseCholesky::solveInPlace(Eigen::MatrixXd* B) const {
  if (how_ == DenseFactorization::Eigen) {
    llt_.solveInPlace(*B);
    return;
  }
  lapackSolve(B->data(), static_cast<int>(B->rows()), static_cast<int>(B->cols()),
              std::max<int>(1, static_cast<int>(B->outerStride())));
}

Eigen::VectorXd DenseCholesky::solve(const Eigen::VectorXd& b) const {
  if (how_ == DenseFactorization::Eigen) return llt_.solve(b);
  Eigen::VectorXd x = b;
  lapackSolve(x.data(), static_cast<int>(x.size()), 1, std::max<int>(1, static_cast<int>(x.size())));
  return x;
}

Eigen::VectorXd DenseCholesky::solveL(const Eigen::VectorXd& b) const {
  if (how_ == DenseFactorization::Eigen) return llt_.matrixL().solve(b);
  return L_.triangularView<Eigen::Lower>().solve(b);
}

Eigen::MatrixXd DenseCholesky::matrixU() const {
  if (how_ == DenseFactorization::Eigen) return llt_.matrixU();
  return L_.transpose();
}

}  // namespace gpeio::backend::detail

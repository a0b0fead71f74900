#include "dense_cholesky.h"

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

bool lapackCholeskyInPlace(Eigen::MatrixXd* A) {
  if (A->rows() != A->cols()) throw std::logic_error("lapackCholeskyInPlace: not square");
  const int n = static_cast<int>(A->rows());
  if (n == 0) return true;
  const int lda = static_cast<int>(A->outerStride());
  int info = 0;
  dpotrf_("L", &n, A->data(), &lda, &info, 1);
  if (info != 0) return false;
  A->triangularView<Eigen::StrictlyUpper>().setZero();
  return true;
}

void lapackCholeskySolveInPlace(const Eigen::MatrixXd& L, Eigen::MatrixXd* B) {
  if (L.rows() != L.cols() || B->rows() != L.rows())
    throw std::logic_error("lapackCholeskySolveInPlace: dimensions do not match");
  const int n = static_cast<int>(L.rows()), nrhs = static_cast<int>(B->cols());
  if (n == 0 || nrhs == 0) return;
  const int lda = static_cast<int>(L.outerStride()), ldb = static_cast<int>(B->outerStride());
  int info = 0;
  dpotrs_("L", &n, &nrhs, L.data(), &lda, B->data(), &ldb, &info, 1);
  if (info != 0) throw std::logic_error("lapackCholeskySolveInPlace: invalid argument to dpotrs");
}

}  // namespace gpeio::backend::detail

// Dense Cholesky factorisation of the back-end's large symmetric systems (the marginalization
// and covariance Schur complements, 600-800 rows), by Eigen or by the system's LAPACK.
//
// Eigen is compiled for the baseline x86-64 target here (no -march), so its blocked LLT runs
// on SSE2; Debian's OpenBLAS (libopenblas0-serial, installed by tools/setup.sh) dispatches
// at run time to the CPU's AVX2/AVX-512 kernels. Measured by `gpeio bench-backend --variant
// dense_linear_algebra=lapack`.
#pragma once

#include <Eigen/Core>

namespace gpeio::backend::detail {

/// A = L L^T in place: on success the lower triangle of *A holds L and the strict upper
/// triangle is zero. Returns false when A is not numerically positive definite (then *A is
/// unspecified). Uses LAPACK's dpotrf.
bool lapackCholeskyInPlace(Eigen::MatrixXd* A);

/// Solves L L^T X = B in place (B is overwritten by X) for L from lapackCholeskyInPlace
/// (LAPACK's dpotrs).
void lapackCholeskySolveInPlace(const Eigen::MatrixXd& L, Eigen::MatrixXd* B);

}  // namespace gpeio::backend::detail

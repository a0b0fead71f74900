# LAPACK (dpotrf/dpotrs) for the dense marginalization and covariance factorisations when
# dense_linear_algebra = LAPACK; Ceres links the same library for its own LAPACK path.
find_package(LAPACK REQUIRED)
gpeio_add_module(backend PUBLIC_DEPS gpeio::inertial gpeio::core Ceres::ceres PRIVATE_DEPS LAPACK::LAPACK)

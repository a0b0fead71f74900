// Helpers shared by the tests only (never linked into the libraries).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "gpeio/core/camera.h"

namespace gpeio::test {

/// The ECD DAVIS240C calibration (calib.txt of the Event Camera Dataset slices): 240x180,
/// radtan with strong barrel distortion (k1 = -0.368).
CameraModel ecdDavis240();

/// Root of the shared real-data fixtures: $GPEIO_SHARED_DATA or the configured default.
/// Returns std::nullopt when the folder does not exist.
std::optional<std::string> sharedDataDir();
/// Path of a file under the shared data; calls GTEST_SKIP-compatible logic via the macro below.
std::string sharedDataPath(const std::string& relative);
/// The repository's source directory (for scenes/ and other committed inputs).
std::string sourceDir();
/// A fresh empty directory in the temporary folder, named
/// gpeio_test_<pid>_<tag>_<suite>_<test> (the pid keeps concurrent test processes apart), and
/// removed when the object goes: kept, with a message naming it, when the current test has
/// failed or GPEIO_KEEP_TEST_DIRS=1.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// A ScratchDir owned by the current test: removed when the test ends (kept as above when it
/// failed), or at the end of the program when made outside a test.
std::string makeTempDir(const std::string& tag);

/// The text of a file under the source tree between the lines `<!-- marker: begin -->` and
/// `<!-- marker: end -->` (a generated table in a README); std::nullopt without both.
std::optional<std::string> markedSection(const std::string& path, const std::string& marker);
/// The fields of struct `name` in the header at `path` (under the source tree), in order, each
/// with whether it carries a doc comment of its own (a trailing ///< or /// lines above it).
/// The struct opens with the line `struct NAME {` and closes with `};`.
std::vector<std::pair<std::string, bool>> structFields(const std::string& path, const std::string& name);

/// Numeric Jacobian d f / d delta at delta = 0 by central differences. f_of_delta applies the
/// input perturbation itself (x (+) delta on a manifold) and returns the output difference
/// already in the output's tangent space (f(x (+) delta) (-) f(x)), so one helper serves
/// vector spaces and manifolds alike.
Eigen::MatrixXd numericJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f_of_delta, int n,
    double eps = 1e-6);

}  // namespace gpeio::test

/// Skips the current test with a message when the shared data folder is absent.
#define GPEIO_REQUIRE_SHARED_DATA()                                                   \
  do {                                                                                \
    if (!::gpeio::test::sharedDataDir()) {                                            \
      GTEST_SKIP() << "shared data not found (set GPEIO_SHARED_DATA); skipping";      \
    }                                                                                 \
  } while (0)

#include "test_support.h"

#include <cstdlib>
#include <filesystem>

namespace gpeio::test {

CameraModel ecdDavis240() {
  CameraModel c;
  c.width = 240;
  c.height = 180;
  c.fx = 199.092366542;
  c.fy = 198.82882047;
  c.cx = 132.192071378;
  c.cy = 110.712660011;
  c.distortion = Distortion::RadTan;
  c.dist = {-0.368436311798, 0.150947243557, -0.000296130534385, -0.000759431726241, 0.0};
  return c;
}


std::optional<std::string> sharedDataDir() {
  const char* env = std::getenv("GPEIO_SHARED_DATA");
  const std::string dir = (env && *env) ? std::string(env) : std::string(GPEIO_DEFAULT_SHARED_DATA);
  if (std::filesystem::is_directory(dir)) return std::filesystem::weakly_canonical(dir).string();
  return std::nullopt;
}

std::string sharedDataPath(const std::string& relative) {
  const auto dir = sharedDataDir();
  return dir ? (std::filesystem::path(*dir) / relative).string() : relative;
}

std::string sourceDir() { return GPEIO_SOURCE_DIR; }

std::string makeTempDir(const std::string& tag) {
  namespace fs = std::filesystem;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = tag;
  if (info) name += std::string("_") + info->test_suite_name() + "_" + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  fs::path p = fs::temp_directory_path() / ("gpeio_test_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

Eigen::MatrixXd numericJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f_of_delta, int n, double eps) {
  const Eigen::VectorXd f0 = f_of_delta(Eigen::VectorXd::Zero(n));
  Eigen::MatrixXd J(f0.size(), n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    d[i] = eps;
    const Eigen::VectorXd fp = f_of_delta(d);
    d[i] = -eps;
    const Eigen::VectorXd fm = f_of_delta(d);
    J.col(i) = (fp - fm) / (2 * eps);
  }
  return J;
}

}  // namespace gpeio::test

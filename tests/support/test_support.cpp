#include "test_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <sstream>
#include <utility>
#include <vector>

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

std::optional<std::string> markedSection(const std::string& path, const std::string& marker) {
  std::ifstream f(sourceDir() + "/" + path);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str(), begin = "<!-- " + marker + ": begin -->\n",
                    end = "<!-- " + marker + ": end -->";
  const auto b = text.find(begin), e = text.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b) return std::nullopt;
  return text.substr(b + begin.size(), e - b - begin.size());
}

std::vector<std::pair<std::string, bool>> structFields(const std::string& path, const std::string& name) {
  std::ifstream f(sourceDir() + "/" + path);
  EXPECT_TRUE(f.good()) << path;
  const std::regex field(R"(^\s+[\w:<>]+\s+(\w+)\s*(\{\}|=[^;]*)?;.*$)");
  std::vector<std::pair<std::string, bool>> out;
  bool inside = false, doc_above = false;
  for (std::string line; std::getline(f, line);) {
    if (!inside) {
      inside = line == "struct " + name + " {";
      continue;
    }
    if (line == "};") break;
    std::smatch m;
    const std::string code = line.substr(0, line.find("//"));  // a '(' there: a function
    if (code.find('(') == std::string::npos && std::regex_match(line, m, field))
      out.emplace_back(m[1], doc_above || line.find("///<") != std::string::npos);
    doc_above = line.find("  ///") == 0;
  }
  EXPECT_FALSE(out.empty()) << name << " in " << path;
  return out;
}

namespace {

namespace fs = std::filesystem;

bool keepRequested() {
  const char* env = std::getenv("GPEIO_KEEP_TEST_DIRS");
  return env && std::string(env) == "1";
}

/// Removes dir, or keeps it (saying so) after a failure or with GPEIO_KEEP_TEST_DIRS=1.
void removeOrKeep(const std::string& dir, bool failed) {
  if (failed || keepRequested()) {
    std::fprintf(stderr, "gpeio test: kept scratch folder %s (%s)\n", dir.c_str(),
                 failed ? "the test failed" : "GPEIO_KEEP_TEST_DIRS=1");
    return;
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

bool currentTestFailed() {
  const auto* unit = ::testing::UnitTest::GetInstance();
  const auto* info = unit->current_test_info();
  return info ? info->result()->Failed() : unit->Failed();
}

/// The folders of makeTempDir, each owned by the test that made it ("" outside a test),
/// removed by removeOrKeep when their owner ends.
class TempDirCleaner : public ::testing::EmptyTestEventListener {
 public:
  static TempDirCleaner& instance() {
    static TempDirCleaner* c = [] {
      auto* l = new TempDirCleaner;  // owned by gtest's listener list once appended
      ::testing::UnitTest::GetInstance()->listeners().Append(l);
      return l;
    }();
    return *c;
  }
  void add(const std::string& owner, const std::string& dir) {
    std::lock_guard<std::mutex> lk(mu_);
    dirs_.emplace_back(owner, dir);
  }
  void OnTestEnd(const ::testing::TestInfo& info) override {
    release(ownerName(&info), info.result()->Failed());
  }
  void OnTestProgramEnd(const ::testing::UnitTest& unit) override { release("", unit.Failed()); }

  static std::string ownerName(const ::testing::TestInfo* info) {
    return info ? std::string(info->test_suite_name()) + "." + info->name() : std::string();
  }

 private:
  void release(const std::string& owner, bool failed) {
    std::vector<std::string> mine;
    {
      std::lock_guard<std::mutex> lk(mu_);
      for (auto it = dirs_.begin(); it != dirs_.end();) {
        if (it->first == owner) {
          mine.push_back(it->second);
          it = dirs_.erase(it);
        } else {
          ++it;
        }
      }
    }
    for (const std::string& d : mine) removeOrKeep(d, failed);
  }
  std::mutex mu_;
  std::vector<std::pair<std::string, std::string>> dirs_;
};

std::string freshDir(const std::string& tag) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::to_string(::getpid()) + "_" + tag;
  if (info) name += std::string("_") + info->test_suite_name() + "_" + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  const fs::path p = fs::temp_directory_path() / ("gpeio_test_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

}  // namespace

ScratchDir::ScratchDir(const std::string& tag) : path_(freshDir(tag)) {}

ScratchDir::~ScratchDir() { removeOrKeep(path_, currentTestFailed()); }

std::string makeTempDir(const std::string& tag) {
  TempDirCleaner& cleaner = TempDirCleaner::instance();
  const std::string dir = freshDir(tag);
  cleaner.add(TempDirCleaner::ownerName(::testing::UnitTest::GetInstance()->current_test_info()), dir);
  return dir;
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

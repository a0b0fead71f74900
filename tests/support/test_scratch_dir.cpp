// Scratch folders of the tests (test_support.h): each test's folders go when it ends, stay
// (named on stderr) when it failed or GPEIO_KEEP_TEST_DIRS=1. Checked on a child process of
// this binary running the helper test below, so that the test's end has really happened.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace gpeio::test {
namespace {

namespace fs = std::filesystem;

// Run only as a child (--gtest_also_run_disabled_tests): writes the folders it made to
// $GPEIO_SCRATCH_REPORT, one a line, and fails when GPEIO_SCRATCH_FAIL=1.
TEST(ScratchDirChild, DISABLED_MakesFolders) {
  const char* report = std::getenv("GPEIO_SCRATCH_REPORT");
  ASSERT_NE(report, nullptr);
  const std::string owned = makeTempDir("child");
  std::ofstream(owned + "/a.txt") << "x\n";
  std::ofstream out(report);
  {
    const ScratchDir local("child_local");
    std::ofstream(local.path() + "/b.txt") << "y\n";
    out << owned << "\n" << local.path() << "\n";
    out.flush();
    if (const char* f = std::getenv("GPEIO_SCRATCH_FAIL"); f && std::string(f) == "1")
      ADD_FAILURE() << "failing on purpose";
  }
}

struct Child {
  int rc = -1;
  std::vector<std::string> dirs;
  std::string log;
};

/// Runs the helper test in a child process with the given environment settings.
Child runChild(const std::string& work, const std::string& env) {
  const std::string report = work + "/report.txt", log = work + "/log.txt";
  fs::remove(report);
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  const std::string cmd = "env -u GPEIO_KEEP_TEST_DIRS GPEIO_SCRATCH_REPORT='" + report + "' " +
                          env + " '" + exe +
                          "' --gtest_filter=ScratchDirChild.DISABLED_MakesFolders "
                          "--gtest_also_run_disabled_tests > '" + log + "' 2>&1";
  Child c;
  c.rc = std::system(cmd.c_str());
  std::ifstream in(report);
  for (std::string line; std::getline(in, line);) c.dirs.push_back(line);
  std::ostringstream ss;
  ss << std::ifstream(log).rdbuf();
  c.log = ss.str();
  return c;
}

TEST(ScratchDir, TheFoldersOfATestAreRemovedWhenItEnds) {
  const Child c = runChild(makeTempDir("parent"), "");
  EXPECT_EQ(c.rc, 0) << c.log;
  ASSERT_EQ(c.dirs.size(), 2u) << c.log;
  for (const std::string& d : c.dirs) {
    EXPECT_NE(d.find("gpeio_test_"), std::string::npos) << d;
    EXPECT_FALSE(fs::exists(d)) << d << " was left behind";
  }
  EXPECT_EQ(c.log.find("kept scratch folder"), std::string::npos) << c.log;
}

TEST(ScratchDir, AFailedTestKeepsItsFoldersAndNamesThem) {
  const Child c = runChild(makeTempDir("parent"), "GPEIO_SCRATCH_FAIL=1");
  EXPECT_NE(c.rc, 0) << c.log;
  ASSERT_EQ(c.dirs.size(), 2u) << c.log;
  for (const std::string& d : c.dirs) {
    EXPECT_TRUE(fs::is_directory(d)) << d;
    EXPECT_NE(c.log.find("kept scratch folder " + d + " (the test failed)"), std::string::npos) << c.log;
    fs::remove_all(d);
  }
}

TEST(ScratchDir, KeepTestDirsKeepsThemAndSaysSo) {
  const Child c = runChild(makeTempDir("parent"), "GPEIO_KEEP_TEST_DIRS=1");
  EXPECT_EQ(c.rc, 0) << c.log;
  ASSERT_EQ(c.dirs.size(), 2u) << c.log;
  for (const std::string& d : c.dirs) {
    EXPECT_TRUE(fs::is_directory(d)) << d;
    EXPECT_NE(c.log.find("kept scratch folder " + d + " (GPEIO_KEEP_TEST_DIRS=1)"), std::string::npos)
        << c.log;
    fs::remove_all(d);
  }
}

TEST(ScratchDir, TwoProcessesRunningTheSameTestGetTheirOwnFolders) {
  const std::string work = makeTempDir("parent");
  const Child a = runChild(work, "GPEIO_KEEP_TEST_DIRS=1");
  const Child b = runChild(work, "GPEIO_KEEP_TEST_DIRS=1");
  ASSERT_EQ(a.dirs.size(), 2u) << a.log;
  ASSERT_EQ(b.dirs.size(), 2u) << b.log;
  EXPECT_NE(a.dirs[0], b.dirs[0]);  // the process id is in the name
  EXPECT_TRUE(fs::exists(a.dirs[0] + "/a.txt"));  // b did not clear a's folder
  for (const auto* c : {&a, &b})
    for (const std::string& d : c->dirs) fs::remove_all(d);
}

}  // namespace
}  // namespace gpeio::test

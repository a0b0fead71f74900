// `gpeio track` on an events-only folder (the shared real ECD slices have no images.txt):
// must exit non-zero (not by a signal) with a message naming the missing images.txt, and
// write no tracks.txt. Runs the real CLI binary (path given by CMake).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.h"

#ifndef GPEIO_CLI
#error "GPEIO_CLI (path of the gpeio binary) must be defined"
#endif

namespace {

namespace fs = std::filesystem;

TEST(TrackCli, EventsOnlyFolderFailsWithClearMessage) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string slice = gpeio::test::sharedDataPath("ecd/slices/shapes_rotation");
  ASSERT_TRUE(fs::exists(fs::path(slice) / "events.txt")) << slice;
  ASSERT_FALSE(fs::exists(fs::path(slice) / "images.txt")) << "fixture changed: " << slice;
  const fs::path tmp = gpeio::test::makeTempDir("track_cli");
  const fs::path out = tmp / "out", log = tmp / "log.txt";
  const std::string cmd = std::string("\"") + GPEIO_CLI + "\" track --dataset \"" + slice +
                          "\" --out \"" + out.string() + "\" > \"" + log.string() + "\" 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal: " << status;
  EXPECT_NE(WEXITSTATUS(status), 0);
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string msg = ss.str();
  EXPECT_NE(msg.find("images.txt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out / "tracks.txt"));
  fs::remove_all(tmp);
}

}  // namespace

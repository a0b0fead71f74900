// See pipeline_fixture.h.
#include "pipeline_fixture.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "test_support.h"

namespace gpeio::test {

std::string simulatedBoxes() {
  namespace fs = std::filesystem;
  // Keyed by the binary's size and time, so a rebuilt simulator makes a new dataset. Cached in
  // the build folder beside the binary (shared by the test processes, never left in the
  // temporary folder).
  const auto stamp = fs::last_write_time(GPEIO_CLI).time_since_epoch();
  const std::string prefix = "pipeline_boxes_";
  const std::string key =
      std::to_string(fs::file_size(GPEIO_CLI)) + "_" +
      std::to_string(std::chrono::duration_cast<std::chrono::seconds>(stamp).count());
  const fs::path tmp = fs::path(GPEIO_CLI).parent_path() / "test_datasets", dir = tmp / (prefix + key);
  fs::create_directories(tmp);
  if (fs::is_directory(dir)) return dir.string();  // complete: simulate renames when done
  // A private output first, renamed into place: another test process may be simulating too.
  const fs::path mine = dir.string() + "_" + std::to_string(::getpid());
  fs::remove_all(mine);
  const std::string cmd = std::string(GPEIO_CLI) + " simulate --scene " + sourceDir() +
                          "/scenes/boxes.yaml --duration 3 --seed 1 --out " + mine.string() +
                          " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd;
  if (rc != 0) return "";
  std::error_code ec;
  fs::rename(mine, dir, ec);
  if (ec) fs::remove_all(mine);  // the other process won; its folder is the same
  // Datasets of earlier builds are not used again.
  for (const auto& e : fs::directory_iterator(tmp, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && name.find(key) == std::string::npos)
      fs::remove_all(e.path(), ec);
  }
  return dir.string();
}

}  // namespace gpeio::test

// The Kalibr files `gpeio simulate --format bag` writes beside a bag (a bag has no field for
// T_b_c or the IMU noise), for the commands that run on such a bag.
#pragma once

#include <filesystem>
#include <string>

namespace gpeio::tools {

/// The Kalibr files beside a bag OUT: OUT without its .bag, plus .camchain.yaml / .imu.yaml.
struct BagCalibFiles {
  std::string camchain;
  std::string imu;
};

inline BagCalibFiles bagCalibFiles(const std::filesystem::path& bag) {
  std::filesystem::path stem = bag;
  if (stem.extension() == ".bag") stem.replace_extension();
  return {stem.string() + ".camchain.yaml", stem.string() + ".imu.yaml"};
}

}  // namespace gpeio::tools

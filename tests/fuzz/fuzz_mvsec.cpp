#include "fuzz_mvsec.h"


#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "../io/mvsec_test_util.h"
#include "fuzz_entry.h"
#include "fuzz_scratch.h"
#include "gpeio/core/io/dataset_source.h"

namespace gpeio::fuzz {

namespace {

namespace fs = std::filesystem;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::logic_error("fuzz invariant broken: " + what);
}

/// A per-process scratch file (fuzz_scratch.h), removed at exit.
class ScratchFile {
 public:
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    std::ofstream f(scratch_.path(), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!f) throw std::logic_error("fuzz sandbox: cannot write " + scratch_.path().string());
    return text_ = scratch_.path().string();
  }

 private:
  ScratchPath scratch_{"mvsec.hdf5"};
  std::string text_;
};

void readAll(const std::string& path) {
  const auto s = io::openMvsecDataset(path);
  if (s->has(io::DatasetStream::Events)) {
    io::EventStreamOptions o;
    o.batch_size = 7;  // several hyperslabs even for small inputs
    const auto es = s->openEvents(o);
    std::vector<Event> b;
    Timestamp last = std::numeric_limits<Timestamp>::min();
    while (es->next(b)) {
      require(!b.empty() && b.size() <= 7, "event batch of " + std::to_string(b.size()));
      for (const Event& e : b) {
        require(e.t_ns >= last, "events out of time order");
        require(e.polarity == 1 || e.polarity == -1, "polarity not +-1");
        last = e.t_ns;
      }
    }
  }
  const auto imu = s->imu();
  for (std::size_t i = 1; i < imu.size(); ++i) require(imu[i].t_ns > imu[i - 1].t_ns, "IMU not increasing");
  for (const ImuSample& m : imu) require(m.accel.allFinite() && m.gyro.allFinite(), "IMU not finite");
  const auto frames = s->frames();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    require(i == 0 || frames[i].t_ns > frames[i - 1].t_ns, "frames not increasing");
    const ImageF img = s->loadFrame(frames[i]);
    for (float v : img.data) require(v >= 0.f && v <= 1.f, "pixel outside [0, 1]");
  }
  const auto poses = s->groundTruthPoses();
  for (std::size_t i = 1; i < poses.size(); ++i) require(poses[i].t_ns > poses[i - 1].t_ns, "poses not increasing");
  for (const StampedPose& p : poses) require(p.T_w_b.translation().allFinite(), "pose not finite");
}

std::string fileBytes(const std::vector<test::H5Array>& arrays) {
  const ScratchPath p("mvsec_seed.hdf5");
  test::writeH5(p.path().string(), arrays);
  std::ifstream f(p.path(), std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

}  // namespace

int runMvsecTarget(const std::uint8_t* data, std::size_t size, std::string* why) {
  static ScratchFile scratch;
  const std::string& path = scratch.write(data, size);
  return acceptOrReject([&] { readAll(path); }, why);
}

std::vector<std::pair<std::string, std::string>> mvsecSeeds() {
  auto unsorted = test::mvsecData();
  unsorted[0].values[4 * 5 + 2] = 0;  // event 5 at t = 0 s: before event 4
  return {{"valid_data.hdf5", fileBytes(test::mvsecData())},
          {"valid_gt.hdf5", fileBytes(test::mvsecGroundTruth())},
          {"reject_unsorted_events.hdf5", fileBytes(unsorted)}};
}

}  // namespace gpeio::fuzz

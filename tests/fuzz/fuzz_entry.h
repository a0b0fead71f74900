// Fuzz entry points of the text parsers and of the binary recording readers (AEDAT4, ROS1
// bag: they open files, so the input is written to a scratch file first), shared by the libFuzzer binaries (clang,
// -DGPEIO_BUILD_FUZZERS=ON) and by the gcc replay test (test_io_fuzz_replay).
// Each entry parses the bytes with one reader. Rejecting input with gpeio::io::ParseError or
// std::runtime_error is fine; any other exception, a crash, or a broken invariant on
// accepted input (e.g. unsorted events, polarity not +-1) is a bug: invariants throw
// std::logic_error so both libFuzzer and gtest see them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace gpeio::fuzz {

enum class Target {
  Seconds, Events, EcdImu, EcdGroundTruth, EcdImages, EcdCalib, GroundTruthFull, Landmarks,
  EurocImu, EurocGroundTruth, Tum, CsvTrajectory, Tracks, KalibrCamchain, KalibrImu, EurocSensor,
  Aedat4, Rosbag,
};

std::vector<Target> allTargets();
const char* targetName(Target t);

/// 1 if f returns, 0 if it throws std::runtime_error (ParseError and friends: input rejected,
/// as designed; its message goes to *why if given); std::logic_error (a broken invariant) and
/// anything else propagate.
template <typename F>
int acceptOrReject(F&& f, std::string* why) {
  try {
    f();
    return 1;
  } catch (const std::logic_error&) {
    throw;
  } catch (const std::runtime_error& e) {
    if (why) *why = e.what();
    return 0;
  }
}

/// Returns 1 if the input was accepted, 0 if it was rejected with a ParseError/runtime_error.
int runTarget(Target t, const std::uint8_t* data, std::size_t size, std::string* why = nullptr);

}  // namespace gpeio::fuzz

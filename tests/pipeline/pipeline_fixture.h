// A short simulated dataset (boxes scene, 3 s, seed 1) shared by the pipeline tests: made by
// `gpeio simulate` into the build folder beside the CLI and reused while it is unchanged
// (ctest runs every test in its own process).
#pragma once

#include <string>

namespace gpeio::test {

/// The dataset folder; fails the calling test (and returns "") when simulating fails.
std::string simulatedBoxes();

}  // namespace gpeio::test

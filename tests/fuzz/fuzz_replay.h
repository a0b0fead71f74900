// Helpers of the gcc replay tests (test_io_fuzz_replay, test_loaders_fuzz_replay): the
// committed corpus (tests/fuzz/corpus/<target>/, the libFuzzer jobs' seeds too) and
// deterministic mutations of its inputs.
#pragma once

#include <random>
#include <string>
#include <vector>

namespace gpeio::fuzz {

struct CorpusInput {
  std::string name;  ///< file name: valid_* must be accepted, reject_* rejected
  std::string text;
  bool valid() const { return name.rfind("valid_", 0) == 0; }
};

/// Every file of tests/fuzz/corpus/<target>/, sorted by name (so the replay is deterministic).
std::vector<CorpusInput> readCorpus(const std::string& target);

/// One to four random edits (byte flips, deletions, token insertions, truncation, duplicated
/// slices, swaps, digit changes) of seed.
std::string mutate(const std::string& seed, std::mt19937_64& rng);

}  // namespace gpeio::fuzz

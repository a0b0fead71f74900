// Replays the fuzz entry points under gcc: each committed corpus input (valid_* accepted,
// reject_* rejected), then deterministic mutations of it (std::mt19937_64, fixed seed). Every
// input must be accepted or rejected with a ParseError/runtime_error; crashes, other
// exceptions and broken invariants fail the test.
#include <gtest/gtest.h>

#include "fuzz_entry.h"
#include "fuzz_replay.h"

namespace gpeio::fuzz {
namespace {

TEST(IoFuzzReplay, CorpusInputsHaveTheOutcomeTheirNamesSay) {
  for (Target t : allTargets()) {
    const std::vector<CorpusInput> corpus = readCorpus(targetName(t));
    ASSERT_FALSE(corpus.empty()) << targetName(t);
    for (const CorpusInput& in : corpus) {
      std::string why;
      EXPECT_EQ(runTarget(t, reinterpret_cast<const std::uint8_t*>(in.text.data()), in.text.size(), &why),
                in.valid() ? 1 : 0)
          << targetName(t) << "/" << in.name << " (" << why << "):\n" << in.text;
    }
  }
}

TEST(IoFuzzReplay, MutationsAreAcceptedOrRejectedCleanly) {
  std::mt19937_64 rng(20240607);
  for (Target t : allTargets()) {
    int accepted = 0, rejected = 0;
    for (const CorpusInput& seed : readCorpus(targetName(t))) {
      for (int i = 0; i < 500; ++i) {
        const std::string m = mutate(seed.text, rng);
        try {
          (runTarget(t, reinterpret_cast<const std::uint8_t*>(m.data()), m.size()) ? accepted : rejected)++;
        } catch (const std::exception& e) {
          ADD_FAILURE() << targetName(t) << ": " << e.what() << "\ninput:\n" << m;
          return;
        }
      }
    }
    // Both outcomes must occur: the mutations really exercise the error paths.
    EXPECT_GT(accepted, 0) << targetName(t);
    EXPECT_GT(rejected, 0) << targetName(t);
  }
}

TEST(IoFuzzReplay, EmptyAndGarbageInputs) {
  for (Target t : allTargets()) {
    const std::string inputs[] = {"", "\n", "\r\n\r\n", std::string(1, '\0'), std::string(5000, '#'),
                                  std::string(70000, '1'), "[[[[[[[[[[[[[[[[[[[[", "\xff\xfe\xfd"};
    for (const std::string& s : inputs)
      EXPECT_NO_THROW(runTarget(t, reinterpret_cast<const std::uint8_t*>(s.data()), s.size()))
          << targetName(t);
  }
}

}  // namespace
}  // namespace gpeio::fuzz

// Replays the scene and study loader fuzz entries under gcc: each committed corpus input
// (valid_* accepted, reject_* rejected), then deterministic mutations of it. Every input must
// be accepted or rejected with a runtime_error naming the file; crashes, other exceptions and
// broken invariants (an accepted scene that does not survive sceneToYaml) fail the test.
#include <gtest/gtest.h>

#include <functional>

#include "fuzz_loaders.h"
#include "fuzz_replay.h"

namespace gpeio::fuzz {
namespace {

using Entry = std::function<int(const std::uint8_t*, std::size_t, std::string*)>;

int run(const Entry& f, const std::string& s, std::string* why = nullptr) {
  return f(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), why);
}

void expectNamedOutcomes(const std::string& target, const Entry& f) {
  const std::vector<CorpusInput> corpus = readCorpus(target);
  ASSERT_FALSE(corpus.empty()) << target;
  for (const CorpusInput& in : corpus) {
    std::string why;
    EXPECT_EQ(run(f, in.text, &why), in.valid() ? 1 : 0)
        << target << "/" << in.name << " (" << why << "):\n" << in.text;
  }
}

void expectCleanMutations(const std::string& target, const Entry& f, int per_input) {
  std::mt19937_64 rng(20240611);
  int accepted = 0, rejected = 0;
  for (const CorpusInput& seed : readCorpus(target)) {
    for (int i = 0; i < per_input; ++i) {
      const std::string m = mutate(seed.text, rng);
      try {
        (run(f, m) ? accepted : rejected)++;
      } catch (const std::exception& e) {
        FAIL() << target << ": " << e.what() << "\ninput:\n" << m;
      }
    }
  }
  // Both outcomes must occur: the mutations really exercise the error paths.
  EXPECT_GT(accepted, 0) << target;
  EXPECT_GT(rejected, 0) << target;
}

TEST(LoaderFuzzReplay, SceneCorpusInputsHaveTheOutcomeTheirNamesSay) {
  expectNamedOutcomes("scene", runSceneTarget);
}

TEST(LoaderFuzzReplay, StudyCorpusInputsHaveTheOutcomeTheirNamesSay) {
  expectNamedOutcomes("study", runStudyTarget);
}

TEST(LoaderFuzzReplay, SceneMutationsAreAcceptedOrRejectedCleanly) {
  expectCleanMutations("scene", runSceneTarget, 100);
}

TEST(LoaderFuzzReplay, StudyMutationsAreAcceptedOrRejectedCleanly) {
  expectCleanMutations("study", runStudyTarget, 100);
}

}  // namespace
}  // namespace gpeio::fuzz

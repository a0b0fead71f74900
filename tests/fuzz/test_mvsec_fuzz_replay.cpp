// Replays the MVSEC HDF5 fuzz entry under gcc: the committed seeds (corpus/mvsec/, which must
// be what mvsecSeeds() writes today; GPEIO_WRITE_FUZZ_CORPUS=1 rewrites them) have the
// outcome their names say, and deterministic mutations of them are read or rejected cleanly.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>

#include "fuzz_mvsec.h"
#include "fuzz_replay.h"
#include "test_support.h"

namespace gpeio::fuzz {
namespace {

int run(const std::string& s, std::string* why = nullptr) {
  return runMvsecTarget(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), why);
}

TEST(MvsecFuzzReplay, CommittedSeedsAreTheGeneratorsAndHaveTheOutcomeTheirNamesSay) {
  const auto seeds = mvsecSeeds();
  if (std::getenv("GPEIO_WRITE_FUZZ_CORPUS"))
    for (const auto& [name, bytes] : seeds)
      std::ofstream(test::sourceDir() + "/tests/fuzz/corpus/mvsec/" + name, std::ios::binary) << bytes;
  const std::vector<CorpusInput> corpus = readCorpus("mvsec");
  ASSERT_EQ(corpus.size(), seeds.size());
  for (const CorpusInput& in : corpus) {
    bool generated = false;
    for (const auto& [name, bytes] : seeds) generated = generated || (name == in.name && bytes == in.text);
    EXPECT_TRUE(generated) << in.name << " differs from mvsecSeeds() (rewrite with GPEIO_WRITE_FUZZ_CORPUS=1)";
    std::string why;
    EXPECT_EQ(run(in.text, &why), in.valid() ? 1 : 0) << in.name << " (" << why << ")";
  }
}

TEST(MvsecFuzzReplay, MutationsAreReadOrRejectedCleanly) {
  std::mt19937_64 rng(20241224);
  int accepted = 0, rejected = 0;
  for (const CorpusInput& seed : readCorpus("mvsec")) {
    for (int i = 0; i < 150; ++i) {
      const std::string m = mutate(seed.text, rng);
      try {
        (run(m) ? accepted : rejected)++;
      } catch (const std::exception& e) {
        FAIL() << seed.name << " mutation " << i << ": " << e.what();
      }
    }
  }
  EXPECT_GT(accepted, 0);
  EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace gpeio::fuzz

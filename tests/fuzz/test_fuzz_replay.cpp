// Replays the fuzz entry points under gcc: each committed corpus input (valid_* accepted,
// reject_* rejected), then deterministic mutations of it (std::mt19937_64, fixed seed). Every
// input must be accepted or rejected with a ParseError/runtime_error; crashes, other
// exceptions and broken invariants fail the test.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>

#include "fuzz_entry.h"
#include "fuzz_replay.h"
#include "fuzz_scratch.h"

namespace gpeio::fuzz {
namespace {

TEST(FuzzScratch, APathGoesWithItsOwner) {
  std::filesystem::path p;
  {
    const ScratchPath scratch("test_owner.bin");
    p = scratch.path();
    EXPECT_EQ(p.filename().string(), "gpeio_fuzz_" + std::to_string(::getpid()) + "_test_owner.bin");
    std::ofstream(p) << "x";
    ASSERT_TRUE(std::filesystem::exists(p));
  }
  EXPECT_FALSE(std::filesystem::exists(p));
}

TEST(FuzzScratch, ThePathsOfAProcessThatNoLongerRunsAreRemoved) {
  namespace fs = std::filesystem;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);  // a process that has ended (and been reaped below)
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);
  const fs::path tmp = fs::temp_directory_path();
  const fs::path dead = tmp / ("gpeio_fuzz_" + std::to_string(child) + "_test_stale");
  const fs::path alive = tmp / ("gpeio_fuzz_" + std::to_string(::getppid()) + "_test_alive");
  const fs::path mine = tmp / ("gpeio_fuzz_" + std::to_string(::getpid()) + "_test_mine");
  fs::create_directories(dead / "sub");
  for (const fs::path& p : {alive, mine}) std::ofstream(p) << "x";
  removeStaleScratch();
  EXPECT_FALSE(fs::exists(dead)) << dead;
  EXPECT_TRUE(fs::exists(alive)) << alive;  // its process still runs
  EXPECT_TRUE(fs::exists(mine)) << mine;
  fs::remove(alive);
  fs::remove(mine);
}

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

TEST(IoFuzzReplay, KnownBadInputsAreRejected) {
  // Inputs once accepted or mis-parsed: each must now be refused with a ParseError.
  const std::pair<Target, std::string> cases[] = {
      {Target::Events, "33333333333333333333.5 1 1 1\n"},  // digits summed before counted
      {Target::Events, ""},                                 // 0-byte events.txt
      {Target::Events, "# t x y p\n"},
      {Target::Tum, "1.0 0 0 0 0 0 0 1\n2.0 1e308 0 0 0 0 0 1\n"},  // infinite path length
      {Target::EcdGroundTruth, "1.0 0 -1e10 0 0 0 0 1\n"},
      {Target::CsvTrajectory, "0,1e308,0,0,0,0,0,1\n"},
      {Target::EurocGroundTruth, "1,0,0,0,1,0,0,0,0,0,0,0,0,0,1e300,0,0\n"},
      {Target::EcdCalib, "199.092366542 198.82882047 132.19"},  // cut inside a number
      {Target::EcdCalib, "199.092366542 198.82882047 132.192071378 110.7"},
      {Target::EcdCalib, "200 199 132 110 -0.3 0.1 0.001 0.002"},  // 9 values cut after 8
  };
  for (const auto& [t, s] : cases)
    EXPECT_EQ(runTarget(t, reinterpret_cast<const std::uint8_t*>(s.data()), s.size()), 0)
        << targetName(t) << " accepted:\n" << s;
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

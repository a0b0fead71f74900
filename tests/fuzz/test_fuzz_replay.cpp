// Replays the fuzz entry points under gcc: each seed, then deterministic mutations of it
// (std::mt19937_64, fixed seed). Every input must be accepted or rejected with a
// ParseError/runtime_error; crashes, other exceptions and broken invariants fail the test.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <utility>

#include "fuzz_entry.h"

namespace gpeio::fuzz {
namespace {

const char* const kTokens[] = {"\r",   "\n",  "\r\n", "#",    " ",     "\t",   ",",    "nan", "inf",
                               "-inf", "e99", "e-99", "-",    ".",     "0",    "1",    "2",   "-1",
                               "999999999999999999999", "1e308", "\xEF\xBB\xBF", "[", "]", "{", "}",
                               ":",    "cam0:", "  ", "\0", "0.", "4294967296", "65535", "240", "180"};

std::string mutate(const std::string& seed, std::mt19937_64& rng) {
  std::string s = seed;
  std::uniform_int_distribution<int> op(0, 6);
  const int n_ops = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < n_ops; ++k) {
    const std::size_t pos = s.empty() ? 0 : rng() % (s.size() + 1);
    switch (op(rng)) {
      case 0:  // flip a byte
        if (!s.empty()) s[pos % s.size()] = static_cast<char>(rng() & 0xFF);
        break;
      case 1:  // delete a range
        if (!s.empty()) s.erase(pos % s.size(), 1 + rng() % 8);
        break;
      case 2:  // insert a token
        s.insert(pos, kTokens[rng() % (sizeof(kTokens) / sizeof(kTokens[0]))]);
        break;
      case 3:  // truncate
        s.resize(pos);
        break;
      case 4: {  // duplicate a slice (e.g. a line, giving repeated/unsorted stamps)
        if (s.empty()) break;
        const std::size_t a = pos % s.size(), len = 1 + rng() % 40;
        s.insert(rng() % (s.size() + 1), s.substr(a, len));
        break;
      }
      case 5:  // swap two bytes
        if (s.size() > 1) std::swap(s[pos % s.size()], s[rng() % s.size()]);
        break;
      default:  // replace a digit by another
        for (std::size_t i = pos; i < s.size(); ++i)
          if (s[i] >= '0' && s[i] <= '9') {
            s[i] = static_cast<char>('0' + rng() % 10);
            break;
          }
        break;
    }
  }
  return s;
}

TEST(IoFuzzReplay, SeedsAreAccepted) {
  for (Target t : allTargets()) {
    for (const std::string& s : seedCorpus(t)) {
      EXPECT_EQ(runTarget(t, reinterpret_cast<const std::uint8_t*>(s.data()), s.size()), 1)
          << targetName(t) << " rejected its seed:\n" << s;
    }
  }
}

TEST(IoFuzzReplay, MutationsAreAcceptedOrRejectedCleanly) {
  std::mt19937_64 rng(20240607);
  for (Target t : allTargets()) {
    int accepted = 0, rejected = 0;
    for (const std::string& seed : seedCorpus(t)) {
      for (int i = 0; i < 1500; ++i) {
        const std::string m = mutate(seed, rng);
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

#include "fuzz_replay.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "test_support.h"

namespace gpeio::fuzz {

namespace {

const char* const kTokens[] = {"\r",   "\n",  "\r\n", "#",    " ",     "\t",   ",",    "nan", "inf",
                               "-inf", "e99", "e-99", "-",    ".",     "0",    "1",    "2",   "-1",
                               "999999999999999999999", "1e308", "\xEF\xBB\xBF", "[", "]", "{", "}",
                               ":",    "cam0:", "  ", "\0", "0.", "4294967296", "65535", "240", "180"};

}  // namespace

std::vector<CorpusInput> readCorpus(const std::string& target) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(test::sourceDir()) / "tests" / "fuzz" / "corpus" / target;
  if (!fs::is_directory(dir)) throw std::runtime_error("fuzz corpus folder missing: " + dir.string());
  std::vector<CorpusInput> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream f(e.path(), std::ios::binary);
    std::ostringstream text;
    text << f.rdbuf();
    out.push_back({e.path().filename().string(), text.str()});
  }
  std::sort(out.begin(), out.end(), [](const CorpusInput& a, const CorpusInput& b) { return a.name < b.name; });
  return out;
}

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

}  // namespace gpeio::fuzz

// gpeio bench-io --out DIR [--events N]: speed and memory of the streaming events.txt reader
// against a naive `std::ifstream >> double >> int >> int >> int` loop, in the same process,
// on two synthetic files (N/10 and N events) written into DIR with the library's EventWriter.
// Peak RSS is reset (/proc/self/clear_refs = 5) before each parse and read back (VmHWM)
// afterwards, to show the reader's memory does not depend on the file length.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "commands.h"
#include "gpeio/core/io/ecd.h"

namespace gpeio::tools {

namespace {

namespace fs = std::filesystem;

long procStatusKb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(f, line))
    if (line.rfind(k, 0) == 0) return std::stol(line.substr(k.size()));
  return -1;
}

bool resetPeakRss() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  return static_cast<bool>(f);
}

struct ParseResult {
  std::uint64_t events = 0;
  std::uint64_t checksum = 0;  ///< sum of x + 3 y + polarity, to compare the two parsers
  double seconds = 0;          ///< wall clock
  double cpu_seconds = 0;      ///< this thread's CPU time (robust to a loaded machine)
  long base_rss_kb = -1;       ///< RSS right before the parse
  long peak_rss_kb = -1;       ///< peak RSS during the parse
};

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

ParseResult parseStreaming(const std::string& path) {
  resetPeakRss();
  ParseResult r;
  r.base_rss_kb = procStatusKb("VmRSS");
  const double c0 = threadCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  io::EventReader reader(path);
  std::vector<Event> batch;
  while (reader.next(batch)) {
    r.events += batch.size();
    for (const Event& e : batch) r.checksum += e.x + 3u * e.y + (e.polarity > 0);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_seconds = threadCpuSeconds() - c0;
  r.peak_rss_kb = procStatusKb("VmHWM");
  return r;
}

ParseResult parseNaive(const std::string& path) {
  resetPeakRss();
  ParseResult r;
  r.base_rss_kb = procStatusKb("VmRSS");
  const double c0 = threadCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  std::ifstream f(path);
  double t;
  int x, y, p;
  while (f >> t >> x >> y >> p) {
    ++r.events;
    r.checksum += static_cast<std::uint64_t>(x + 3 * y + (p == 1));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_seconds = threadCpuSeconds() - c0;
  r.peak_rss_kb = procStatusKb("VmHWM");
  return r;
}

/// Realistic DAVIS240-like stream: 1 M ev/s mean with bursts, 1 us time quantisation,
/// many simultaneous events, 45% ON. Deterministic from the seed.
void writeSynthetic(const std::string& path, std::uint64_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::exponential_distribution<double> gap_us(1.0);
  std::uniform_int_distribution<int> ux(0, 239), uy(0, 179);
  std::bernoulli_distribution on(0.45);
  io::EventWriter w(path);
  std::vector<Event> batch;
  batch.reserve(1 << 16);
  double t_us = 49.0e6;
  for (std::uint64_t i = 0; i < n; ++i) {
    // Bursts: every 4096 events the rate changes between 0.3 and 5.5 M ev/s (the real range).
    const double scale = 0.18 + 3.1 * static_cast<double>((i >> 12) % 7) / 6.0;
    t_us += gap_us(rng) / scale;
    Event e;
    e.t_ns = static_cast<Timestamp>(t_us) * 1000;  // 1 us quantisation like the ECD files
    e.x = static_cast<std::uint16_t>(ux(rng));
    e.y = static_cast<std::uint16_t>(uy(rng));
    e.polarity = on(rng) ? 1 : -1;
    batch.push_back(e);
    if (batch.size() == batch.capacity()) {
      w.write(batch);
      batch.clear();
    }
  }
  w.write(batch);
  w.close();
}

void printRow(const char* name, const ParseResult& r, double mb) {
  std::printf("  %-22s wall %7.3f s %7.2f M ev/s %7.1f MB/s | cpu %7.3f s %7.2f M ev/s %7.1f MB/s |"
              " RSS %5.1f -> peak %5.1f MB\n",
              name, r.seconds, r.events / r.seconds * 1e-6, mb / r.seconds, r.cpu_seconds,
              r.events / r.cpu_seconds * 1e-6, mb / r.cpu_seconds, r.base_rss_kb / 1024.0,
              r.peak_rss_kb / 1024.0);
}

}  // namespace

void registerBenchIo(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "bench-io", "Benchmark the streaming events.txt reader against a naive ifstream parser");
  auto out = std::make_shared<std::string>();
  auto n = std::make_shared<std::uint64_t>(20000000);
  auto seed = std::make_shared<std::uint64_t>(1);
  auto force = std::make_shared<bool>(false);
  cmd->add_option("--out", *out, "Output directory for the synthetic files (must not exist unless --force)")
      ->required();
  cmd->add_option("--events", *n, "Events in the large file (the small one has N/10)")
      ->check(finiteIn(10, 1e10));
  cmd->add_option("--seed", *seed, "Seed of the synthetic stream");
  cmd->add_flag("--force", *force, "Write into an existing directory, replacing its bench files");
  cmd->callback([=] {
    if (fs::exists(*out) && !*force) {
      std::cerr << "gpeio bench-io: '" << *out << "' exists; pass --force to write into it\n";
      result->exit_code = 2;
      return;
    }
    if (*n < 10) {
      std::cerr << "gpeio bench-io: --events must be >= 10\n";
      result->exit_code = 2;
      return;
    }
    fs::create_directories(*out);
    const std::string small = (fs::path(*out) / "events_small.txt").string();
    const std::string large = (fs::path(*out) / "events.txt").string();
    for (const std::string& p : {small, large}) fs::remove(p);  // only reached with --force
    const auto tw = std::chrono::steady_clock::now();
    writeSynthetic(small, *n / 10, *seed);
    writeSynthetic(large, *n, *seed);
    const double wsec = std::chrono::duration<double>(std::chrono::steady_clock::now() - tw).count();
    std::printf("gpeio bench-io: wrote %llu + %llu events in %.2f s (EventWriter, %.1f M events/s)\n",
                static_cast<unsigned long long>(*n / 10), static_cast<unsigned long long>(*n), wsec,
                (*n + *n / 10) / wsec * 1e-6);
    if (!resetPeakRss()) std::printf("  (cannot reset peak RSS: figures are process peaks)\n");
    bool ok = true;
    for (const std::string& p : {small, large}) {
      const double mb = static_cast<double>(fs::file_size(p)) / 1e6;
      std::printf("%s: %.1f MB\n", p.c_str(), mb);
      parseStreaming(p);  // warm the page cache so both parsers read from memory
      const ParseResult s = parseStreaming(p);
      const ParseResult b = parseNaive(p);
      printRow("streaming EventReader", s, mb);
      printRow("naive ifstream >>", b, mb);
      std::printf("  speed ratio streaming/naive: %.2fx (wall), %.2fx (cpu)\n", b.seconds / s.seconds,
                  b.cpu_seconds / s.cpu_seconds);
      if (s.events != b.events || s.checksum != b.checksum) {
        std::printf("  MISMATCH: streaming %llu events (checksum %llu), naive %llu (%llu)\n",
                    static_cast<unsigned long long>(s.events), static_cast<unsigned long long>(s.checksum),
                    static_cast<unsigned long long>(b.events), static_cast<unsigned long long>(b.checksum));
        ok = false;
      }
    }
    result->exit_code = ok ? 0 : 1;
  });
}

}  // namespace gpeio::tools

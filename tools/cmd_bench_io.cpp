// gpeio bench-io --out DIR [--events N]: speed and memory of every event reader, in the same
// process, on one synthetic stream written into DIR in each container the readers take: an
// ECD events.txt (the library's EventWriter), a ROS1 bag of dvs_msgs/EventArray (RosbagWriter,
// uncompressed and LZ4 chunks), an MVSEC-layout HDF5 file and an AEDAT4 file (LZ4 packets;
// both written here, the library has no writer for them). Each file is read through
// io::openDataset's EventStream, as the pipeline reads it; the naive
// `std::ifstream >> double >> int >> int >> int` loop is the baseline of the text reader.
// Two sizes (N/10 and N events) show whether a reader's memory depends on the file length:
// peak RSS is reset (/proc/self/clear_refs = 5) before each read and read back (VmHWM) after.
#include <flatbuffers/flatbuffers.h>
#include <hdf5.h>
#include <lz4frame.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>

#include "commands.h"
#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/rosbag.h"
#include "run_provenance.h"

namespace gpeio::tools {

namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 240, kHeight = 180;       // DAVIS240 sensor of the synthetic stream
constexpr Timestamp kMessageNs = 1'000'000;      // bag arrays and AEDAT4 packets of 1 ms, as DAVIS drivers write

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
  std::uint64_t checksum = 0;  ///< sum of x + 3 y + polarity, to compare the readers
  double seconds = 0;          ///< wall clock
  double cpu_seconds = 0;      ///< the process's CPU time, all threads (robust to a loaded machine)
  long base_rss_kb = -1;       ///< RSS right before the read
  long peak_rss_kb = -1;       ///< peak RSS during the read
};

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Times `body` (which fills events and checksum) with the RSS peak reset before it.
ParseResult measure(const std::function<void(ParseResult&)>& body) {
  resetPeakRss();
  ParseResult r;
  r.base_rss_kb = procStatusKb("VmRSS");
  const double c0 = processCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  body(r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_seconds = processCpuSeconds() - c0;
  r.peak_rss_kb = procStatusKb("VmHWM");
  return r;
}

/// The recording's events through io::openDataset, in batches of the pipeline's default size.
ParseResult readThroughSource(const std::string& path) {
  return measure([&](ParseResult& r) {
    const std::unique_ptr<io::DatasetSource> src = io::openDataset(path);
    const std::unique_ptr<io::EventStream> s = src->openEvents(io::EventStreamOptions{});
    std::vector<Event> batch;
    while (s->next(batch)) {
      r.events += batch.size();
      for (const Event& e : batch) r.checksum += e.x + 3u * e.y + (e.polarity > 0);
    }
  });
}

ParseResult parseNaive(const std::string& path) {
  return measure([&](ParseResult& r) {
    std::ifstream f(path);
    double t;
    int x, y, p;
    while (f >> t >> x >> y >> p) {
      ++r.events;
      r.checksum += static_cast<std::uint64_t>(x + 3 * y + (p == 1));
    }
  });
}

/// Realistic DAVIS240-like stream: 1 M ev/s mean with bursts, 1 us time quantisation,
/// many simultaneous events, 45% ON. Deterministic from the seed; handed out in batches.
void forEachSyntheticBatch(std::uint64_t n, std::uint64_t seed,
                           const std::function<void(const std::vector<Event>&)>& sink) {
  std::mt19937_64 rng(seed);
  std::exponential_distribution<double> gap_us(1.0);
  std::uniform_int_distribution<int> ux(0, kWidth - 1), uy(0, kHeight - 1);
  std::bernoulli_distribution on(0.45);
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
      sink(batch);
      batch.clear();
    }
  }
  if (!batch.empty()) sink(batch);
}

/// Cuts a stream into messages of kMessageNs (by the first event's time) for `emit`.
class MessageSplitter {
 public:
  explicit MessageSplitter(std::function<void(const std::vector<Event>&)> emit) : emit_(std::move(emit)) {}
  void add(const std::vector<Event>& batch) {
    for (const Event& e : batch) {
      if (!msg_.empty() && e.t_ns - msg_.front().t_ns >= kMessageNs) flush();
      msg_.push_back(e);
    }
  }
  void flush() {
    if (!msg_.empty()) emit_(msg_);
    msg_.clear();
  }

 private:
  std::function<void(const std::vector<Event>&)> emit_;
  std::vector<Event> msg_;
};

void writeEcd(const std::string& dir, std::uint64_t n, std::uint64_t seed) {
  fs::create_directories(dir);
  io::EventWriter w((fs::path(dir) / "events.txt").string());
  forEachSyntheticBatch(n, seed, [&](const std::vector<Event>& b) { w.write(b); });
  w.close();
}

void writeBag(const std::string& path, std::uint64_t n, std::uint64_t seed, io::RosbagCompression c) {
  io::RosbagWriter w(path, false, c);
  MessageSplitter split([&](const std::vector<Event>& m) { w.writeEvents("/dvs/events", m.front().t_ns, kWidth, kHeight, m); });
  forEachSyntheticBatch(n, seed, [&](const std::vector<Event>& b) { split.add(b); });
  split.flush();
  w.close();
}

/// MVSEC layout (mvsec.h): davis/left/events, N x 4 float64 rows x y t(s) polarity(+-1),
/// chunked by 16384 rows, uncompressed, written one batch hyperslab at a time.
void writeMvsec(const std::string& path, std::uint64_t n, std::uint64_t seed) {
  const std::string partial = path + ".partial";
  const hid_t f = H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error(partial + ": cannot create the HDF5 file");
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hsize_t dims[2] = {n, 4}, chunk[2] = {std::min<hsize_t>(n, 16384), 4};
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 2, chunk);
  const hid_t ds = H5Dcreate2(f, "davis/left/events", H5T_IEEE_F64LE, space, lcpl, dcpl, H5P_DEFAULT);
  if (ds < 0) throw std::runtime_error(partial + ": cannot create davis/left/events");
  hsize_t row = 0;
  std::vector<double> rows;
  bool ok = true;
  forEachSyntheticBatch(n, seed, [&](const std::vector<Event>& b) {
    rows.clear();
    for (const Event& e : b)
      rows.insert(rows.end(), {double(e.x), double(e.y), 1e-9 * double(e.t_ns), double(e.polarity)});
    const hsize_t start[2] = {row, 0}, count[2] = {b.size(), 4};
    const hid_t mem = H5Screate_simple(2, count, nullptr);
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
    ok = ok && H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, rows.data()) >= 0;
    H5Sclose(mem);
    row += b.size();
  });
  H5Dclose(ds);
  H5Pclose(dcpl);
  H5Pclose(lcpl);
  H5Sclose(space);
  ok = H5Fclose(f) >= 0 && ok;
  if (!ok) throw std::runtime_error(partial + ": writing davis/left/events failed");
  fs::rename(partial, path);
}

/// AEDAT4 (aedat4.h): the magic, the IOHeader (LZ4, no data table, one EVTS stream 0 of
/// 240x180), then per message a packet: stream id, size, an LZ4 frame of the size-prefixed
/// EventPacket flatbuffer (16-byte events: int64 us, int16 x, int16 y, bool on, padding).
void writeAedat4(const std::string& path, std::uint64_t n, std::uint64_t seed) {
  const std::string partial = path + ".partial";
  std::ofstream out(partial, std::ios::binary);
  if (!out) throw std::runtime_error(partial + ": cannot create");
  auto put32 = [&](std::int32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
  const std::string xml =
      "<dv version=\"2.0\"><node name=\"outInfo\" path=\"/outInfo/\"><node name=\"0\" path=\"/outInfo/0/\">"
      "<attr key=\"compression\" type=\"string\">LZ4</attr>"
      "<attr key=\"originalOutputName\" type=\"string\">events</attr>"
      "<attr key=\"typeIdentifier\" type=\"string\">EVTS</attr>"
      "<node name=\"info\" path=\"/outInfo/0/info/\"><attr key=\"sizeX\" type=\"int\">240</attr>"
      "<attr key=\"sizeY\" type=\"int\">180</attr><attr key=\"source\" type=\"string\">gpeio bench-io</attr>"
      "<attr key=\"tsOffset\" type=\"long\">0</attr></node></node></node></dv>";
  flatbuffers::FlatBufferBuilder hb;
  hb.ForceDefaults(true);
  const auto info = hb.CreateString(xml);
  const auto h = hb.StartTable();
  hb.AddElement<std::int32_t>(4, 1, 0);    // compression: LZ4
  hb.AddElement<std::int64_t>(6, -1, 0);   // dataTablePosition: none
  hb.AddOffset(8, info);
  hb.Finish(flatbuffers::Offset<void>(hb.EndTable(h)), "IOHE");
  out.write("#!AER-DAT4.0\r\n", 14);
  put32(static_cast<std::int32_t>(hb.GetSize()));
  out.write(reinterpret_cast<const char*>(hb.GetBufferPointer()), static_cast<std::streamsize>(hb.GetSize()));

  struct alignas(8) Aedat4Event {
    std::int64_t t_us;
    std::int16_t x, y;
    std::uint8_t on, pad[3];
  };
  static_assert(sizeof(Aedat4Event) == 16, "AEDAT4 events are 16 bytes");
  std::vector<Aedat4Event> evs;
  std::vector<char> lz4;
  flatbuffers::FlatBufferBuilder b(1 << 20);
  MessageSplitter split([&](const std::vector<Event>& m) {
    evs.clear();
    for (const Event& e : m)
      evs.push_back({e.t_ns / 1000, static_cast<std::int16_t>(e.x), static_cast<std::int16_t>(e.y),
                     static_cast<std::uint8_t>(e.polarity > 0), {0, 0, 0}});
    b.Clear();
    const auto vec = b.CreateVectorOfStructs(evs.data(), evs.size());
    const auto t = b.StartTable();
    b.AddOffset(4, vec);
    b.FinishSizePrefixed(flatbuffers::Offset<void>(b.EndTable(t)), "EVTS");
    lz4.resize(LZ4F_compressFrameBound(b.GetSize(), nullptr));
    const std::size_t z = LZ4F_compressFrame(lz4.data(), lz4.size(), b.GetBufferPointer(), b.GetSize(), nullptr);
    if (LZ4F_isError(z)) throw std::runtime_error(partial + ": LZ4 compression failed");
    put32(0);
    put32(static_cast<std::int32_t>(z));
    out.write(lz4.data(), static_cast<std::streamsize>(z));
  });
  forEachSyntheticBatch(n, seed, [&](const std::vector<Event>& batch) { split.add(batch); });
  split.flush();
  out.close();
  if (!out) throw std::runtime_error(partial + ": write failed");
  fs::rename(partial, path);
}

/// One container of the bench: its name, its path in the size's folder, and its writer.
struct Container {
  const char* name;
  const char* file;
  std::function<void(const std::string&, std::uint64_t, std::uint64_t)> write;
};

std::vector<Container> containers() {
  return {
      {"ECD text", "ecd", writeEcd},
      {"ROS1 bag", "events.bag",
       [](const std::string& p, std::uint64_t n, std::uint64_t s) { writeBag(p, n, s, io::RosbagCompression::None); }},
      {"ROS1 bag lz4", "events_lz4.bag",
       [](const std::string& p, std::uint64_t n, std::uint64_t s) { writeBag(p, n, s, io::RosbagCompression::Lz4); }},
      {"MVSEC HDF5", "events.hdf5", writeMvsec},
      {"AEDAT4 lz4", "events.aedat4", writeAedat4},
  };
}

std::uint64_t bytesOf(const fs::path& p) {
  if (!fs::is_directory(p)) return fs::file_size(p);
  std::uint64_t sum = 0;
  for (const auto& e : fs::directory_iterator(p))
    if (e.is_regular_file()) sum += e.file_size();
  return sum;
}

void printRow(const char* name, const ParseResult& r, double mb, const ParseResult& text) {
  std::printf("| %-15s | %7.1f | %7.3f | %7.2f | %7.3f | %7.2f | %5.2fx | %5.1f -> %5.1f |\n", name, mb,
              r.seconds, r.events / r.seconds * 1e-6, r.cpu_seconds, r.events / r.cpu_seconds * 1e-6,
              text.cpu_seconds / r.cpu_seconds, r.base_rss_kb / 1024.0, r.peak_rss_kb / 1024.0);
}

}  // namespace

void registerBenchIo(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "bench-io", "Benchmark every event reader (ECD text, ROS1 bag, MVSEC HDF5, AEDAT4) on one synthetic stream");
  auto out = std::make_shared<std::string>();
  auto n = std::make_shared<std::uint64_t>(20000000);
  auto seed = std::make_shared<std::uint64_t>(1);
  auto force = std::make_shared<bool>(false);
  cmd->add_option("--out", *out, "Output directory for the synthetic files (must not exist unless --force)")
      ->required();
  cmd->add_option("--events", *n, "Events in the large files (the small ones have N/10)")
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
    std::printf("gpeio bench-io (%s): --events %llu --seed %llu; %dx%d synthetic stream, bag arrays and "
                "AEDAT4 packets of %lld ms, EventStream batches of %zu\n",
                sourceVersion(), static_cast<unsigned long long>(*n), static_cast<unsigned long long>(*seed),
                kWidth, kHeight, static_cast<long long>(kMessageNs / 1'000'000),
                io::EventStreamOptions{}.batch_size);
    if (!resetPeakRss()) std::printf("  (cannot reset peak RSS: figures are process peaks)\n");
    bool ok = true;
    for (const std::uint64_t size : {*n / 10, *n}) {
      const fs::path dir = fs::path(*out) / (std::to_string(size) + "_events");
      fs::remove_all(dir);  // only reached with --force, or in a directory made here
      fs::create_directories(dir);
      for (const Container& c : containers()) {
        const auto tw = std::chrono::steady_clock::now();
        c.write((dir / c.file).string(), size, *seed);
        const double wsec = std::chrono::duration<double>(std::chrono::steady_clock::now() - tw).count();
        std::printf("wrote %s: %llu events, %.1f MB in %.2f s\n", (dir / c.file).string().c_str(),
                    static_cast<unsigned long long>(size), bytesOf(dir / c.file) / 1e6, wsec);
      }
      std::printf("\n%llu events (cpu: the process's, all threads; ratio: text reader's cpu time / this reader's)\n\n",
                  static_cast<unsigned long long>(size));
      std::printf("| reader          |      MB |  wall s | M ev/s |   cpu s | M ev/s | ratio | RSS -> peak MB |\n");
      std::printf("|---|---|---|---|---|---|---|---|\n");
      const std::string ecd = (dir / "ecd").string();
      readThroughSource(ecd);  // warm the page cache so every reader reads from memory
      const ParseResult text = readThroughSource(ecd);
      printRow("ECD text", text, bytesOf(ecd) / 1e6, text);
      const ParseResult naive = parseNaive((dir / "ecd" / "events.txt").string());
      printRow("naive ifstream", naive, bytesOf(ecd) / 1e6, text);
      std::vector<std::pair<std::string, ParseResult>> all = {{"naive ifstream", naive}};
      for (const Container& c : containers()) {
        if (std::string(c.file) == "ecd") continue;
        const std::string p = (dir / c.file).string();
        readThroughSource(p);
        const ParseResult r = readThroughSource(p);
        printRow(c.name, r, bytesOf(p) / 1e6, text);
        all.emplace_back(c.name, r);
      }
      for (const auto& [name, r] : all)
        if (r.events != text.events || r.checksum != text.checksum) {
          std::printf("  MISMATCH: %s %llu events (checksum %llu), ECD text %llu (%llu)\n", name.c_str(),
                      static_cast<unsigned long long>(r.events), static_cast<unsigned long long>(r.checksum),
                      static_cast<unsigned long long>(text.events), static_cast<unsigned long long>(text.checksum));
          ok = false;
        }
      std::printf("\n");
    }
    result->exit_code = ok ? 0 : 1;
  });
}

}  // namespace gpeio::tools

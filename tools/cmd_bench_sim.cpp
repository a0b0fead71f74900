// gpeio bench-sim: real-time factor of the full simulator (render + events + frames + IMU +
// ground truth + ideal tracks) per shipped scene at 240x180 and 346x260 (the "fast" variant
// renders in a second thread ahead of the event generation, SimulationOptions::render_ahead).
// RTF = simulated seconds / wall seconds (>= 1 means faster than real time). The baseline
// measured in the same process is one log pass over an image of the same size (the events
// helper's benchmarkEventStep baseline), so "x baseline" is machine-independent. On a loaded
// machine wall time is inflated; "RTF (CPU)" divides by the process CPU time of the run
// instead (all threads; llvmpipe rasterises in the thread that renders, lp_num_threads = 0,
// unless --set renderer.lp_num_threads=N asks for rasteriser threads), the figure a quiet
// machine with one core would show. Further tables split the CPU per stage
// (thread CPU time, SimulationTimings::cpu) and the render loop's wall time per stage; --set
// moves e.g. a replay to its fast part (trajectory.start_s=50).
// --backend osmesa,cpu_planar runs every scene with each renderer back-end and adds a table
// of same-process ratios against the first (a back-end a scene does not support is an error
// for that scene, reported and skipped). --variants plain,fast runs each also as the plain
// reference (one thread, every virtual pixel shaded) and with the fast paths (render thread
// ahead, footprint stencil); --baseline BINARY first runs another gpeio's bench-sim with the
// same scenes and prints the before/after ratios; --write-dir also writes events.txt, the
// frame PNGs and imu.txt, so their formatting and encoding are in the per-stage CPU table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "commands.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/output_file.h"

#ifdef GPEIO_HAVE_SIMULATOR
#include "gpeio/sim/event_sim.h"
#include "gpeio/sim/simulator.h"
#endif

namespace gpeio::tools {

#ifdef GPEIO_HAVE_SIMULATOR
namespace {

/// The scene's camera rescaled to w x h (intrinsics scaled, distortion kept).
void resizeCamera(sim::SceneConfig* s, int w, int h) {
  CameraModel& c = s->calib.camera;
  const double sx = double(w) / c.width, sy = double(h) / c.height;
  c.fx *= sx;
  c.fy *= sy;
  c.cx = (c.cx + 0.5) * sx - 0.5;
  c.cy = (c.cy + 0.5) * sy - 0.5;
  c.width = w;
  c.height = h;
}

/// Thread CPU time (s) of the caller.
double threadCpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/// Writes events.txt and the frame PNGs into a folder, as `gpeio simulate` does.
class WriteSink final : public sim::SimulationSink {
 public:
  explicit WriteSink(const std::filesystem::path& dir)
      : dir_(dir), events_((dir / "events.txt").string()) {}
  void onEvents(const std::vector<Event>& ev) override { events_.write(ev); }
  void onFrame(const sim::ApsFrame& f) override {
    char name[64];
    std::snprintf(name, sizeof(name), "frame_%08zu.png", frames_++);
    sim::writeFramePng((dir_ / name).string(), f.image);
  }
  void close() { events_.close(); }

 private:
  std::filesystem::path dir_;
  io::EventWriter events_;
  std::size_t frames_ = 0;
};

/// One row of another gpeio's bench-sim table (--baseline).
struct BaselineRow {
  std::string scene, backend, resolution;
  double wall_s = 0, cpu_s = 0;
  std::uint64_t renders = 0, events = 0;
};

/// Cells of a markdown table row "| a | b |" (trimmed), empty if the line is not one.
std::vector<std::string> tableCells(const std::string& line) {
  std::vector<std::string> cells;
  if (line.size() < 2 || line[0] != '|') return cells;
  std::string cur;
  for (size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|') {
      const size_t a = cur.find_first_not_of(' '), b = cur.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cur.substr(a, b - a + 1));
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  return cells;
}

/// Runs `binary bench-sim ARGS` and parses its first table (scene, backend, resolution,
/// simulated s, wall s, RTF, CPU s, RTF (CPU), renders, renders/s, events, ...).
std::vector<BaselineRow> runBaseline(const std::string& binary, const std::string& args) {
  if (!std::filesystem::exists(binary))
    throw std::runtime_error("gpeio bench-sim: --baseline '" + binary + "' does not exist");
  const std::string cmd = "'" + binary + "' bench-sim " + args;
  std::cerr << "bench-sim: baseline: " << cmd << "\n";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw std::runtime_error("gpeio bench-sim: cannot start '" + cmd + "'");
  std::string text;
  char buf[4096];
  while (const size_t n = std::fread(buf, 1, sizeof(buf), pipe)) text.append(buf, n);
  const int rc = pclose(pipe);
  if (rc != 0)
    throw std::runtime_error("gpeio bench-sim: baseline '" + cmd + "' exited with status " +
                             std::to_string(rc));
  std::vector<BaselineRow> rows;
  std::istringstream is(text);
  std::string line;
  bool in_table = false;
  while (std::getline(is, line)) {
    const std::vector<std::string> c = tableCells(line);
    if (c.empty()) {
      if (in_table) break;  // the first table ended
      continue;
    }
    if (c[0] == "scene") {
      if (c.size() < 11 || c[3] != "simulated s" || c[6] != "CPU s" || c[10] != "events")
        throw std::runtime_error("gpeio bench-sim: baseline table header not understood: " + line);
      in_table = true;
      continue;
    }
    if (!in_table || c[0].rfind("---", 0) == 0 || c.size() < 11) continue;
    BaselineRow r;
    r.scene = c[0];
    r.backend = c[1];
    r.resolution = c[2];
    r.wall_s = std::stod(c[4]);
    r.cpu_s = std::stod(c[6]);
    r.renders = std::stoull(c[8]);
    r.events = std::stoull(c[10]);
    rows.push_back(r);
  }
  if (rows.empty()) throw std::runtime_error("gpeio bench-sim: baseline '" + cmd + "' printed no rows");
  return rows;
}

struct Row {
  std::string scene, backend, variant;
  int w = 0, h = 0;
  double sim_s = 0, wall_s = 0, render_wall_s = 0, rtf = 0;
  std::uint64_t events = 0, renders = 0;
  double ms_per_sample = 0, baseline_ms = 0;
  double cpu_s = 0;  ///< process CPU time of run() (all threads)
  double log_cpu_ms = 0;     ///< one log(eps + I) pass over the image, thread CPU ms
  double imu_write_cpu_s = 0;  ///< writing imu.txt (--write-dir)
  sim::SimulationTimings tm;
};

/// "240x180,346x260" -> sizes; throws on a malformed entry.
std::vector<std::pair<int, int>> parseSizes(const std::vector<std::string>& specs) {
  std::vector<std::pair<int, int>> out;
  for (const std::string& s : specs) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    std::istringstream is(s);
    if (!(is >> w >> x >> h) || x != 'x' || (is >> extra) || w < 8 || h < 8 || w > 4096 ||
        h > 4096) {
      throw std::runtime_error("gpeio bench-sim: bad --sizes entry '" + s + "' (want WxH)");
    }
    out.emplace_back(w, h);
  }
  return out;
}

struct BenchOptions {
  std::vector<std::string> scenes;    ///< scene names
  std::string scene_dir;              ///< folder of <name>.yaml
  double duration = 2.0;              ///< simulated s (0: scene / whole trajectory)
  std::string out;                    ///< markdown copy of the tables (must not exist)
  std::vector<std::string> sizes;     ///< WxH
  std::vector<std::string> sets;      ///< key=value overrides
  std::vector<std::string> backends;  ///< renderer back-ends, in order
  std::vector<std::string> variants;  ///< plain / fast
  std::string baseline;               ///< another gpeio binary to run first (empty: none)
  std::string write_dir;              ///< write events.txt, PNGs, imu.txt here (must not exist)
};

/// True if one of the --set overrides is `key=...`.
bool setsKey(const std::vector<std::string>& sets, const std::string& key) {
  for (const std::string& kv : sets)
    if (kv.rfind(key + "=", 0) == 0) return true;
  return false;
}

int runBench(const BenchOptions& o) {
  namespace fs = std::filesystem;
  const std::vector<std::string>& scenes = o.scenes;
  const std::string& scene_dir = o.scene_dir;
  const double duration = o.duration;
  const std::string& out = o.out;
  const std::vector<std::pair<int, int>> sizes = parseSizes(o.sizes);
  const std::vector<std::string>& sets = o.sets;
  const std::vector<std::string>& backends = o.backends;
  if (!out.empty() && fs::exists(out)) {
    std::cerr << "gpeio bench-sim: '" << out << "' exists; remove it first\n";
    return 2;
  }
  if (!o.write_dir.empty() && fs::exists(o.write_dir)) {
    std::cerr << "gpeio bench-sim: --write-dir '" << o.write_dir << "' exists; remove it first\n";
    return 2;
  }
  std::vector<BaselineRow> baseline;
  if (!o.baseline.empty()) {
    const auto join = [](const std::vector<std::string>& v) {
      std::string r;
      for (const std::string& x : v) r += (r.empty() ? "" : ",") + x;
      return r;
    };
    std::ostringstream args;
    args << "--scene-dir '" << scene_dir << "' --scenes " << join(scenes) << " --sizes "
         << join(o.sizes) << " --duration " << duration << " --backend " << join(backends);
    for (const std::string& kv : sets) args << " --set '" << kv << "'";
    baseline = runBaseline(o.baseline, args.str());
  }
  std::vector<Row> rows;
  sim::SceneLoadOptions load_opt;
  for (const std::string& kv : sets) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "gpeio bench-sim: --set expects key.path=value, got '" << kv << "'\n";
      return 2;
    }
    load_opt.overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  for (const std::string& name : scenes) {
    const std::string path = (fs::path(scene_dir) / (name + ".yaml")).string();
    sim::SceneConfig base;
    try {
      base = sim::loadScene(path, load_opt);
    } catch (const std::exception& e) {
      std::cerr << "gpeio bench-sim: skipping " << name << ": " << e.what() << "\n";
      continue;
    }
    for (const auto& [w, h] : sizes) {
      for (const std::string& backend : backends) {
      for (const std::string& variant : o.variants) {
      sim::SceneConfig s = base;
      resizeCamera(&s, w, h);
      // llvmpipe rasterises in the thread that renders, unless --set chooses a thread count
      if (!setsKey(sets, "renderer.lp_num_threads")) s.renderer.lp_num_threads = 0;
      s.renderer.backend = sim::rendererBackendFromName(backend);
      const bool plain = variant == "plain";
      if (plain) s.renderer.footprint_mask = false;  // the plain reference: every pixel shaded
      sim::Simulator simulator(s);
      sim::SimulationOptions opt;
      opt.duration_ns = duration > 0 ? fromSecondsChecked(duration, "--duration") : 0;  // 0: scene / whole run
      if (plain) opt.render_ahead = 0;
      std::unique_ptr<WriteSink> sink;
      fs::path dir;
      if (!o.write_dir.empty()) {
        dir = fs::path(o.write_dir) /
              (name + "_" + std::to_string(w) + "x" + std::to_string(h) + "_" + backend + "_" + variant);
        fs::create_directories(dir);
        sink = std::make_unique<WriteSink>(dir);
      }
      const std::clock_t cpu0 = std::clock();
      sim::SimulationOutput r;
      try {
        r = simulator.run(opt, sink.get());
        if (sink) sink->close();
      } catch (const std::exception& e) {
        std::cerr << "gpeio bench-sim: skipping " << name << " with backend " << backend << ": "
                  << e.what() << "\n";
        continue;
      }
      double imu_write_s = 0;
      if (sink) {
        const double u0 = threadCpuNow();
        io::writeEcdImu((dir / "imu.txt").string(), r.imu);
        imu_write_s = threadCpuNow() - u0;
      }
      const double cpu_s = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
      const sim::EventStepBenchmark eb = sim::benchmarkEventStep(w, h, 50, s.events);
      Row row;
      row.variant = variant;
      row.log_cpu_ms = eb.baseline_cpu_ms_per_sample;
      row.imu_write_cpu_s = imu_write_s;
      row.scene = name;
      row.backend = sim::rendererBackendName(r.renderer_backend);
      if (backend == "auto") row.backend = "auto: " + row.backend;
      row.w = w;
      row.h = h;
      row.sim_s = toSeconds(r.t1_ns - r.t0_ns);
      row.wall_s = r.wall_s;
      row.render_wall_s = r.render_wall_s;
      row.rtf = row.sim_s / r.wall_s;
      row.events = r.num_events;
      row.renders = r.num_renders;
      row.ms_per_sample = r.num_renders ? 1e3 * r.render_wall_s / r.num_renders : 0;
      row.baseline_ms = eb.baseline_ms_per_sample;
      row.tm = r.timings;
      row.cpu_s = cpu_s;
      rows.push_back(row);
      std::cerr << "bench-sim: " << name << " " << w << "x" << h << " " << row.backend << " "
                << variant << " done (" << std::fixed << std::setprecision(2) << r.wall_s
                << " s; " << r.renderer_info << ")\n";
      }
      }
    }
  }
  std::ostringstream t;
  t << "Simulator real-time factor per renderer (RTF = simulated s / wall s; RTF (CPU) = "
       "simulated s / process CPU s, all threads)\n\n";
  t << "| scene | backend | resolution | simulated s | wall s | RTF | CPU s | RTF (CPU) | renders | renders/s | "
       "events | Mev/s (sim) | ms/sample | x baseline | variant |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    t << "| " << r.scene << " | " << r.backend << " | " << r.w << "x" << r.h << " | " << std::fixed
      << std::setprecision(1) << r.sim_s << " | " << std::setprecision(2) << r.wall_s << " | "
      << r.rtf << " | " << r.cpu_s << " | " << (r.cpu_s > 0 ? r.sim_s / r.cpu_s : 0) << " | "
      << r.renders << " | " << std::setprecision(0)
      << r.renders / r.wall_s << " | " << r.events << " | " << std::setprecision(3)
      << r.events / r.sim_s * 1e-6 << " | " << std::setprecision(2) << r.ms_per_sample << " | "
      << std::setprecision(0) << (r.baseline_ms > 0 ? r.ms_per_sample / r.baseline_ms : 0)
      << " | " << r.variant << (r.tm.render_ahead ? " (2 threads)" : " (1 thread)") << " |\n";
  }
  // Where the CPU goes, per stage (thread CPU time; ms per event sample, and % of the process).
  t << "\n| scene | backend | resolution | variant | render | log-intensity | event generation | "
       "sampling | frames | IMU | ground truth | landmarks + tracks | renderer set-up | events.txt | "
       "frame PNGs | imu.txt | CPU s (stages / process) |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const sim::SimulationStageCpu& c = r.tm.cpu;
    const double n = r.renders > 0 ? double(r.renders) : 1.0;
    // the log pass alone (benchmarkEventStep's baseline) per sample, the rest of addSample
    const double log_s = std::min(c.events_s, r.log_cpu_ms * 1e-3 * n);
    const double stages[] = {c.render_s, log_s, c.events_s - log_s, c.sampling_s, c.frames_s,
                             c.imu_s, c.groundtruth_s, c.tracks_s, c.renderer_setup_s, c.sink_events_s,
                             c.sink_frames_s, r.imu_write_cpu_s};
    double sum = 0;
    for (double v : stages) sum += v;
    t << "| " << r.scene << " | " << r.backend << " | " << r.w << "x" << r.h << " | " << r.variant;
    for (double v : stages) {
      t << " | " << std::fixed << std::setprecision(3) << 1e3 * v / n << " ms ("
        << std::setprecision(1) << (r.cpu_s > 0 ? 100.0 * v / r.cpu_s : 0) << " %)";
    }
    t << " | " << std::setprecision(2) << sum << " / " << r.cpu_s << " |\n";
  }
  // The two sides of the render loop (render thread / event thread with render_ahead): the
  // larger bounds the wall time of the loop when each has a core of its own.
  t << "\n| scene | backend | resolution | variant | render side CPU ms/sample | event side CPU "
       "ms/sample | 2-core bound RTF (loop) |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const double n = r.renders > 0 ? double(r.renders) : 1.0;
    const double side = std::max(r.tm.render_side_cpu_s, r.tm.event_side_cpu_s);
    t << "| " << r.scene << " | " << r.backend << " | " << r.w << "x" << r.h << " | " << r.variant
      << " | " << std::fixed << std::setprecision(3) << 1e3 * r.tm.render_side_cpu_s / n << " | "
      << 1e3 * r.tm.event_side_cpu_s / n << " | " << std::setprecision(2)
      << (side > 0 ? r.sim_s / side : 0) << " |\n";
  }
  if (!baseline.empty()) {
    t << "\n| scene | backend | resolution | variant | baseline wall s | wall s | wall ratio | "
         "baseline RTF | RTF | baseline CPU s | CPU s | CPU ratio | baseline RTF (CPU) | RTF (CPU) | "
         "renders / events as baseline |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : rows) {
      const std::string res = std::to_string(r.w) + "x" + std::to_string(r.h);
      for (const BaselineRow& b : baseline) {
        if (b.scene != r.scene || b.backend != r.backend || b.resolution != res) continue;
        const auto ratio = [](double x, double y) { return y > 0 ? x / y : 0.0; };
        t << "| " << r.scene << " | " << r.backend << " | " << res << " | " << r.variant << " | "
          << std::fixed << std::setprecision(2) << b.wall_s << " | " << r.wall_s << " | "
          << std::setprecision(3) << ratio(b.wall_s, r.wall_s) << "x | " << std::setprecision(2)
          << ratio(r.sim_s, b.wall_s) << " | " << r.rtf << " | " << b.cpu_s << " | " << r.cpu_s
          << " | " << std::setprecision(3) << ratio(b.cpu_s, r.cpu_s) << "x | "
          << std::setprecision(2) << ratio(r.sim_s, b.cpu_s) << " | " << ratio(r.sim_s, r.cpu_s)
          << " | " << (b.renders == r.renders ? "yes" : "NO") << " / "
          << (b.events == r.events ? "yes" : "NO") << " |\n";
      }
    }
  }
  // Where the render-loop time goes (ms per event sample; frames and their renders apart).
  t << "\n| scene | backend | resolution | render ms | (draw | readback | remap) | events ms | "
       "sampling ms | frames ms/sample | other (2 threads: wait) ms | variant |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const double n = r.renders > 0 ? double(r.renders) : 1.0;
    const double k = 1e3 / n;
    // with two threads the stages overlap: "other" is then the event side's wait instead
    const double other = r.tm.render_ahead ? r.tm.wait_s
                                           : r.render_wall_s - r.tm.render_s - r.tm.events_s -
                                                 r.tm.sampling_s - r.tm.frames_s - r.tm.sink_s;
    t << "| " << r.scene << " | " << r.backend << " | " << r.w << "x" << r.h << " | " << std::fixed
      << std::setprecision(3) << r.tm.render_s * k << " | " << r.tm.draw_s * k << " | "
      << r.tm.readback_s * k << " | " << r.tm.remap_s * k << " | " << r.tm.events_s * k << " | "
      << r.tm.sampling_s * k << " | " << r.tm.frames_s * k << " | " << other * k << " | "
      << r.variant << " |\n";
  }
  // Same-process ratios against the first back-end of the list (same scene, size, variant)
  // and against the first variant (same scene, size, back-end).
  const auto ratioTable = [&](const std::string& what, const auto& label, const auto& same) {
    t << "\n| scene | resolution | " << what
      << " | wall ratio | CPU ratio | ms/sample ratio | render ms ratio | events ratio |\n"
      << "|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& b = rows[i];
      const Row* a = nullptr;
      for (size_t j = 0; j < i && !a; ++j)
        if (rows[j].scene == b.scene && rows[j].w == b.w && rows[j].h == b.h && same(rows[j], b))
          a = &rows[j];
      if (!a) continue;
      const auto ratio = [](double x, double y) { return y > 0 ? x / y : 0.0; };
      t << "| " << b.scene << " | " << b.w << "x" << b.h << " | " << label(b) << " vs "
        << label(*a) << " | " << std::fixed << std::setprecision(3) << ratio(a->wall_s, b.wall_s)
        << "x faster | " << ratio(a->cpu_s, b.cpu_s) << "x | "
        << ratio(a->ms_per_sample, b.ms_per_sample) << "x | "
        << ratio(a->tm.render_s / double(std::max<std::uint64_t>(1, a->renders)),
                 b.tm.render_s / double(std::max<std::uint64_t>(1, b.renders)))
        << "x | " << std::setprecision(5) << ratio(double(b.events), double(a->events))
        << " |\n";
    }
  };
  if (backends.size() > 1) {
    ratioTable("backend vs " + backends[0], [](const Row& r) { return r.backend + " " + r.variant; },
               [](const Row& a, const Row& b) { return a.variant == b.variant; });
  }
  if (o.variants.size() > 1) {
    ratioTable("variant vs " + o.variants[0], [](const Row& r) { return r.variant + " " + r.backend; },
               [](const Row& a, const Row& b) { return a.backend == b.backend; });
  }
  std::cout << t.str();
  if (!out.empty()) {
    io::OutputFile file(out);
    file.stream() << "# gpeio bench-sim (" << duration << " s per scene)\n\n"
                  << t.str();
    file.commit();
  }
  return rows.empty() ? 1 : 0;
}

}  // namespace
#endif

void registerBenchSim(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "bench-sim", "Real-time factor of the simulator per scene at 240x180 and 346x260");
  auto scenes = std::make_shared<std::vector<std::string>>(
      std::vector<std::string>{"shapes", "poster", "boxes", "room"});
  auto dir = std::make_shared<std::string>("scenes");
  auto duration = std::make_shared<double>(2.0);
  auto out = std::make_shared<std::string>();
  auto sizes = std::make_shared<std::vector<std::string>>(
      std::vector<std::string>{"240x180", "346x260"});
  auto sets = std::make_shared<std::vector<std::string>>();
  auto backends = std::make_shared<std::vector<std::string>>(std::vector<std::string>{"auto"});
  auto variants = std::make_shared<std::vector<std::string>>(std::vector<std::string>{"fast"});
  auto baseline = std::make_shared<std::string>();
  auto write_dir = std::make_shared<std::string>();
  cmd->add_option("--backend", *backends,
                  "Renderer back-ends to run, in order (auto, osmesa, cpu_planar; e.g. "
                  "osmesa,cpu_planar prints the ratio of each to the first, same process)")
      ->delimiter(',')
      ->check(CLI::IsMember({"auto", "osmesa", "cpu_planar"}));
  cmd->add_option("--variants", *variants,
                  "Code paths to run, in order: plain (one thread, every virtual pixel shaded: "
                  "the reference) and fast (render thread ahead, footprint stencil); e.g. "
                  "plain,fast prints the same-process ratio")
      ->delimiter(',')
      ->check(CLI::IsMember({"plain", "fast"}));
  cmd->add_option("--baseline", *baseline,
                  "Another gpeio binary: run its bench-sim with the same scenes, sizes, "
                  "duration, back-ends and --set first, and print the before/after ratios");
  cmd->add_option("--write-dir", *write_dir,
                  "Also write events.txt, the frame PNGs and imu.txt of every run under this "
                  "folder (must not exist), timed in the per-stage table");
  cmd->add_option("--sizes", *sizes, "Resolutions WxH (the scene camera is rescaled)")
      ->delimiter(',');
  cmd->add_option("--set", *sets,
                  "Override a key of every scene, e.g. --set trajectory.start_s=50 (repeatable)");
  cmd->add_option("--scenes", *scenes, "Scene names (files <scene-dir>/<name>.yaml)")->delimiter(',');
  cmd->add_option("--scene-dir", *dir, "Folder of the scene files");
  cmd->add_option("--duration", *duration,
                  "Simulated seconds per scene and resolution (0: the scene's duration_s, else "
                  "the whole trajectory)")
      ->check(finiteIn(0, 1e5));
  cmd->add_option("--out", *out, "Also write the table (markdown) to this file (must not exist)");
  cmd->callback([=] {
#ifdef GPEIO_HAVE_SIMULATOR
    try {
      BenchOptions o;
      o.scenes = *scenes;
      o.scene_dir = *dir;
      o.duration = *duration;
      o.out = *out;
      o.sizes = *sizes;
      o.sets = *sets;
      o.backends = *backends;
      o.variants = *variants;
      o.baseline = *baseline;
      o.write_dir = *write_dir;
      parseSizes(o.sizes);  // a malformed size fails before any baseline run
      result->exit_code = runBench(o);
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      result->exit_code = 2;
    }
#else
    std::cerr << "gpeio bench-sim: built without the simulator\n";
    result->exit_code = 2;
#endif
  });
}

}  // namespace gpeio::tools

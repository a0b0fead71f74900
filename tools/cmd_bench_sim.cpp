// gpeio bench-sim: real-time factor of the full simulator (render + events + frames + IMU +
// ground truth + ideal tracks) per shipped scene, single thread, at 240x180 and 346x260.
// RTF = simulated seconds / wall seconds (>= 1 means faster than real time). The baseline
// measured in the same process is one log pass over an image of the same size (the events
// helper's benchmarkEventStep baseline), so "x baseline" is machine-independent. On a loaded
// machine wall time is inflated; "RTF (CPU)" divides by the process CPU time of the run
// instead (all threads; llvmpipe rasterises in the calling thread, lp_num_threads = 0), the
// figure a quiet machine would show. A second table splits the render loop per stage (see
// SimulationTimings); --set moves e.g. a replay to its fast part (trajectory.start_s=50).
// --backend osmesa,cpu_planar runs every scene with each renderer back-end and adds a table
// of same-process ratios against the first (a back-end a scene does not support is an error
// for that scene, reported and skipped).
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "commands.h"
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

struct Row {
  std::string scene, backend;
  int w = 0, h = 0;
  double sim_s = 0, wall_s = 0, render_wall_s = 0, rtf = 0;
  std::uint64_t events = 0, renders = 0;
  double ms_per_sample = 0, baseline_ms = 0;
  double cpu_s = 0;  ///< process CPU time of run() (all threads)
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

int runBench(const std::vector<std::string>& scenes, const std::string& scene_dir, double duration,
             const std::string& out, const std::vector<std::pair<int, int>>& sizes,
             const std::vector<std::string>& sets, const std::vector<std::string>& backends) {
  namespace fs = std::filesystem;
  if (!out.empty() && fs::exists(out)) {
    std::cerr << "gpeio bench-sim: '" << out << "' exists; remove it first\n";
    return 2;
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
      sim::SceneConfig s = base;
      resizeCamera(&s, w, h);
      s.renderer.lp_num_threads = 0;  // single thread: llvmpipe rasterises in the caller
      s.renderer.backend = sim::rendererBackendFromName(backend);
      sim::Simulator simulator(s);
      sim::SimulationOptions opt;
      opt.duration_ns = duration > 0 ? fromSeconds(duration) : 0;  // 0: scene / whole run
      const std::clock_t cpu0 = std::clock();
      sim::SimulationOutput r;
      try {
        r = simulator.run(opt);
      } catch (const std::exception& e) {
        std::cerr << "gpeio bench-sim: skipping " << name << " with backend " << backend << ": "
                  << e.what() << "\n";
        continue;
      }
      const double cpu_s = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
      const sim::EventStepBenchmark eb = sim::benchmarkEventStep(w, h, 50, s.events);
      Row row;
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
      std::cerr << "bench-sim: " << name << " " << w << "x" << h << " " << row.backend << " done ("
                << std::fixed << std::setprecision(2) << r.wall_s << " s; " << r.renderer_info
                << ")\n";
      }
    }
  }
  std::ostringstream t;
  t << "| scene | backend | resolution | simulated s | wall s | RTF | CPU s | RTF (CPU) | renders | renders/s | "
       "events | Mev/s (sim) | ms/sample | x baseline |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    t << "| " << r.scene << " | " << r.backend << " | " << r.w << "x" << r.h << " | " << std::fixed
      << std::setprecision(1) << r.sim_s << " | " << std::setprecision(2) << r.wall_s << " | "
      << r.rtf << " | " << r.cpu_s << " | " << (r.cpu_s > 0 ? r.sim_s / r.cpu_s : 0) << " | "
      << r.renders << " | " << std::setprecision(0)
      << r.renders / r.wall_s << " | " << r.events << " | " << std::setprecision(3)
      << r.events / r.sim_s * 1e-6 << " | " << std::setprecision(2) << r.ms_per_sample << " | "
      << std::setprecision(0) << (r.baseline_ms > 0 ? r.ms_per_sample / r.baseline_ms : 0)
      << " |\n";
  }
  // Where the render-loop time goes (ms per event sample; frames and their renders apart).
  t << "\n| scene | backend | resolution | render ms | (draw | readback | remap) | events ms | "
       "sampling ms | frames ms/sample | other ms |\n"
    << "|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const double n = r.renders > 0 ? double(r.renders) : 1.0;
    const double k = 1e3 / n;
    const double other = r.render_wall_s - r.tm.render_s - r.tm.events_s - r.tm.sampling_s -
                         r.tm.frames_s - r.tm.sink_s;
    t << "| " << r.scene << " | " << r.backend << " | " << r.w << "x" << r.h << " | " << std::fixed
      << std::setprecision(3) << r.tm.render_s * k << " | " << r.tm.draw_s * k << " | "
      << r.tm.readback_s * k << " | " << r.tm.remap_s * k << " | " << r.tm.events_s * k << " | "
      << r.tm.sampling_s * k << " | " << r.tm.frames_s * k << " | " << other * k << " |\n";
  }
  // Same-process ratios against the first back-end of the list (same scene and size).
  if (backends.size() > 1) {
    t << "\n| scene | resolution | backend vs " << backends[0]
      << " | wall ratio | CPU ratio | ms/sample ratio | render ms ratio | events ratio |\n"
      << "|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& b = rows[i];
      const Row* a = nullptr;
      for (size_t j = 0; j < i; ++j)
        if (rows[j].scene == b.scene && rows[j].w == b.w && rows[j].h == b.h) {
          a = &rows[j];
          break;
        }
      if (!a) continue;
      const auto ratio = [](double x, double y) { return y > 0 ? x / y : 0.0; };
      t << "| " << b.scene << " | " << b.w << "x" << b.h << " | " << b.backend << " vs "
        << a->backend << " | " << std::fixed << std::setprecision(3) << ratio(a->wall_s, b.wall_s)
        << "x faster | " << ratio(a->cpu_s, b.cpu_s) << "x | "
        << ratio(a->ms_per_sample, b.ms_per_sample) << "x | "
        << ratio(a->tm.render_s / double(std::max<std::uint64_t>(1, a->renders)),
                 b.tm.render_s / double(std::max<std::uint64_t>(1, b.renders)))
        << "x | " << std::setprecision(5) << ratio(double(b.events), double(a->events))
        << " |\n";
    }
  }
  std::cout << t.str();
  if (!out.empty()) {
    io::OutputFile file(out);
    file.stream() << "# gpeio bench-sim (" << duration << " s per scene, single thread)\n\n"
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
  cmd->add_option("--backend", *backends,
                  "Renderer back-ends to run, in order (auto, osmesa, cpu_planar; e.g. "
                  "osmesa,cpu_planar prints the ratio of each to the first, same process)")
      ->delimiter(',')
      ->check(CLI::IsMember({"auto", "osmesa", "cpu_planar"}));
  cmd->add_option("--sizes", *sizes, "Resolutions WxH (the scene camera is rescaled)")
      ->delimiter(',');
  cmd->add_option("--set", *sets,
                  "Override a key of every scene, e.g. --set trajectory.start_s=50 (repeatable)");
  cmd->add_option("--scenes", *scenes, "Scene names (files <scene-dir>/<name>.yaml)")->delimiter(',');
  cmd->add_option("--scene-dir", *dir, "Folder of the scene files");
  cmd->add_option("--duration", *duration,
                  "Simulated seconds per scene and resolution (0: the scene's duration_s, else "
                  "the whole trajectory)");
  cmd->add_option("--out", *out, "Also write the table (markdown) to this file (must not exist)");
  cmd->callback([=] {
#ifdef GPEIO_HAVE_SIMULATOR
    try {
      result->exit_code =
          runBench(*scenes, *dir, *duration, *out, parseSizes(*sizes), *sets, *backends);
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

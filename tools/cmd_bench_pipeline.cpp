// gpeio bench-pipeline: the whole pipeline from events, this build against a baseline build,
// back to back on the same machine. On a simulated dataset (a ROS1 bag made once into the
// --data cache folder by `gpeio simulate --format bag`, the whole replay by default), each
// round runs `gpeio run --dataset BAG --calib BAG.camchain.yaml --imu-calib BAG.imu.yaml
// --method M` (the scene's calibration, written beside the bag) per twin with each build as a
// child process and prints the wall real-time factor, the CPU time per part (event reader, front-end,
// back-end and the rest: the process's CPU less the front-end's), the front-end's events per
// CPU-second and whether the two builds' outputs are byte-identical. Then, per build, the
// simulator's real-time factor per renderer (`gpeio bench-sim`) and the wall time of one
// Monte-Carlo run from events (`gpeio bench-montecarlo`), each the build's own command, so the
// figures come from the code of that build. Builds alternate their order per round so that a
// drifting machine load favours neither; the ratios are baseline / this build (> 1: faster).
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "bag_calib.h"
#include "bench_util.h"
#include "commands.h"
#include "gpeio/harness/study_exec.h"
#include "run_provenance.h"

namespace gpeio::tools {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct BenchPipelineOptions {
  std::string data, out, baseline, scene = "poster", scene_dir = "scenes";
  std::vector<std::string> methods{"ct-imu", "gp-imu"};
  std::vector<std::string> renderers{"osmesa", "cpu_planar"};
  double duration_s = 0;      ///< data seconds (0: the whole replay)
  double sim_duration_s = 5;  ///< simulated seconds of the renderer bench (0: skip it)
  double mc_duration_s = 10;  ///< seconds of the Monte-Carlo run (0: skip it)
  long long seed = 1;
  int rounds = 1;
  int frontend_threads = 0;  ///< tracker threads of the runs (0: each build's default)
};

/// A build under test: its binary and its label in the tables.
struct Build {
  std::string label, binary;
};

struct Child {
  double wall_s = 0, cpu_s = 0;
  std::string log;
};

/// Runs argv to completion (stdout and stderr into log); throws naming the command and its
/// log when it does not exit 0. The CPU time is this process's children's, so one at a time.
Child runOrThrow(const std::vector<std::string>& argv, const fs::path& log) {
  const double c0 = cpuSeconds(RUSAGE_CHILDREN);
  const study::ChildResult r = study::runChild(argv, log.string(), 7200, nullptr);
  Child c;
  c.cpu_s = cpuSeconds(RUSAGE_CHILDREN) - c0;
  c.wall_s = r.wall_s;
  c.log = log.string();
  if (!r.launch_error.empty() || r.exit_code != 0) {
    std::string cmd;
    for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
    throw std::runtime_error("bench-pipeline: '" + cmd + "' failed (" +
                             (r.launch_error.empty() ? "exit " + std::to_string(r.exit_code) +
                                                           (r.term_signal ? ", signal " + std::to_string(r.term_signal) : "")
                                                     : r.launch_error) +
                             "): " + study::lastLine(log.string()) + " (log: " + log.string() + ")");
  }
  return c;
}

/// The dataset of the bench in the cache folder, simulated by `binary` when it is missing.
fs::path ensureDataset(const BenchPipelineOptions& o, const std::string& binary) {
  std::ostringstream name;
  name << o.scene << "_";
  if (o.duration_s > 0)
    name << o.duration_s << "s";
  else
    name << "whole";
  name << "_seed" << o.seed << ".bag";
  const fs::path bag = fs::path(o.data) / name.str();
  if (fs::exists(bag)) return bag;
  fs::create_directories(o.data);
  const fs::path scene = fs::path(o.scene_dir) / (o.scene + ".yaml");
  if (!fs::exists(scene))
    throw std::runtime_error("bench-pipeline: scene file '" + scene.string() +
                             "' not found (--scene-dir, --scene)");
  std::vector<std::string> argv{binary, "simulate", "--scene", scene.string(), "--format", "bag",
                                "--out", bag.string(), "--seed", std::to_string(o.seed)};
  if (o.duration_s > 0) {
    std::ostringstream d;
    d << std::setprecision(17) << o.duration_s;
    argv.insert(argv.end(), {"--duration", d.str()});
  } else {
    argv.insert(argv.end(), {"--set", "duration_s=0"});  // the whole trajectory
  }
  std::cerr << "bench-pipeline: simulating " << bag.string() << " (once; reused after)\n";
  runOrThrow(argv, fs::path(o.out) / "simulate.log");
  return bag;
}

/// One `gpeio run` from events: the child's times and its run.json figures.
struct RunFigures {
  double wall_s = 0, cpu_s = 0, data_s = 0, reader_cpu_s = 0, frontend_cpu_s = 0, solves_s = 0;
  double workers_cpu_s = 0;  ///< tracker threads beside the front-end thread (0 if not recorded)
  double events = 0;
  int threads = 1;           ///< tracker threads of the run
  std::string source_version;
  fs::path dir;
  double rtf() const { return wall_s > 0 ? data_s / wall_s : 0; }
  /// Tracker CPU: the front-end's without the reader thread.
  double trackerCpu() const { return frontend_cpu_s - reader_cpu_s; }
  double backendCpu() const { return cpu_s - frontend_cpu_s; }
  double eventsPerTrackerCpu() const { return trackerCpu() > 0 ? events / trackerCpu() : 0; }
  /// Wall time the run would take on two idle cores, modelled from its CPU times: the
  /// busiest thread (front-end, one tracker worker, reader, back-end: the main thread, i.e.
  /// the CPU outside the front-end) or the whole CPU shared by two cores, whichever is longer.
  double twoCoreWall() const {
    const double fe_thread = frontend_cpu_s - reader_cpu_s - workers_cpu_s;
    const double worker = threads > 1 ? workers_cpu_s / (threads - 1) : 0;
    return std::max({fe_thread, worker, reader_cpu_s, backendCpu(), 0.5 * cpu_s});
  }
  double twoCoreRtf() const { return twoCoreWall() > 0 ? data_s / twoCoreWall() : 0; }
};

RunFigures runPipelineOnce(const BenchPipelineOptions& o, const Build& b, const fs::path& bag,
                           const std::string& method, const fs::path& dir) {
  std::vector<std::string> argv{b.binary, "run", "--dataset", bag.string(), "--method", method,
                                "--out", dir.string(), "--quiet"};
  // The scene's own T_b_c and IMU noise: without them a run on the bag takes T_b_c = identity
  // and the DAVIS noise densities, and CT-IMU loses vision in the fast seconds.
  const BagCalibFiles calib = bagCalibFiles(bag);
  if (fs::exists(calib.camchain)) argv.insert(argv.end(), {"--calib", calib.camchain});
  if (fs::exists(calib.imu)) argv.insert(argv.end(), {"--imu-calib", calib.imu});
  if (o.frontend_threads > 0)
    argv.insert(argv.end(), {"--frontend-threads", std::to_string(o.frontend_threads)});
  const Child c = runOrThrow(argv, dir.string() + ".log");
  json j;
  try {
    j = json::parse(std::ifstream(dir / "run.json"));
  } catch (const std::exception& e) {
    throw std::runtime_error("bench-pipeline: " + (dir / "run.json").string() + ": " + e.what());
  }
  RunFigures f;
  f.wall_s = c.wall_s;
  f.cpu_s = c.cpu_s;
  f.dir = dir;
  f.data_s = j.value("data_s", 0.0);
  f.reader_cpu_s = j.value("frontend_reader_cpu_s", 0.0);
  f.frontend_cpu_s = j.value("frontend_cpu_s", 0.0);
  f.solves_s = j.value("backend_s", 0.0);
  f.events = j.value("frontend_events", 0.0);
  f.workers_cpu_s = j.value("frontend_workers_cpu_s", 0.0);
  f.threads = j.value("frontend_threads", 1);
  f.source_version = j.value("source_version", std::string("?"));
  return f;
}

/// "identical" or the output files that differ between two runs.
std::string compareOutputs(const fs::path& a, const fs::path& b) {
  std::string diff;
  for (const char* f : {"trajectory.txt", "covariance.txt", "states.txt"})
    if (slurp(a / f) != slurp(b / f)) diff += std::string(" ") + f;
  return diff.empty() ? "identical" : "differ:" + diff;
}

/// Whether a table cell is a plain decimal number (no unit).
bool isNumber(const std::string& cell) {
  if (cell.empty()) return false;
  char* end = nullptr;
  std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size();
}

/// The columns of the rows of a markdown table in text whose first cell is `first`.
std::vector<std::vector<std::string>> tableRows(const std::string& text, const std::string& first) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| " + first + " |", 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream ls(line.substr(1));
    for (std::string cell; std::getline(ls, cell, '|');) {
      const auto a = cell.find_first_not_of(' '), z = cell.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, z - a + 1));
    }
    rows.push_back(cells);
  }
  return rows;
}

double ratio(double a, double b) { return b > 0 ? a / b : 0; }

std::string fmtSeconds(double s) {
  std::ostringstream os;
  os << s << " s";
  return os.str();
}

int runBench(const BenchPipelineOptions& o) {
  if (fs::exists(o.out)) {
    std::cerr << "gpeio bench-pipeline: '" << o.out << "' exists; give a new --out folder\n";
    return 2;
  }
  std::vector<Build> builds;
  if (!o.baseline.empty()) {
    const fs::path base = fs::absolute(o.baseline);
    if (!fs::is_regular_file(base)) {
      std::cerr << "gpeio bench-pipeline: --baseline '" << o.baseline << "' is not a file\n";
      return 2;
    }
    builds.push_back({"baseline", base.string()});
  }
  builds.push_back({"this build", fs::read_symlink("/proc/self/exe").string()});
  fs::create_directories(o.out);
  const fs::path bag = ensureDataset(o, builds.back().binary);

  std::cout << "gpeio bench-pipeline (" << sourceVersion() << "): dataset " << bag.string()
            << " (scene " << o.scene << ", " << (o.duration_s > 0 ? fmtSeconds(o.duration_s) : "whole replay")
            << ", seed " << o.seed << "), `gpeio run --dataset BAG --calib BAG.camchain.yaml "
               "--imu-calib BAG.imu.yaml --method M"
            << (o.frontend_threads > 0 ? " --frontend-threads " + std::to_string(o.frontend_threads) : "")
            << "` (each build's defaults otherwise), " << o.rounds << " round(s)";
  for (const Build& b : builds) std::cout << "; " << b.label << ": " << b.binary;
  std::cout << "\n\n| round | method | build | source | tracker threads | wall s | RTF (wall) | CPU s | "
               "reader CPU s | tracker CPU s | back-end + rest CPU s | back-end solves s | "
               "RTF on 2 idle cores (model) | front-end Mev/CPU-s | outputs vs baseline |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  // sums[method][build] over the rounds
  std::map<std::string, std::vector<RunFigures>> sums;
  bool all_identical = true;
  for (int k = 0; k < o.rounds; ++k) {
    for (const std::string& m : o.methods) {
      std::vector<RunFigures> f(builds.size());
      for (std::size_t j = 0; j < builds.size(); ++j) {
        const std::size_t w = k % 2 == 0 ? j : builds.size() - 1 - j;  // odd rounds: reversed
        const fs::path dir = fs::path(o.out) / ("run_" + m + "_" + std::to_string(w) + "_" + std::to_string(k));
        f[w] = runPipelineOnce(o, builds[w], bag, m, dir);
      }
      auto& s = sums[m];
      s.resize(builds.size());
      for (std::size_t w = 0; w < builds.size(); ++w) {
        const RunFigures& r = f[w];
        const std::string cmp = builds.size() > 1 && w > 0 ? compareOutputs(f[0].dir, r.dir) : "";
        if (!cmp.empty() && cmp != "identical") all_identical = false;
        std::cout << "| " << k << " | " << m << " | " << builds[w].label << " | " << r.source_version
                  << " | " << r.threads << " | " << std::fixed << std::setprecision(2) << r.wall_s
                  << " | " << std::setprecision(3) << r.rtf() << " | " << std::setprecision(2)
                  << r.cpu_s << " | " << r.reader_cpu_s << " | " << r.trackerCpu() << " | "
                  << r.backendCpu() << " | " << r.solves_s << " | " << std::setprecision(3)
                  << r.twoCoreRtf() << " | " << 1e-6 * r.eventsPerTrackerCpu() << " | " << cmp
                  << " |\n";
        s[w].wall_s += r.wall_s;
        s[w].cpu_s += r.cpu_s;
        s[w].data_s += r.data_s;
        s[w].reader_cpu_s += r.reader_cpu_s;
        s[w].frontend_cpu_s += r.frontend_cpu_s;
        s[w].solves_s += r.solves_s;
        s[w].events += r.events;
        s[w].workers_cpu_s += r.workers_cpu_s;
        s[w].threads = r.threads;
      }
    }
  }
  std::cout << "\nMeans over the rounds";
  if (builds.size() > 1) std::cout << " and ratios baseline / this build (> 1: this build is faster)";
  std::cout << ":\n\n| method | build | RTF (wall) | RTF on 2 idle cores (model) | RTF (CPU) | front-end Mev/CPU-s |";
  if (builds.size() > 1)
    std::cout << " wall ratio | model ratio | CPU ratio | reader CPU ratio | tracker CPU ratio | "
                 "back-end + rest CPU ratio |";
  std::cout << "\n|---|---|---|---|---|---|" << (builds.size() > 1 ? "---|---|---|---|---|---|" : "") << "\n";
  for (const std::string& m : o.methods) {
    const auto& s = sums[m];
    for (std::size_t w = 0; w < builds.size(); ++w) {
      std::cout << "| " << m << " | " << builds[w].label << " | " << std::fixed << std::setprecision(3)
                << s[w].rtf() << " | " << s[w].twoCoreRtf() << " | " << ratio(s[w].data_s, s[w].cpu_s) << " | "
                << 1e-6 * s[w].eventsPerTrackerCpu() << " |";
      if (builds.size() > 1) {
        if (w == 0) {
          std::cout << " | | | | | |";
        } else {
          std::cout << " " << ratio(s[0].wall_s, s[w].wall_s) << " | "
                    << ratio(s[0].twoCoreWall(), s[w].twoCoreWall()) << " | " << ratio(s[0].cpu_s, s[w].cpu_s)
                    << " | " << ratio(s[0].reader_cpu_s, s[w].reader_cpu_s) << " | "
                    << ratio(s[0].trackerCpu(), s[w].trackerCpu()) << " | "
                    << ratio(s[0].backendCpu(), s[w].backendCpu()) << " |";
        }
      }
      std::cout << "\n";
    }
  }
  if (builds.size() > 1)
    std::cout << "\noutputs (trajectory, covariance, states): "
              << (all_identical ? "identical" : "NOT identical") << "\n";

  if (o.sim_duration_s > 0) {
    std::ostringstream d;
    d << o.sim_duration_s;
    std::cout << "\nSimulator (`gpeio bench-sim --scenes " << o.scene << " --sizes 240x180 --duration "
              << d.str() << "`, bench-sim's default threads), per renderer:\n\n"
              << "| build | renderer | RTF (wall) | RTF (CPU) |\n|---|---|---|---|\n";
    for (std::size_t w = 0; w < builds.size(); ++w) {
      std::string list;
      for (const auto& r : o.renderers) list += (list.empty() ? "" : ",") + r;
      const fs::path log = fs::path(o.out) / ("bench_sim_" + std::to_string(w) + ".log");
      runOrThrow({builds[w].binary, "bench-sim", "--scenes", o.scene, "--scene-dir", o.scene_dir,
                  "--sizes", "240x180", "--duration", d.str(), "--backend", list},
                 log);
      // columns: scene, backend, resolution, simulated s, wall s, RTF, CPU s, RTF (CPU), ...
      // (the later tables of bench-sim start alike but have no number in columns 3 and 5)
      for (const auto& row : tableRows(slurp(log), o.scene))
        if (row.size() >= 14 && row[2] == "240x180" && isNumber(row[3]) && isNumber(row[5]))
          std::cout << "| " << builds[w].label << " | " << row[1] << " | " << row[5] << " | " << row[7] << " |\n";
    }
  }
  if (o.mc_duration_s > 0) {
    std::ostringstream d;
    d << o.mc_duration_s;
    std::cout << "\nOne Monte-Carlo run from events (`gpeio bench-montecarlo --scene " << o.scene
              << " --duration " << d.str() << " --method gp-imu`, simulate + run + eval):\n\n";
    for (std::size_t w = 0; w < builds.size(); ++w) {
      const fs::path log = fs::path(o.out) / ("bench_montecarlo_" + std::to_string(w) + ".log");
      runOrThrow({builds[w].binary, "bench-montecarlo", "--scene", o.scene, "--duration", d.str(),
                  "--method", "gp-imu", "--out", (fs::path(o.out) / ("mc_" + std::to_string(w))).string()},
                 log);
      std::istringstream in(slurp(log));
      for (std::string line; std::getline(in, line);)
        if (line.rfind("wall: ", 0) == 0) std::cout << "- " << builds[w].label << ": " << line << "\n";
    }
  }
  return all_identical ? 0 : 1;
}

}  // namespace

void registerBenchPipeline(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto o = std::make_shared<BenchPipelineOptions>();
  auto* cmd = app.add_subcommand(
      "bench-pipeline",
      "Whole pipeline from events per twin (real-time factor, CPU per part), the simulator per "
      "renderer and one Monte-Carlo run, this build against --baseline, back to back");
  cmd->add_option("--data", o->data,
                  "Cache folder of the simulated dataset (made once when missing, reused after)")
      ->required();
  cmd->add_option("--out", o->out, "Folder for the runs and logs (must not exist)")->required();
  cmd->add_option("--baseline", o->baseline,
                  "Another gpeio binary measured the same way, back to back (ratios, identical outputs)");
  cmd->add_option("--scene", o->scene, "Scene name (<scene-dir>/<name>.yaml)")->capture_default_str();
  cmd->add_option("--scene-dir", o->scene_dir, "Folder of the scene files")->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Seconds of data (0: the whole replay)")
      ->check(finiteIn(0, 1e5))->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the simulated dataset")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--methods", o->methods, "Twins, in order")
      ->delimiter(',')->check(CLI::IsMember({"ct-imu", "gp-imu"}))->capture_default_str();
  cmd->add_option("--renderers", o->renderers, "Renderer back-ends of the simulator bench")
      ->delimiter(',')->check(CLI::IsMember({"auto", "osmesa", "cpu_planar"}))->capture_default_str();
  cmd->add_option("--rounds", o->rounds, "Rounds of the pipeline runs (builds alternate order)")
      ->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--frontend-threads", o->frontend_threads,
                  "Front-end tracker threads of the runs (0: each build's default)")
      ->check(CLI::Range(0, 64))->capture_default_str();
  cmd->add_option("--sim-duration", o->sim_duration_s, "Simulated seconds of the renderer bench (0: skip it)")
      ->check(finiteIn(0, 1e5))->capture_default_str();
  cmd->add_option("--mc-duration", o->mc_duration_s, "Seconds of the Monte-Carlo run (0: skip it)")
      ->check(finiteIn(0, 1e5))->capture_default_str();
  cmd->callback([o, result] {
    try {
      result->exit_code = runBench(*o);
    } catch (const std::exception& e) {
      std::cerr << "gpeio " << e.what() << "\n";
      result->exit_code = 2;
    }
  });
}

}  // namespace gpeio::tools

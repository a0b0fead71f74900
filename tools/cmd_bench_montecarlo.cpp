// gpeio bench-montecarlo: the wall time of one Monte-Carlo run from events (simulate + run +
// eval, as `gpeio montecarlo` executes it) both ways, back to back in this process: today's
// child processes over the text dataset (execution: processes) and one child with the events
// and frames in memory (execution: in_process). Prints the source version, the configuration,
// each round's wall and CPU time (the children's and this process's; with the steps' wall
// times and run.json's front-end, event-reader and back-end times), their ratio, and whether
// the two runs' outputs are identical (trajectory.txt and covariance.txt byte for byte, the
// metrics but the real-time factor equal). Rounds alternate the order so that a machine's
// load drifting over time does not favour one way.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench_util.h"
#include "commands.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/harness/montecarlo.h"
#include "gpeio/harness/study_exec.h"
#include "run_provenance.h"

namespace gpeio::tools {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct BenchMcOptions {
  std::string scene = "poster", out, method = "gp-imu";
  double duration_s = 10;
  long long seed = 1;
  int rounds = 1;
};

struct Measured {
  double wall_s = 0, cpu_s = 0;
  json row;
  fs::path run_dir;
};

/// One study of one run in its own folder; the exit code must be 0.
Measured runOnce(const BenchMcOptions& o, const std::string& scene_dir, const std::string& mode,
                 const fs::path& dir) {
  const fs::path study = dir.string() + ".yaml";
  std::ostringstream y;
  y << std::setprecision(17) << "name: bench_" << mode << "\nscenes: [" << o.scene
    << "]\nduration_s: " << o.duration_s << "\nmethods: [" << o.method << "]\nseeds: [" << o.seed
    << "]\ninput: events\nexecution: " << mode << "\ntimeout_s: 3600\n";
  io::writeTextFile(study.string(), y.str());
  harness::StudyRunOptions so;
  so.study = study.string();
  so.out = dir.string();
  so.default_scene_dir = scene_dir;
  so.jobs = 1;
  Measured m;
  const double cpu0 = cpuSeconds(RUSAGE_CHILDREN) + cpuSeconds(RUSAGE_SELF);
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = harness::runStudy(so);
  m.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.cpu_s = cpuSeconds(RUSAGE_CHILDREN) + cpuSeconds(RUSAGE_SELF) - cpu0;
  const auto rows = study::readResults((dir / "results.jsonl").string(), false);
  if (rc != 0 || rows.size() != 1 || rows[0].value("status", "") != "ok")
    throw std::runtime_error("bench-montecarlo: the " + mode + " run in " + dir.string() +
                             " did not finish ok (exit " + std::to_string(rc) + "; see its logs)");
  m.row = rows[0];
  m.run_dir = dir / m.row.value("run_dir", "");
  return m;
}

/// "identical" or what differs between the two runs' outputs.
std::string compareRuns(const Measured& a, const Measured& b) {
  std::string diff;
  for (const char* f : {"trajectory.txt", "covariance.txt", "states.txt"}) {
    if (slurp(a.run_dir / "run" / f) != slurp(b.run_dir / "run" / f)) diff += std::string(" ") + f;
  }
  json ma = a.row.value("metrics", json::object()), mb = b.row.value("metrics", json::object());
  ma.erase("realtime_factor");  // a wall-time ratio
  mb.erase("realtime_factor");
  if (ma != mb) diff += " metrics";
  return diff.empty() ? "identical" : "differ:" + diff;
}

int runBench(const BenchMcOptions& o, const std::string& scene_dir) {
  if (fs::exists(o.out)) {
    std::cerr << "gpeio bench-montecarlo: '" << o.out << "' exists; give a new --out folder\n";
    return 2;
  }
  fs::create_directories(o.out);
  std::cout << "gpeio bench-montecarlo (" << sourceVersion() << "): scene " << o.scene << ", "
            << o.duration_s << " s, seed " << o.seed << ", " << o.method
            << ", input events, 1 job, " << o.rounds << " round(s)\n"
            << "| round | way | wall s | CPU s | steps (wall s) | front-end CPU s | event reader CPU s "
               "| back-end solves s | outputs |\n|---|---|---|---|---|---|---|---|---|\n";
  double wall[2] = {0, 0}, cpu[2] = {0, 0};
  const char* modes[2] = {"processes", "in_process"};
  bool same = true;
  for (int k = 0; k < o.rounds; ++k) {
    Measured m[2];
    for (int j = 0; j < 2; ++j) {
      const int w = k % 2 == 0 ? j : 1 - j;  // odd rounds run in_process first
      m[w] = runOnce(o, scene_dir, modes[w], fs::path(o.out) / (std::string(modes[w]) + "_" + std::to_string(k)));
    }
    const std::string cmp = compareRuns(m[0], m[1]);
    same = same && cmp == "identical";
    for (int w = 0; w < 2; ++w) {
      wall[w] += m[w].wall_s;
      cpu[w] += m[w].cpu_s;
      std::ostringstream steps;
      steps << std::fixed << std::setprecision(2);
      const json step_rows = m[w].row.value("steps", json::object());
      for (const auto& [name, st] : step_rows.items())
        if (name != "eval") steps << (steps.tellp() > 0 ? ", " : "") << name << " " << st.value("wall_s", 0.0);
      json rj;
      try {
        rj = json::parse(std::ifstream(m[w].run_dir / "run" / "run.json"));
      } catch (const std::exception&) {
        rj = json::object();
      }
      std::cout << "| " << k << " | " << modes[w] << " | " << std::fixed << std::setprecision(2)
                << m[w].wall_s << " | " << m[w].cpu_s << " | " << steps.str() << " | "
                << rj.value("frontend_cpu_s", 0.0) << " | " << rj.value("frontend_reader_cpu_s", 0.0)
                << " | " << rj.value("backend_s", 0.0) << " | " << (w == 1 ? cmp : "") << " |\n";
    }
  }
  std::cout << std::fixed << std::setprecision(2) << "wall: processes " << wall[0] / o.rounds
            << " s, in_process " << wall[1] / o.rounds << " s per run: " << wall[0] / wall[1]
            << "x faster in process\nCPU: processes " << cpu[0] / o.rounds << " s, in_process "
            << cpu[1] / o.rounds << " s per run: ratio " << cpu[0] / cpu[1] << "\n"
            << "outputs: " << (same ? "identical" : "NOT identical") << "\n";
  return same ? 0 : 1;
}

}  // namespace

void registerBenchMontecarlo(CLI::App& app, std::shared_ptr<CommandResult> result,
                             const std::string& scene_dir) {
  auto o = std::make_shared<BenchMcOptions>();
  auto* cmd = app.add_subcommand(
      "bench-montecarlo",
      "Wall time of one Monte-Carlo run from events, text dataset against in memory");
  cmd->add_option("--out", o->out, "Folder for the two studies (must not exist)")->required();
  cmd->add_option("--scene", o->scene, "Scene name (scenes/<name>.yaml)")->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Simulated seconds")
      ->check(finiteIn(0, 1e5, true))->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--method", o->method, "ct-imu or gp-imu")->capture_default_str();
  cmd->add_option("--rounds", o->rounds, "Rounds (each: both ways, alternating order)")
      ->check(CLI::Range(1, 100))->capture_default_str();
  cmd->callback([o, result, scene_dir] { result->exit_code = runBench(*o, scene_dir); });
}

}  // namespace gpeio::tools

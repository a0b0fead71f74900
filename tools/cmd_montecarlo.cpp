// gpeio montecarlo: the options of a study run; the harness library (gpeio::harness,
// tools/harness/README.md) expands and executes it. Also `gpeio simulate-run` (not listed in
// --help), the one child process of a run with execution: in_process: `gpeio simulate`'s
// options, then `-- run ...` with `gpeio run`'s, the events and frames in memory. And
// `gpeio bench-montecarlo` (its scene folder is this one's default).
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "gpeio/harness/montecarlo.h"
#if defined(GPEIO_HAVE_SIMULATOR) && GPEIO_HAVE_PIPELINE
#include "gpeio/harness/simulated_dataset.h"
#endif

namespace gpeio::tools {

/// `gpeio bench-montecarlo` (cmd_bench_montecarlo.cpp), registered with montecarlo.
void registerBenchMontecarlo(CLI::App& app, std::shared_ptr<CommandResult> result,
                             const std::string& scene_dir);

namespace {

#if defined(GPEIO_HAVE_SIMULATOR) && GPEIO_HAVE_PIPELINE
/// Simulates into `out` and runs `gpeio run` with run_args ("run", its options) on it, the
/// events and frames handed over in memory.
int simulateRun(const harness::SimulatedDatasetConfig& c, const std::string& out,
                const std::vector<std::string>& run_args) {
  if (run_args.empty() || run_args.front() != "run") {
    std::cerr << "gpeio simulate-run: expected `-- run --dataset " << out
              << " ...` after the simulation options\n";
    return 2;
  }
  harness::bindDataset(out, harness::simulateDataset(c, out));
  CLI::App app{"gpeio"};
  app.require_subcommand(1);
  auto result = std::make_shared<CommandResult>();
  registerRun(app, result);
  std::vector<std::string> args(run_args.rbegin(), run_args.rend());  // CLI11: reversed
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return result->exit_code;
}
#endif

void registerSimulateRun(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand("simulate-run", "Simulate and run in one process (a study's run)");
  cmd->group("");  // internal: gpeio montecarlo's child process
#if defined(GPEIO_HAVE_SIMULATOR) && GPEIO_HAVE_PIPELINE
  auto c = std::make_shared<harness::SimulatedDatasetConfig>();
  auto out = std::make_shared<std::string>();
  auto no_render = std::make_shared<bool>(false);
  auto run_args = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--scene", c->scene_path, "Scene file")->required();
  cmd->add_option("--out", *out, "Dataset folder (must not exist)")->required();
  cmd->add_option("--duration", c->duration_s, "Simulated seconds")->check(finiteIn(0, 1e5, true));
  cmd->add_option("--seed", c->seed, "Master seed")->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", c->sets, "Scene override section.key=value (repeatable)");
  cmd->add_flag("--no-render", *no_render, "No events or frames (the run reads ideal tracks)");
  cmd->add_option("run_args", *run_args, "-- run OPTIONS: the `gpeio run` of the dataset");
  cmd->callback([=] {
    c->render = !*no_render;
    result->exit_code = simulateRun(*c, *out, *run_args);
  });
#else
  cmd->callback([result] {
    std::cerr << "gpeio simulate-run: built without the simulator or the pipeline\n";
    result->exit_code = 2;
  });
#endif
}

}  // namespace

void registerMontecarlo(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto o = std::make_shared<harness::StudyRunOptions>();
#ifdef GPEIO_SOURCE_DIR
  o->default_scene_dir = std::string(GPEIO_SOURCE_DIR) + "/scenes";
#else
  o->default_scene_dir = (std::filesystem::path(__FILE__).parent_path().parent_path() / "scenes").string();
#endif
  auto* cmd = app.add_subcommand(
      "montecarlo", "Run a Monte-Carlo study (simulate -> run -> eval per run, in parallel, resumable)");
  cmd->add_option("--study", o->study, "Study file (YAML, see reports/studies/README.md)")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Study output folder (rerun the same command to resume)")->required();
  cmd->add_option("--jobs,-j", o->jobs, "Parallel runs (default: hardware cores)")->check(finiteIn(1, 1024));
  cmd->add_option("--shard", o->shard, "Run only shard I of N (0-based I, runs with index % N == I)");
  cmd->add_option("--max-runs", o->max_runs, "Start at most this many runs, then stop (exit 3)")
      ->check(finiteIn(0, 1e15));
  cmd->add_option("--run-exe", o->run_exe,
                  "Executable for the `run` step (default: this gpeio); called as EXE run ...");
  cmd->add_flag("--list", o->list, "Print the (sharded) run list and exit");
  cmd->add_flag("--force", o->force, "Discard existing results in --out and start over");
  cmd->add_flag("--reeval", o->reeval,
                "Repeat only the eval step of the finished runs in --out and rewrite the results");
  cmd->callback([o, result] { result->exit_code = harness::runStudy(*o); });
  registerSimulateRun(app, result);
  registerBenchMontecarlo(app, result, o->default_scene_dir);
}

}  // namespace gpeio::tools

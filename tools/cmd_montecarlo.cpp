// gpeio montecarlo: the options of a study run; the harness library (gpeio::harness,
// tools/harness/README.md) expands and executes it.
#include <filesystem>

#include "commands.h"
#include "gpeio/harness/montecarlo.h"

namespace gpeio::tools {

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
}

}  // namespace gpeio::tools

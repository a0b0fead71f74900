// gpeio table1: the paper's Table I on the real sequences a user has downloaded into one
// folder; the harness library (gpeio/harness/table1.h, tools/harness/README.md "Table I")
// locates, runs, evaluates and writes the table. This file only parses the options.
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/harness/table1.h"

namespace gpeio::tools {

void registerTable1(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto o = std::make_shared<harness::Table1Options>();
#ifdef GPEIO_SOURCE_DIR
  const std::string src = GPEIO_SOURCE_DIR;
#else
  const std::string src = std::filesystem::path(__FILE__).parent_path().parent_path().string();
#endif
  o->source_dir = src;
  o->calib_dir = src + "/estimator/core/calib";
  o->published = src + "/tools/harness/data/table1_published.csv";
  auto* cmd = app.add_subcommand(
      "table1", "The paper's Table I: both twins from events on the Table-I sequences in a folder, "
                "beside the published figures");
  cmd->add_option("--data", o->data_dir,
                  "Folder holding the sequences as the datasets publish them (ECD: NAME.bag or the "
                  "unzipped NAME/ folder; MVSEC: NAME_data.hdf5 + NAME_gt.hdf5 or the two bags)")
      ->required();
  cmd->add_option("--out", o->out,
                  "Output folder: NAME/TWIN/ runs, table1.md, table1.csv, manifest.json")
      ->required();
  cmd->add_option("--jobs,-j", o->jobs, "Runs at a time (1)")->check(CLI::Range(1, 64));
  cmd->add_option("--twins", o->twins, "ct-imu,gp-imu (default both)")->delimiter(',');
  cmd->add_option("--sequences", o->sequences,
                  "Only these Table-I sequences (comma-separated; default all eight)")
      ->delimiter(',');
  cmd->add_option("--timeout", o->timeout_s, "Seconds per run before it is stopped (0: none)")
      ->check(finiteIn(0, 1e7));
  cmd->add_option("--diverge-threshold", o->diverge_threshold_m,
                  "Position RMS [m] above which a run is marked diverged (10)")
      ->check(finiteIn(0, 1e6, true));
  cmd->add_option("--calib-dir", o->calib_dir,
                  "The shipped calibrations (ecd_davis240c*.yaml, mvsec_indoor_flying_left.yaml)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--published", o->published, "The published figures (table1_published.csv)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--run-exe", o->run_exe,
                  "Executable of the run step (default: this gpeio); called as EXE run ...");
  cmd->add_flag("--force", o->force, "Replace an existing table in --out");
  cmd->callback([o, result, cmd] {
    o->command_line = {"gpeio", "table1"};  // the options as given, for the manifest
    for (const CLI::Option* opt : cmd->get_options()) {
      if (opt->count() == 0 || opt->get_name() == "--help") continue;
      o->command_line.push_back(opt->get_name());
      if (opt->get_type_size() != 0)
        for (const std::string& v : opt->results()) o->command_line.push_back(v);
    }
    try {
      result->exit_code = harness::runTable1(*o);
    } catch (const io::OutputError&) {
      throw;  // main: exit 74 naming the file
    } catch (const std::exception& e) {
      std::cerr << "gpeio table1: " << e.what() << "\n";
      result->exit_code = 2;
    }
  });
}

}  // namespace gpeio::tools

// gpeio report: report.md + PNG plots for one run folder (from `gpeio run`, or a montecarlo
// runs/<id> folder) or a whole study folder (from `gpeio montecarlo` / `gpeio merge`).
// The harness library (report_data.h) gathers the data with gpeio::eval (aligned per-pose errors, 3-sigma bounds from
// the covariance, NEES, Monte-Carlo NEES over seeds) into CSV files plus manifest.json; the
// plots and report.md are drawn by reports/report/gpeio_report.py (matplotlib, Agg), run with
// /usr/bin/python3 (override: --python, --generator).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gpeio/core/io/output_file.h"
#include "run_provenance.h"
#include "gpeio/harness/report_data.h"
#include "gpeio/harness/study_exec.h"

#if GPEIO_HAVE_EVAL
#include "gpeio/eval/evaluate.h"
#endif

namespace gpeio::tools {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct ReportOptions {
  std::string dir, out, generator, python = "/usr/bin/python3", align = "posyaw-first";
  bool force = false;
};

fs::path sourceDir() {
#ifdef GPEIO_SOURCE_DIR
  return fs::path(GPEIO_SOURCE_DIR);
#else
  return fs::path(__FILE__).parent_path().parent_path();
#endif
}

int runReport(const ReportOptions& o) {
#if !GPEIO_HAVE_EVAL
  std::cerr << "gpeio report: this build has no gpeio::eval library\n";
  return 2;
#else
  const fs::path dir(o.dir);
  const fs::path out = o.out.empty() ? dir / "report" : fs::path(o.out);
  if (fs::exists(out / "report.md") && !o.force) {
    std::cerr << "gpeio report: '" << (out / "report.md").string()
              << "' exists; pass --force to overwrite\n";
    return 2;
  }
  const fs::path gen = o.generator.empty() ? sourceDir() / "reports/report/gpeio_report.py"
                                           : fs::path(o.generator);
  if (!fs::is_regular_file(gen)) {
    std::cerr << "gpeio report: generator '" << gen.string() << "' not found (use --generator)\n";
    return 2;
  }
  eval::AlignMethod align;
  try {
    align = eval::parseAlignMethod(o.align);
  } catch (const std::exception& e) {
    std::cerr << "gpeio report: --align: " << e.what() << "\n";
    return 2;
  }
  fs::create_directories(out);
  json manifest = {{"format", "gpeio report manifest v1"}, {"source", fs::absolute(dir).string()},
                   {"align", eval::toString(align)}, {"source_version", sourceVersion()}};
  if (fs::exists(dir / "study.json")) {
    manifest["mode"] = "study";
    manifest.update(harness::studySection(dir, out, align));
  } else if (fs::exists(dir / "run.json") || fs::exists(dir / "run" / "run.json")) {
    manifest["mode"] = "run";
    const fs::path rd = fs::exists(dir / "run.json") ? dir : dir / "run";
    manifest["examples"] = json::array({harness::runSection(rd, out, "run", align)});
  } else {
    std::cerr << "gpeio report: '" << o.dir << "' is neither a run folder (run.json) nor a "
              << "study folder (study.json)\n";
    return 2;
  }
  // Every path in the manifest is relative to the report folder (README.md, "Reports").
  harness::relativePaths(&manifest, out);
  const fs::path mpath = out / "manifest.json";
  study::writeFileAtomic(mpath.string(), manifest.dump(2) + "\n");
  const std::string cmd = "'" + o.python + "' '" + gen.string() + "' '" + mpath.string() + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "gpeio report: generator failed (" << cmd << ", status " << rc << ")\n";
    return 1;
  }
  std::cout << "gpeio report: " << (out / "report.md").string() << "\n";
  return 0;
#endif
}

}  // namespace

void registerReport(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto o = std::make_shared<ReportOptions>();
  auto* cmd = app.add_subcommand(
      "report", "report.md + PNG plots for a run folder (gpeio run) or a study folder (montecarlo)");
  cmd->add_option("dir", o->dir, "Run folder (run.json) or study folder (study.json)")
      ->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->out, "Report folder (default: DIR/report)");
  cmd->add_option("--generator", o->generator,
                  "Plot generator script (default: <source>/reports/report/gpeio_report.py)");
  cmd->add_option("--python", o->python, "Python with matplotlib")->capture_default_str();
  cmd->add_option("--align", o->align,
                  "Alignment of the per-run plots and the NEES: posyaw-first (the first pose's "
                  "yaw and position, the estimator's gauge, so errors and sigmas agree) or "
                  "posyaw|se3|sim3|none|se3-first (fitted on the first 5 s); the accuracy table "
                  "keeps the study's eval (SE(3), the paper's protocol)")
      ->capture_default_str();
  cmd->add_flag("--force", o->force, "Overwrite an existing report.md");
  cmd->callback([o, result] { result->exit_code = runReport(*o); });
}

}  // namespace gpeio::tools

// Child processes and the results file of gpeio montecarlo / merge / report.
#pragma once

#include <atomic>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace gpeio::tools::study {

struct ChildResult {
  int exit_code = -1;      ///< exit status, or -1 when killed by a signal
  int term_signal = 0;     ///< signal that ended it (0: exited)
  bool timed_out = false;  ///< killed after timeout_s
  bool cancelled = false;  ///< killed because *cancel became true
  std::string launch_error;  ///< fork/exec/log-file failure (exit_code stays -1)
  double wall_s = 0;
};

/// Runs argv[0] with argv (no shell) in its own process group, stdout+stderr appended to
/// log_path. Polls every 20 ms; on timeout or *cancel the group gets SIGTERM, then SIGKILL
/// after 3 s; if this process is killed the child gets SIGKILL (PR_SET_PDEATHSIG). Safe to
/// call from several threads at once.
ChildResult runChild(const std::vector<std::string>& argv, const std::string& log_path,
                     double timeout_s, const std::atomic<bool>* cancel);

/// The path of the running executable (/proc/self/exe), which the harness starts as its steps.
std::string selfExe();

/// The ground-truth file of a dataset folder for evaluation: groundtruth_full.txt (the
/// simulator's: the same poses plus velocities, which give the Hermite association) when it
/// exists, else groundtruth.txt.
std::string datasetGroundTruth(const std::string& dataset_dir);

/// Last non-empty line of a text file (for failure reasons), at most max_chars.
std::string lastLine(const std::string& path, std::size_t max_chars = 300);

/// Reads DIR/results.jsonl rows. A line that is not valid JSON (a write cut by a crash) is
/// dropped with a warning on stderr; with repair the file is rewritten without it.
std::vector<nlohmann::json> readResults(const std::string& path, bool repair);
/// Appends one row as a single line and flushes it to disk; throws io::OutputError naming
/// the file when it cannot (the file is left as it was before the append).
void appendResult(const std::string& path, const nlohmann::json& row);
/// Rewrites path (via path.partial + rename) with rows (sorted by "index") as JSON lines.
void writeResultsJsonl(const std::string& path, std::vector<nlohmann::json> rows);
/// results.csv: fixed columns, one column per parameter, metrics (rows sorted by "index").
void writeResultsCsv(const std::string& path, std::vector<nlohmann::json> rows);

/// Writes text to path atomically (path.partial + rename, io::writeTextFile); throws
/// io::OutputError naming the file on failure.
void writeFileAtomic(const std::string& path, const std::string& text);

}  // namespace gpeio::tools::study

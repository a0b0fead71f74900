// Child processes, the job pool and the results file of gpeio montecarlo / table1 / merge /
// report.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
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

/// Runs a sequence of jobs k = 0, 1, ... on worker threads, `jobs` at a time, with one cancel
/// flag: cancel(), a job that throws, or SIGINT / SIGTERM while run() has its handlers installed
/// (one pool at a time per process handles signals). gpeio table1 and gpeio montecarlo run
/// their child processes through it (runChild(..., pool.cancelFlag())).
class JobPool {
 public:
  struct Hooks {
    /// Under the pool's lock before job k starts, k in increasing order; false: no more jobs
    /// start (the running ones finish). Null: every job starts.
    std::function<bool(std::size_t k)> start;
    /// Job k, outside the lock, at most `jobs` at once. An exception cancels the pool and
    /// run() rethrows the first one once every worker has stopped.
    std::function<void(std::size_t k)> work;
    /// Under the lock once work(k) has returned, in order of completion: one job's results
    /// and progress at a time. Null: nothing.
    std::function<void(std::size_t k)> done;
  };
  /// jobs: workers (at least 1); handle_signals: SIGINT / SIGTERM cancel while run() runs.
  explicit JobPool(int jobs, bool handle_signals = true);
  /// Runs jobs 0..n-1 until all have run, start() said no or the pool is cancelled; returns
  /// once every started job has finished: true when cancelled. The old signal handlers are
  /// restored before it returns.
  bool run(std::size_t n, const Hooks& hooks);
  void cancel() { cancel_.store(true); }
  bool cancelled() const { return cancel_.load(); }
  /// The flag for runChild: the children stop when the pool is cancelled.
  const std::atomic<bool>* cancelFlag() const { return &cancel_; }
  /// Progress, consistent when read inside start() / done(): jobs started, running, finished.
  std::size_t started() const { return started_; }
  std::size_t running() const { return running_; }
  std::size_t finished() const { return finished_; }
  /// Seconds since run() began.
  double elapsedSeconds() const;

 private:
  int jobs_;
  bool handle_signals_;
  std::atomic<bool> cancel_{false};
  std::size_t started_ = 0, running_ = 0, finished_ = 0;
  std::chrono::steady_clock::time_point t0_;
};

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

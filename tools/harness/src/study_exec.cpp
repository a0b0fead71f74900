// Child processes, the job pool and results files (see study_exec.h).
#include "gpeio/harness/study_exec.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <exception>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "gpeio/core/io/output_file.h"

namespace gpeio::tools::study {

using json = nlohmann::json;

ChildResult runChild(const std::vector<std::string>& argv, const std::string& log_path,
                     double timeout_s, const std::atomic<bool>* cancel) {
  ChildResult res;
  const auto t0 = std::chrono::steady_clock::now();
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    res.launch_error = log_path + ": cannot open log file: " + std::strerror(errno);
    return res;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    res.launch_error = std::string("fork failed: ") + std::strerror(errno);
    ::close(fd);
    return res;
  }
  if (pid == 0) {  // child: only async-signal-safe calls until exec
    ::setpgid(0, 0);
    // the parent (the forking thread, which waits for us) dying unexpectedly (SIGKILL) takes
    // the child along instead of leaving it running outside the terminal's process group
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    const int nul = ::open("/dev/null", O_RDONLY);
    if (nul >= 0) ::dup2(nul, 0);
    ::execv(args[0], args.data());
    const char msg[] = "gpeio montecarlo: exec failed\n";
    [[maybe_unused]] ssize_t w = ::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so the group exists before we may signal it
  ::close(fd);
  int status = 0;
  bool term_sent = false;
  std::chrono::steady_clock::time_point term_at;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) {
      res.launch_error = std::string("waitpid failed: ") + std::strerror(errno);
      return res;
    }
    const auto now = std::chrono::steady_clock::now();
    const double el = std::chrono::duration<double>(now - t0).count();
    if (!term_sent && (el > timeout_s || (cancel && cancel->load()))) {
      res.timed_out = el > timeout_s;
      res.cancelled = !res.timed_out;
      ::kill(-pid, SIGTERM);
      term_sent = true;
      term_at = now;
    } else if (term_sent && std::chrono::duration<double>(now - term_at).count() > 3.0) {
      ::kill(-pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (term_sent) ::kill(-pid, SIGKILL);  // grandchildren left in the group
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (WIFEXITED(status)) res.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) res.term_signal = WTERMSIG(status);
  return res;
}

namespace {
// The flag of the pool whose run() handles signals (null when none does).
std::atomic<std::atomic<bool>*> g_signal_pool{nullptr};
static_assert(std::atomic<std::atomic<bool>*>::is_always_lock_free &&
                  std::atomic<bool>::is_always_lock_free,
              "the signal handler may only touch lock-free atomics");
extern "C" void onPoolSignal(int) {
  if (std::atomic<bool>* f = g_signal_pool.load()) f->store(true);
}

/// Installs the SIGINT / SIGTERM handlers for one pool's flag; the destructor puts the old
/// ones back.
class PoolSignals {
 public:
  PoolSignals(bool on, std::atomic<bool>* flag) : on_(on) {
    if (!on_) return;
    std::atomic<bool>* none = nullptr;
    if (!g_signal_pool.compare_exchange_strong(none, flag))
      throw std::logic_error("JobPool: another pool already handles SIGINT / SIGTERM");
    struct sigaction sa {};
    sa.sa_handler = onPoolSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~PoolSignals() {
    if (!on_) return;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    g_signal_pool.store(nullptr);
  }
  PoolSignals(const PoolSignals&) = delete;
  PoolSignals& operator=(const PoolSignals&) = delete;

 private:
  bool on_;
  struct sigaction old_int_ {}, old_term_{};
};
}  // namespace

JobPool::JobPool(int jobs, bool handle_signals)
    : jobs_(std::max(1, jobs)),
      handle_signals_(handle_signals),
      t0_(std::chrono::steady_clock::now()) {}

double JobPool::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

bool JobPool::run(std::size_t n, const Hooks& hooks) {
  cancel_ = false;
  started_ = running_ = finished_ = 0;
  t0_ = std::chrono::steady_clock::now();
  const PoolSignals signals(handle_signals_, &cancel_);
  std::mutex mu;
  std::size_t next = 0;
  bool no_more = false;
  std::exception_ptr error;
  // Under mu: the first exception of any hook is kept and stops the pool.
  const auto fail = [&] {
    if (!error) error = std::current_exception();
    cancel_ = true;
  };
  const auto worker = [&] {
    for (;;) {
      std::size_t k;
      {
        std::lock_guard<std::mutex> lk(mu);
        if (cancel_ || no_more || next >= n) return;
        try {
          if (hooks.start && !hooks.start(next)) {
            no_more = true;
            return;
          }
        } catch (...) {
          fail();
          return;
        }
        k = next++;
        ++started_;
        ++running_;
      }
      try {
        hooks.work(k);
      } catch (...) {
        std::lock_guard<std::mutex> lk(mu);
        --running_;
        fail();
        return;
      }
      std::lock_guard<std::mutex> lk(mu);
      --running_;
      ++finished_;
      try {
        if (hooks.done) hooks.done(k);
      } catch (...) {
        fail();
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < jobs_; ++k) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return cancel_;
}

std::string selfExe() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/proc/self/exe") : p.string();
}

std::string datasetGroundTruth(const std::string& dataset_dir) {
  const std::filesystem::path d(dataset_dir);
  const auto full = d / "groundtruth_full.txt";
  return (std::filesystem::exists(full) ? full : d / "groundtruth.txt").string();
}

std::string lastLine(const std::string& path, std::size_t max_chars) {
  std::ifstream f(path);
  std::string line, last;
  while (std::getline(f, line)) {
    const auto p = line.find_last_not_of(" \t\r");
    if (p == std::string::npos) continue;
    // progress bars redraw with \r: keep the last segment
    const auto cr = line.rfind('\r', p);
    last = line.substr(cr == std::string::npos ? 0 : cr + 1, p + 1);
  }
  if (last.size() > max_chars) last = last.substr(0, max_chars) + "...";
  return last;
}

std::vector<json> readResults(const std::string& path, bool repair) {
  std::vector<json> rows;
  std::ifstream f(path);
  if (!f) return rows;
  std::string line;
  int lineno = 0;
  bool dropped = false;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      json j = json::parse(line);
      if (!j.is_object() || !j.contains("id") || !j.contains("index")) {
        throw std::runtime_error("not a result row");
      }
      rows.push_back(std::move(j));
    } catch (const std::exception& e) {
      std::cerr << path << ":" << lineno << ": dropping an unreadable result row ("
                << e.what() << "); that run will be redone\n";
      dropped = true;
    }
  }
  f.close();
  if (dropped && repair) {
    std::string text;
    for (const auto& r : rows) text += r.dump() + "\n";
    writeFileAtomic(path, text);
  }
  return rows;
}

void appendResult(const std::string& path, const json& row) {
  io::OutputFile f(path, io::OutputFile::Mode::Append);  // a failed append is cut back off
  f.write(row.dump() + "\n");
  f.commit();
}

void writeFileAtomic(const std::string& path, const std::string& text) {
  io::writeTextFile(path, text);
}

namespace {

void sortRows(std::vector<json>* rows) {
  std::stable_sort(rows->begin(), rows->end(), [](const json& a, const json& b) {
    return a["index"].get<long long>() < b["index"].get<long long>();
  });
}

std::string csvCell(const json& v) {
  std::string s;
  if (v.is_null()) return "";
  if (v.is_string()) s = v.get<std::string>();
  else s = v.dump();
  if (s.find_first_of(",\"\n") != std::string::npos) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return q + "\"";
  }
  return s;
}

}  // namespace

void writeResultsJsonl(const std::string& path, std::vector<json> rows) {
  sortRows(&rows);
  std::string text;
  for (const auto& r : rows) text += r.dump() + "\n";
  writeFileAtomic(path, text);
}

void writeResultsCsv(const std::string& path, std::vector<json> rows) {
  sortRows(&rows);
  std::vector<std::string> params;
  for (const auto& r : rows) {
    if (!r.contains("params")) continue;
    for (const auto& [k, v] : r["params"].items()) {
      if (std::find(params.begin(), params.end(), k) == params.end()) params.push_back(k);
    }
  }
  const std::vector<std::string> head = {"index", "id", "scene", "method", "seed", "input",
                                         "duration_s"};
  const std::vector<std::string> metrics = {
      "trans_rmse_m", "trans_mean_pct", "trans_rmse_pct", "rot_rmse_deg", "ate_rmse_m",
      "path_length_m", "nees_pos", "nees_ori", "nees_pose", "realtime_factor", "run_failures"};
  std::ostringstream o;
  for (const auto& h : head) o << h << ",";
  for (const auto& p : params) o << csvCell(p) << ",";
  o << "status,reason";
  for (const auto& m : metrics) o << "," << m;
  o << ",wall_s\n";
  for (const auto& r : rows) {
    for (const auto& h : head) o << csvCell(r.value(h, json())) << ",";
    for (const auto& p : params) {
      o << (r.contains("params") && r["params"].contains(p) ? csvCell(r["params"][p]) : "") << ",";
    }
    o << csvCell(r.value("status", json())) << "," << csvCell(r.value("reason", json()));
    const json m = r.value("metrics", json::object());
    for (const auto& k : metrics) o << "," << csvCell(m.value(k, json()));
    o << "," << csvCell(r.value("wall_s", json())) << "\n";
  }
  writeFileAtomic(path, o.str());
}

}  // namespace gpeio::tools::study

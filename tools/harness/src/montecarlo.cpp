// The study runner of gpeio montecarlo (see montecarlo.h): expand a study file (study_plan.h,
// reports/studies/README.md) into a deterministic run list and execute every run as isolated
// child processes of this executable (simulate -> run, or one simulate-run with execution:
// in_process; then the eval step in-process with gpeio::eval), N runs at a time. One JSON row
// per finished run is appended to
// DIR/results.jsonl; rerunning the same command resumes (runs with a row are skipped, partial
// run folders are redone). Ctrl-C / SIGTERM stop the children; the results file stays valid.
// An output that cannot be written (a full disk: a results.jsonl append, a run folder file, or
// a step exiting 74) stops the study with a message naming the file and exit 74; that run gets
// no row, so rerunning the same command redoes it.
// --reeval repeats only the eval step of the finished runs (after a change of the evaluation;
// the estimates are not recomputed) and rewrites results.jsonl / results.csv.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <thread>

#include "gpeio/core/io/output_file.h"
#include "run_provenance.h"
#include "gpeio/harness/montecarlo.h"
#include "gpeio/harness/study_exec.h"
#include "gpeio/harness/study_plan.h"

#if GPEIO_HAVE_EVAL
#include "gpeio/eval/evaluate.h"
#endif

namespace gpeio::harness {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace tools::study;
using tools::sourceVersion;

constexpr int kExitOutputError = 74;  // EX_IOERR: gpeio's exit code for an unwritable output
/// A step (child process) that exited kExitOutputError: stops the study like io::OutputError.
struct StepOutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using McOptions = StudyRunOptions;

std::string fmtDuration(double s) {
  char b[32];
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  return b;
}

/// `git describe --always --dirty` of the checkout holding dir at run time ("unknown" outside
/// git): the tree the study file came from, which may differ from the binary's source_version.
std::string treeVersion(const fs::path& dir) {
  std::string quoted = "'";
  for (char c : dir.string()) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  FILE* p = ::popen(("git -C " + quoted + " describe --always --dirty 2>/dev/null").c_str(), "r");
  if (!p) return "unknown";
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return rc == 0 && !out.empty() ? out : "unknown";
}

/// Hash of a file's bytes (16 hex digits, the study hash's FNV-1a), "" if unreadable.
std::string fileHash(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "";
  std::ostringstream ss;
  ss << f.rdbuf();
  return hex(fnv1a64(ss.str()), 16);
}

json specJson(const RunSpec& r) {
  json p = json::object();
  for (const Param& q : r.swept) p[q.name] = q.value;
  return {{"index", r.index},   {"id", r.id},         {"scene", r.scene},
          {"scene_path", r.scene_path}, {"method", r.method}, {"seed", r.seed},
          {"input", r.input},   {"init", r.init},     {"duration_s", r.duration_s},
          {"params", p},        {"simulate_sets", r.simulate_sets}, {"run_sets", r.run_sets}};
}

double jnum(const json& j, std::initializer_list<const char*> path) {
  const json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return NAN;
    p = &(*p)[k];
  }
  return p->is_number() ? p->get<double>() : NAN;
}

json numOrNull(double v) { return std::isfinite(v) ? json(v) : json(); }

/// The eval step in-process (same definitions and defaults as `gpeio eval`: SE(3) alignment on
/// the first 5 s, interpolated association (Hermite with groundtruth_full.txt), NEES with the
/// covariance file). Saves one process
/// start per run; errors go to eval.log like a child's would.
ChildResult evalInProcess(const fs::path& gt, const fs::path& est, const fs::path& cov,
                          const fs::path& json_out, const fs::path& log) {
  ChildResult c;
  const auto t0 = std::chrono::steady_clock::now();
#if GPEIO_HAVE_EVAL
  try {
    const eval::GroundTruthTrajectory g = eval::readGroundTruthFile(gt.string());
    const auto e = eval::readPoseFile(est.string());
    std::vector<eval::StampedCovariance> cv;
    const bool has_cov = fs::exists(cov);
    if (has_cov) cv = eval::readCovarianceFile(cov.string());
    const eval::EvalResult r = eval::evaluate(g.poses, e, eval::EvalConfig{},
                                              has_cov ? &cv : nullptr, g.ratesOrNull());
    auto j = json::parse(eval::toJson(r, false));
    j["estimate_file"] = est.string();
    j["ground_truth_file"] = gt.string();
    if (has_cov) j["covariance_file"] = cov.string();
    writeFileAtomic(json_out.string(), j.dump(2) + "\n");
    io::writeTextFile(log.string(), eval::toText(r));
    c.exit_code = 0;
  } catch (const io::OutputError&) {
    throw;  // the study stops (a full disk), the run is not recorded as failed
  } catch (const std::exception& ex) {
    io::writeTextFile(log.string(), std::string("gpeio eval: error: ") + ex.what() + "\n");
    c.exit_code = 1;
  }
#else
  (void)gt, (void)est, (void)cov, (void)json_out;
  io::writeTextFile(log.string(), "gpeio eval: this build has no gpeio::eval library\n");
  c.exit_code = 2;
#endif
  c.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

class Runner {
 public:
  Runner(const McOptions& o, const Study& s, std::string hash, fs::path dir)
      : o_(o), s_(s), hash_(std::move(hash)), dir_(std::move(dir)), exe_(selfExe()),
        run_exe_(o.run_exe.empty() ? exe_ : fs::absolute(o.run_exe).string()) {}

  /// The eval step of run folder rd (in-process, writes rd/eval.json and rd/eval.log), against
  /// datasetGroundTruth (groundtruth_full.txt: the Hermite association).
  static ChildResult evalStep(const fs::path& rd) {
    const fs::path ro = rd / "run";
    return evalInProcess(datasetGroundTruth((rd / "dataset").string()), ro / "trajectory.txt",
                         ro / "covariance.txt", rd / "eval.json", rd / "eval.log");
  }

  /// Metrics of a run whose steps all succeeded, from its eval.json and run/run.json; marks
  /// the run failed (unreadable eval.json) or diverged (position RMSE above the threshold).
  json finishMetrics(const fs::path& rd, std::string* status_p, std::string* failed_step_p,
                     std::string* reason_p) const {
    json e, rj;
    try {
      e = json::parse(std::ifstream(rd / "eval.json"));
    } catch (const std::exception& ex) {
      *status_p = "failed", *failed_step_p = "eval", *reason_p = std::string("eval.json: ") + ex.what();
    }
    if (fs::exists(rd / "run" / "run.json")) {
      try {
        rj = json::parse(std::ifstream(rd / "run" / "run.json"));
      } catch (const std::exception&) {
      }
    }
    const double rmse = jnum(e, {"windowed", "trans_m", "rmse"});
    const json metrics = {
        {"trans_rmse_m", numOrNull(rmse)},
        {"trans_mean_pct", numOrNull(jnum(e, {"windowed", "trans_mean_pct_of_length"}))},
        {"trans_rmse_pct", numOrNull(jnum(e, {"windowed", "trans_rmse_pct_of_length"}))},
        {"rot_rmse_deg", numOrNull(jnum(e, {"windowed", "rot_deg", "rmse"}))},
        {"ate_rmse_m", numOrNull(jnum(e, {"ate_all_se3", "trans_m", "rmse"}))},
        {"path_length_m", numOrNull(jnum(e, {"path_length_m"}))},
        {"nees_pos", numOrNull(jnum(e, {"nees", "mean_pos"}))},
        {"nees_ori", numOrNull(jnum(e, {"nees", "mean_ori"}))},
        {"nees_pose", numOrNull(jnum(e, {"nees", "mean_pose"}))},
        {"realtime_factor", numOrNull(jnum(rj, {"realtime_factor"}))},
        {"run_failures", numOrNull(jnum(rj, {"failures"}))}};
    if (*status_p == "ok" && !(rmse <= s_.diverge_threshold_m)) {
      *status_p = "diverged";
      *failed_step_p = "eval";
      *reason_p = std::isfinite(rmse) ? "position RMSE " + std::to_string(rmse) +
                                            " m > diverge_threshold_m " +
                                            std::to_string(s_.diverge_threshold_m)
                                      : "position RMSE is not finite";
    }
    return metrics;
  }

  /// The eval step again on a finished run (row from results.jsonl): runs whose simulate and
  /// run steps succeeded get fresh metrics and status; false if the run folder is gone.
  bool reevaluate(json* row) const {
    const std::string st = row->value("status", "");
    const bool run_succeeded =
        st == "ok" || st == "diverged" || (st == "failed" && row->value("failed_step", "") == "eval");
    if (!run_succeeded) return true;  // simulate or run failed: nothing to evaluate
    const fs::path rd = dir_ / row->value("run_dir", "");
    if (!fs::exists(rd / "run" / "trajectory.txt")) return false;
    const ChildResult c = evalStep(rd);
    std::string status = "ok", failed_step, reason;
    json metrics = json::object();
    if (c.exit_code != 0) {
      status = "failed", failed_step = "eval";
      reason = "eval exit " + std::to_string(c.exit_code) + ": " + lastLine((rd / "eval.log").string());
    } else {
      metrics = finishMetrics(rd, &status, &failed_step, &reason);
    }
    (*row)["steps"]["eval"] = {{"exit_code", c.exit_code}, {"wall_s", c.wall_s}};
    (*row)["status"] = status;
    (*row)["reason"] = reason;
    (*row)["failed_step"] = failed_step;
    (*row)["metrics"] = metrics;
    return true;
  }

  /// Executes one run, its children stopped by *cancel; returns false if it was cancelled (no
  /// row written).
  bool execute(const RunSpec& r, const std::atomic<bool>* cancel, json* row) {
    const fs::path rd = dir_ / "runs" / r.id;
    fs::remove_all(rd);  // partial output of an interrupted attempt
    fs::create_directories(rd);
    io::writeTextFile((rd / "spec.json").string(), specJson(r).dump(2) + "\n");
    const auto t0 = std::chrono::steady_clock::now();
    *row = specJson(r);
    row->erase("simulate_sets");
    row->erase("run_sets");
    row->erase("scene_path");
    (*row)["study"] = s_.name;
    (*row)["study_hash"] = hash_;
    (*row)["run_dir"] = "runs/" + r.id;
    json steps = json::object();
    const std::string ds = (rd / "dataset").string(), ro = (rd / "run").string();
    char dur[32];
    std::snprintf(dur, sizeof dur, "%.17g", r.duration_s);
    std::vector<std::string> sim = {exe_, "simulate", "--scene", r.scene_path, "--duration", dur,
                                    "--seed", std::to_string(r.seed), "--out", ds};
    if (r.input == "ideal") sim.push_back("--no-render");
    for (const auto& kv : r.simulate_sets) sim.insert(sim.end(), {"--set", kv});
    std::vector<std::string> run = {run_exe_, "run", "--dataset", ds, "--method", r.method,
                                    "--out", ro, "--init", r.init};
    if (r.input == "ideal") run.insert(run.end(), {"--tracks", ds + "/tracks_ideal.txt"});
    for (const auto& kv : r.run_sets) run.insert(run.end(), {"--set", kv});
    std::vector<std::string> ev = {"", "eval"};  // in-process (evalInProcess)
    std::vector<std::vector<std::string>> chain = {sim, run, ev};
    if (s_.execution == "in_process") {
      // one child simulates and runs, the events and frames in memory (`gpeio simulate-run`)
      std::vector<std::string> both = {exe_, "simulate-run"};
      both.insert(both.end(), sim.begin() + 2, sim.end());
      both.push_back("--");
      both.insert(both.end(), run.begin() + 1, run.end());
      chain = {both, ev};
    }
    std::string status = "ok", reason, failed_step;
    for (const std::vector<std::string>& step : chain) {
      const std::string name = step[1];
      const std::string log = (rd / (name + ".log")).string();
      const ChildResult c =
          name == "eval" ? evalStep(rd) : runChild(step, log, s_.timeout_s, cancel);
      steps[name] = {{"exit_code", c.exit_code}, {"wall_s", c.wall_s}};
      if (c.cancelled) return false;
      if (c.exit_code == kExitOutputError)
        throw StepOutputError(name + " could not write its output (exit 74): " + lastLine(log));
      if (c.timed_out) {
        status = "timeout";
        reason = name + " exceeded timeout_s = " + std::to_string(s_.timeout_s) + " s";
      } else if (!c.launch_error.empty()) {
        status = "failed";
        reason = name + ": " + c.launch_error;
      } else if (c.term_signal != 0) {
        status = "failed";
        reason = name + " killed by signal " + std::to_string(c.term_signal) + ": " + lastLine(log);
      } else if (c.exit_code != 0) {
        status = "failed";
        reason = name + " exit " + std::to_string(c.exit_code) + ": " + lastLine(log);
      }
      if (status != "ok") {
        failed_step = name;
        break;
      }
    }
    json metrics = json::object();
    if (status == "ok") metrics = finishMetrics(rd, &status, &failed_step, &reason);
    (*row)["status"] = status;
    (*row)["reason"] = reason;
    (*row)["failed_step"] = failed_step;
    (*row)["steps"] = steps;
    (*row)["metrics"] = metrics;
    (*row)["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return true;
  }

 private:
  const McOptions& o_;
  const Study& s_;
  std::string hash_;
  fs::path dir_;
  std::string exe_, run_exe_;
};

int runMontecarlo(const McOptions& o) {
  const Study s = loadStudy(o.study, o.default_scene_dir);
  if (s.execution == "in_process" && !o.run_exe.empty())
    throw std::runtime_error(s.file + ": key 'execution': in_process runs the back-end inside "
                             "gpeio; --run-exe needs execution: processes");
  // With --run-exe the back-end step is another program: its keys are its own.
  const std::vector<RunSpec> all = expandStudy(s, o.run_exe.empty());
  const std::string hash = studyHash(s, all);
  int si = 0, sn = 1;
  if (!o.shard.empty()) std::tie(si, sn) = parseShard(o.shard);
  const std::vector<RunSpec> mine = shardRuns(all, si, sn);
  if (o.list) {
    std::cout << "# study " << s.name << " hash " << hash << ": " << all.size() << " runs, shard "
              << si << "/" << sn << " has " << mine.size() << "\n";
    for (const RunSpec& r : mine) std::cout << r.index << " " << r.id << " " << r.canonical << "\n";
    return 0;
  }
  const fs::path dir(o.out);
  const std::string shard_text = std::to_string(si) + "/" + std::to_string(sn);
  if (fs::exists(dir / "study.json")) {
    json old = json::parse(std::ifstream(dir / "study.json"));
    const bool same = old.value("study_hash", "") == hash && old.value("shard", "") == shard_text;
    if (!same && !o.force) {
      std::cerr << "gpeio montecarlo: '" << o.out << "' holds study '" << old.value("name", "?")
                << "' (hash " << old.value("study_hash", "?") << ", shard "
                << old.value("shard", "?") << "), not this one (hash " << hash << ", shard "
                << shard_text << "); use another --out or --force to start over\n";
      return 2;
    }
    if (!same || o.force) {
      for (const char* f : {"results.jsonl", "results.csv", "study.json", "study.yaml"}) fs::remove(dir / f);
      fs::remove_all(dir / "runs");
    }
  } else if (fs::exists(dir) && !fs::is_empty(dir) && !o.force) {
    std::cerr << "gpeio montecarlo: '" << o.out << "' exists and is not a study folder; pass "
                 "--force to use it\n";
    return 2;
  }
  fs::create_directories(dir / "runs");
  if (!fs::exists(dir / "study.json")) {
    json runs = json::array();
    for (const RunSpec& r : mine) {
      // each run's effective back-end / front-end settings and scene, once it has run
      json j = specJson(r);
      j["run_json"] = "runs/" + r.id + "/run/run.json";
      j["scene_effective_yaml"] = "runs/" + r.id + "/dataset/scene_effective.yaml";
      runs.push_back(j);
    }
    json scene_hashes = json::object();
    for (std::size_t k = 0; k < s.scene_names.size() && k < s.scene_paths.size(); ++k)
      scene_hashes[s.scene_names[k]] = fileHash(s.scene_paths[k]);
    json fixed = json::object();
    for (const Param& p : s.fixed) fixed[p.name] = p.value;
    json sweeps = json::object();
    for (const auto& [k, v] : s.sweeps) sweeps[k] = v;
    const json sj = {{"format", "gpeio study v1"}, {"name", s.name}, {"description", s.description},
                     {"study_hash", hash}, {"study_file", fs::absolute(o.study).string()},
                     {"shard", shard_text}, {"n_runs_total", all.size()}, {"methods", s.methods},
                     {"scenes", s.scene_names}, {"seeds", s.seeds}, {"sweep_mode", s.sweep_mode},
                     {"sweeps", sweeps}, {"fixed", fixed}, {"runs", runs},
                     {"source_version", sourceVersion()},  // of this binary, at its build
                     {"tree_version", treeVersion(fs::absolute(o.study).parent_path())},
                     {"study_file_hash", fileHash(o.study)},
                     // every study setting in effect, defaults included (each run's back-end
                     // settings are in its run/run.json, the scene's in scene_effective.yaml)
                     {"effective", {{"scene_paths", s.scene_paths}, {"duration_s", s.duration_s},
                                    {"scene_hashes", scene_hashes},
                                    {"scene_duration_s", s.scene_duration_s}, {"input", s.input},
                                    {"init", s.init}, {"execution", s.execution}, {"timeout_s", s.timeout_s},
                                    {"diverge_threshold_m", s.diverge_threshold_m},
                                    {"run_exe", o.run_exe.empty() ? selfExe() : fs::absolute(o.run_exe).string()}}}};
    fs::copy_file(o.study, dir / "study.yaml", fs::copy_options::overwrite_existing);
    writeFileAtomic((dir / "study.json").string(), sj.dump(2) + "\n");
  }
  const std::string results = (dir / "results.jsonl").string();
  std::vector<json> rows = readResults(results, true);
  if (o.reeval) {
    Runner runner(o, s, hash, dir);
    std::size_t k = 0, missing = 0;
    std::string text;
    for (json& row : rows) {
      if (!runner.reevaluate(&row)) ++missing;
      text += row.dump() + "\n";
      ++k;
      if (isatty(2)) std::fprintf(stderr, "\rgpeio montecarlo --reeval: %zu/%zu runs", k, rows.size());
    }
    if (isatty(2)) std::fprintf(stderr, "\n");
    if (missing > 0)
      std::cerr << "gpeio montecarlo: " << missing << " run folders without trajectory.txt kept their old rows\n";
    writeFileAtomic(results, text);
    writeResultsCsv((dir / "results.csv").string(), rows);
    std::cerr << "gpeio montecarlo: re-evaluated " << rows.size() << " runs -> " << results << "\n";
    return 0;
  }
  std::set<std::string> done;
  for (const json& r : rows) done.insert(r["id"].get<std::string>());
  std::vector<const RunSpec*> todo;
  for (const RunSpec& r : mine) {
    if (!done.count(r.id)) todo.push_back(&r);
  }
  const std::size_t total = mine.size();
  std::size_t finished = total - todo.size(), failed = 0;
  for (const json& r : rows) failed += r.value("status", "") != "ok";
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::cerr << "gpeio montecarlo: study '" << s.name << "' " << all.size() << " runs, shard "
            << shard_text << ": " << total << ", " << finished << " already done, " << todo.size()
            << " to run with " << jobs << " jobs -> " << o.out << "\n";

  Runner runner(o, s, hash, dir);
  JobPool pool(jobs);
  const bool tty = isatty(2) != 0;
  std::size_t session_done = 0;  // runs recorded by this invocation
  const auto progress = [&](bool final_line) {
    const double el = pool.elapsedSeconds();
    const std::size_t left = total - finished;
    const double eta = session_done > 0 ? el / double(session_done) * double(left) : NAN;
    const int w = 24, fill = total ? static_cast<int>(w * double(finished) / double(total)) : w;
    std::fprintf(stderr, "%s[%.*s%*s] %zu/%zu runs, %zu failed, %zu running, %s elapsed, ETA %s%s",
                 tty ? "\r" : "", fill, "########################", w - fill, "", finished, total,
                 failed, pool.running(), fmtDuration(el).c_str(),
                 left ? fmtDuration(eta).c_str() : "0m00s", tty && !final_line ? "" : "\n");
  };
  bool limited = false, output_error = false;
  std::string error;
  struct Outcome {
    json row;
    bool complete = false;  ///< not cancelled: the row is to be recorded
    std::string error;      ///< the run could not be made (stops the study)
    bool output_error = false;
  };
  std::vector<Outcome> outcomes(todo.size());
  JobPool::Hooks h;
  h.start = [&](std::size_t) {
    if (!error.empty()) return false;
    if (o.max_runs >= 0 && static_cast<long long>(pool.started()) >= o.max_runs) {
      limited = true;
      return false;
    }
    return true;
  };
  h.work = [&](std::size_t k) {
    Outcome& out = outcomes[k];
    try {
      out.complete = runner.execute(*todo[k], pool.cancelFlag(), &out.row);
    } catch (const std::exception& e) {
      out.error = todo[k]->id + ": " + e.what();
      out.output_error = dynamic_cast<const io::OutputError*>(&e) ||
                         dynamic_cast<const StepOutputError*>(&e);
    }
  };
  h.done = [&](std::size_t k) {
    const RunSpec* r = todo[k];
    const Outcome& out = outcomes[k];
    const json& row = out.row;
    if (!out.error.empty()) {
      if (error.empty()) error = out.error;
      output_error = output_error || out.output_error;
      pool.cancel();  // the other runs stop too: the next write would fail the same way
      return;
    }
    if (!out.complete) return;
    try {
      appendResult(results, row);
    } catch (const io::OutputError& e) {
      if (error.empty()) error = std::string(e.what()) + " (run " + r->id + " not recorded)";
      output_error = true;
      pool.cancel();
      return;
    }
    rows.push_back(row);
    ++finished;
    ++session_done;
    if (row["status"] != "ok") {
      ++failed;
      std::fprintf(stderr, "%srun %s: %s (%s)\n", tty ? "\r\033[K" : "", r->id.c_str(),
                   row["status"].get<std::string>().c_str(), row["reason"].get<std::string>().c_str());
    }
    progress(false);
  };
  const bool cancelled = pool.run(todo.size(), h);
  const std::size_t started = pool.started();
  if (tty || session_done == 0) progress(true);  // non-tty: the last completion printed it
  if (!error.empty()) {
    std::cerr << "gpeio montecarlo: error: " << error << "\n"
              << "gpeio montecarlo: " << finished << "/" << total
              << " runs recorded; rerun the same command to resume\n";
    return output_error ? kExitOutputError : 1;
  }
  writeResultsCsv((dir / "results.csv").string(), rows);
  if (cancelled) {
    std::cerr << "gpeio montecarlo: interrupted: " << finished << "/" << total
              << " runs done; rerun the same command to resume\n";
    return 130;
  }
  if (limited || finished < total) {
    std::cerr << "gpeio montecarlo: stopped after " << started << " runs (--max-runs); "
              << finished << "/" << total << " done; rerun to continue\n";
    return 3;
  }
  std::cerr << "gpeio montecarlo: all " << total << " runs done (" << failed
            << " not ok); results in " << (dir / "results.jsonl").string() << " and results.csv\n";
  if (total > 0 && failed == total) {
    std::cerr << "gpeio montecarlo: every run failed (see the reasons above and in results.csv)\n";
    return 4;
  }
  return 0;
}

}  // namespace

int runStudy(const StudyRunOptions& o) { return runMontecarlo(o); }

}  // namespace gpeio::harness

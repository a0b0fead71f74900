// The Table-I runner (table1.h): locate the sequences, choose each one's calibration and
// ground-truth frame, run the twins as `gpeio run` child processes (runChild: isolated, with
// timeouts and cancellation), evaluate in-process with gpeio::eval and write the tables.
#include "gpeio/harness/table1.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/harness/study_exec.h"
#include "run_provenance.h"

#if GPEIO_HAVE_EVAL
#include "gpeio/eval/evaluate.h"
#endif

namespace gpeio::harness {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using tools::study::ChildResult;
using tools::study::selfExe;

constexpr int kExitOutputError = 74;  // EX_IOERR, as every gpeio command

std::string joinNames(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// ---- published figures -------------------------------------------------------------------

/// Splits one CSV line (fields may be "quoted", with "" for a quote).
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> f(1);
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q && c == '"' && i + 1 < line.size() && line[i + 1] == '"') f.back() += '"', ++i;
    else if (c == '"') q = !q;
    else if (c == ',' && !q) f.emplace_back();
    else if (c != '\r') f.back() += c;
  }
  return f;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string r = "\"";
  for (char c : s) r += c == '"' ? std::string("\"\"") : std::string(1, c);
  return r + "\"";
}

struct Published {
  struct Column {
    std::string method, modality, metric, source;
    std::map<std::string, std::string> value;  ///< by sequence
  };
  std::vector<Column> columns;                      ///< in the file's order
  std::vector<std::pair<std::string, std::string>> sources;  ///< key, citation
};

const std::set<std::string>& publishedMetrics() {
  static const std::set<std::string> m = {"rms_m", "mpe_pct", "mpe_pct_whole"};
  return m;
}

/// Reads the published-figures file; errors name the file, line and field.
Published readPublished(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the published figures (--published)");
  Published p;
  std::set<std::string> names;
  for (const Table1Sequence& s : table1Sequences()) names.insert(s.name);
  std::string line;
  int n = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = splitCsv(line);
    const std::string where = path + ":" + std::to_string(n) + ": ";
    if (!header) {
      if (line.rfind("sequence,method,modality,metric,value,source", 0) != 0)
        throw std::runtime_error(where + "expected the header sequence,method,modality,metric,value,source");
      header = true;
      continue;
    }
    if (f.size() == 3 && f[0] == "source") {
      p.sources.emplace_back(f[1], f[2]);
      continue;
    }
    if (f.size() != 6) throw std::runtime_error(where + std::to_string(f.size()) + " fields, expected 6");
    if (!names.count(f[0])) throw std::runtime_error(where + "sequence '" + f[0] + "' is not a Table-I sequence");
    if (!publishedMetrics().count(f[3]))
      throw std::runtime_error(where + "metric '" + f[3] + "' is not one of rms_m, mpe_pct, mpe_pct_whole");
    if (f[4] != "-" && f[4] != "failed") {
      char* end = nullptr;
      const double v = std::strtod(f[4].c_str(), &end);
      if (f[4].empty() || end != f[4].c_str() + f[4].size() || !std::isfinite(v) || v < 0)
        throw std::runtime_error(where + "value '" + f[4] + "' is not a number >= 0, 'failed' or '-'");
    }
    Published::Column* c = nullptr;
    for (auto& col : p.columns)
      if (col.method == f[1] && col.modality == f[2] && col.metric == f[3] && col.source == f[5]) c = &col;
    if (!c) c = &p.columns.emplace_back(Published::Column{f[1], f[2], f[3], f[5], {}});
    if (!c->value.emplace(f[0], f[4]).second)
      throw std::runtime_error(where + "a second figure for " + f[0] + " in this column");
  }
  for (const auto& c : p.columns) {
    bool cited = false;
    for (const auto& s : p.sources) cited = cited || s.first == c.source;
    if (!cited) throw std::runtime_error(path + ": source '" + c.source + "' has no line \"source," + c.source + ",CITATION\"");
  }
  return p;
}

// ---- one sequence: calibration, ground truth ------------------------------------------------

/// What a sequence's runs are given, and what it was decided from (for the manifest and table).
struct SequencePlan {
  Table1Sequence seq;
  SequenceLocation loc;
  std::vector<std::string> run_args;  ///< --calib / --imu-calib / --topic / --frame
  std::string gt_frame;               ///< "camera" or "body"
  std::string calibration;            ///< where the camera, T_b_c and IMU noise come from
  std::string error;                  ///< the dataset could not be opened
};

std::string shippedCamera(const Table1Options& o, const std::string& dataset) {
  return (fs::path(o.calib_dir) / (dataset == "ecd" ? "ecd_davis240c.yaml" : "mvsec_indoor_flying_left.yaml")).string();
}
/// The shipped IMU noise file of a dataset, "" when there is none (MVSEC).
std::string shippedImu(const Table1Options& o, const std::string& dataset) {
  return dataset == "ecd" ? (fs::path(o.calib_dir) / "ecd_davis240c_imu.yaml").string() : std::string();
}

/// A recording that gives its whole camera calibration (model and T_b_c: an ECD folder's
/// camera.yaml, the simulator's) uses it; otherwise the dataset's shipped file. The IMU noise
/// likewise: the recording's imu.yaml, else the shipped file, else gpeio run's default.
SequencePlan planSequence(const Table1Options& o, const Table1Sequence& s, const SequenceLocation& loc) {
  SequencePlan p{s, loc, {}, "camera", "", ""};
  for (const std::string& t : loc.topics) p.run_args.insert(p.run_args.end(), {"--topic", t});
  try {
    io::DatasetOpenOptions open;
    for (const std::string& t : loc.topics) io::addTopicChoice(open, t);
    const io::DatasetCalibration c = io::openDataset(loc.dataset_path, open)->calibration();
    std::vector<std::string> parts;
    if (c.has_camera && c.extrinsics_known) {
      parts.push_back("camera and T_b_c of the recording");
    } else {
      const std::string cam = shippedCamera(o, s.dataset);
      io::DatasetCalibration shipped;
      io::applyCalibrationFiles(shipped, loc.dataset_path, {cam, ""});  // throws naming the file
      p.run_args.insert(p.run_args.end(), {"--calib", cam});
      parts.push_back("camera " + fs::path(cam).filename().string());
      parts.push_back(shipped.extrinsics_known ? "T_b_c " + fs::path(cam).filename().string()
                                               : "T_b_c identity (" + fs::path(cam).filename().string() +
                                                     " has no T_cam_imu)");
    }
    const std::string imu = shippedImu(o, s.dataset);
    if (c.imu_noise_known) {
      parts.push_back("IMU noise of the recording");
    } else if (!imu.empty()) {
      p.run_args.insert(p.run_args.end(), {"--imu-calib", imu});
      parts.push_back("IMU noise " + fs::path(imu).filename().string());
    } else {
      parts.push_back("IMU noise: gpeio run's DAVIS default (no shipped file)");
    }
    p.calibration = joinNames(parts, "; ");
  } catch (const std::exception& e) {
    p.error = e.what();
  }
  // The ECD's and MVSEC's ground truth is the camera's pose; the simulator's groundtruth_full.txt
  // (its text folders) is the body's.
  if (fs::path(loc.groundtruth_path).filename() == "groundtruth_full.txt") p.gt_frame = "body";
  p.run_args.insert(p.run_args.end(), {"--frame", p.gt_frame});
  return p;
}

struct Metrics {
  double rms_m = NAN, mpe_pct = NAN, path_m = NAN, ate_m = NAN, duration_s = NAN;
  std::size_t matched = 0;
  std::string alignment;  ///< the method the fit used (se3, or its orientation fallback)
};

#if GPEIO_HAVE_EVAL
/// The ground truth of a located sequence: the simulator's groundtruth_full.txt with its rates,
/// a TUM file, a bag's pose topic, or an MVSEC ground-truth HDF5 file.
eval::GroundTruthTrajectory readTruth(const SequenceLocation& l) {
  if (io::detectFormat(l.groundtruth_path) == io::FileFormat::MvsecHdf5) {
    eval::GroundTruthTrajectory g;
    g.poses = io::openDataset(l.groundtruth_path)->groundTruthPoses();
    return g;
  }
  return eval::readGroundTruthFile(l.groundtruth_topic.empty() ? l.groundtruth_path
                                                               : l.groundtruth_path + ":" + l.groundtruth_topic);
}
#endif

/// The paper's and the peers' metrics of one trajectory (default gpeio eval: SE(3) on the
/// first 5 s); writes eval.json beside it. Throws naming the file on a failure.
Metrics evaluateRun(const SequencePlan& p, const fs::path& run_dir) {
  Metrics m;
#if GPEIO_HAVE_EVAL
  const eval::GroundTruthTrajectory g = readTruth(p.loc);
  const std::vector<StampedPose> est = eval::readPoseFile((run_dir / "trajectory.txt").string());
  const eval::EvalResult r = eval::evaluate(g.poses, est, eval::EvalConfig{}, nullptr, g.ratesOrNull());
  json j = json::parse(eval::toJson(r, false));
  j["estimate_file"] = (run_dir / "trajectory.txt").string();
  j["ground_truth_file"] = p.loc.groundtruth_path;
  j["ground_truth_frame"] = p.gt_frame;
  j["estimate_frame"] = p.gt_frame;
  tools::study::writeFileAtomic((run_dir / "eval.json").string(), j.dump(2) + "\n");
  m.rms_m = r.windowed.trans_m.rmse;
  m.mpe_pct = r.windowed.trans_mean_pct;
  m.path_m = r.path_length_m;
  m.ate_m = r.ate.trans_m.rmse;
  m.duration_s = r.duration_s;
  m.matched = r.n_matched;
  m.alignment = r.windowed.alignment.method_used;
#else
  (void)p, (void)run_dir;
  throw std::runtime_error("this build has no gpeio::eval library");
#endif
  return m;
}

// ---- runs ----------------------------------------------------------------------------------

struct RunRow {
  std::string status = "not run";  ///< ok, diverged, did not initialise, failed, timeout, eval failed
  std::string reason;
  Metrics m;
  double restarts = NAN;  ///< run.json "failures"
  double wall_s = 0;
};

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string fmtSeconds(double s) { return fmt(s, 0) + " s"; }

class Table1Runner {
 public:
  Table1Runner(const Table1Options& o, std::vector<SequencePlan> plans)
      : o_(o), plans_(std::move(plans)), exe_(o.run_exe.empty() ? selfExe() : fs::absolute(o.run_exe).string()) {
    for (std::size_t i = 0; i < plans_.size(); ++i)
      if (plans_[i].loc.found && plans_[i].error.empty())
        for (const std::string& t : o_.twins) jobs_.push_back({i, t});
    rows_.resize(plans_.size());
  }

  std::size_t runCount() const { return jobs_.size(); }
  const std::string& exe() const { return exe_; }

  std::vector<std::string> runArgv(const SequencePlan& p, const std::string& twin) const {
    std::vector<std::string> a = {exe_, "run", "--dataset", p.loc.dataset_path, "--method", twin,
                                  "--out", (fs::path(o_.out) / p.seq.name / twin).string(), "--quiet"};
    a.insert(a.end(), p.run_args.begin(), p.run_args.end());
    return a;
  }

  /// Runs every job, o.jobs at a time; returns 0, 74 (an output error) or 130 (cancelled:
  /// SIGINT / SIGTERM, which the pool handles while it runs).
  int runAll() {
    tools::study::JobPool pool(o_.jobs);
    int code = 0;
    const std::size_t n = jobs_.size();
    std::vector<RunRow> rows(n);
    std::vector<int> codes(n, 0);
    tools::study::JobPool::Hooks h;
    h.start = [&](std::size_t k) {
      const Job& j = jobs_[k];
      std::cerr << "gpeio table1: [" << k + 1 << "/" << n << "] " << plans_[j.plan].seq.name << " "
                << j.twin << ": running (" << plans_[j.plan].loc.dataset_path << ")\n";
      return true;
    };
    h.work = [&](std::size_t k) {
      try {
        codes[k] = runOne(plans_[jobs_[k].plan], jobs_[k].twin, pool.cancelFlag(), &rows[k]);
      } catch (const io::OutputError& e) {
        codes[k] = kExitOutputError;
        std::cerr << "gpeio table1: error: " << e.what() << "\n";
      }
    };
    h.done = [&](std::size_t k) {
      const Job& j = jobs_[k];
      const RunRow& row = rows[k];
      if (codes[k] != 0) {
        if (code == 0) code = codes[k];
        pool.cancel();
        return;
      }
      rows_[j.plan][j.twin] = row;
      std::cerr << "gpeio table1: [" << k + 1 << "/" << n << "] " << plans_[j.plan].seq.name << " "
                << j.twin << ": " << row.status;
      if (std::isfinite(row.m.rms_m))
        std::cerr << ", RMS " << fmt(row.m.rms_m, 3) << " m, mean " << fmt(row.m.mpe_pct, 2) << " % of "
                  << fmt(row.m.path_m, 1) << " m";
      if (!row.reason.empty()) std::cerr << " (" << row.reason << ")";
      std::cerr << ", " << fmtSeconds(row.wall_s) << " wall; " << pool.finished() << "/" << n << " done\n";
    };
    const bool cancelled = pool.run(n, h);
    if (code != 0) return code;
    return cancelled ? 130 : 0;
  }

  const std::map<std::string, RunRow>& rows(std::size_t plan) const { return rows_[plan]; }
  const std::vector<SequencePlan>& plans() const { return plans_; }

 private:
  struct Job {
    std::size_t plan;
    std::string twin;
  };

  /// One twin on one sequence; 0, 74 (the run could not write its output) or 130 (cancelled).
  int runOne(const SequencePlan& p, const std::string& twin, const std::atomic<bool>* cancel,
             RunRow* row) const {
    const fs::path dir = fs::path(o_.out) / p.seq.name, rd = dir / twin;
    const std::string log = (dir / (twin + ".log")).string();
    fs::create_directories(dir);
    // What an earlier attempt left (the folder is this runner's): redo it from nothing.
    for (const fs::path& f : {rd, fs::path(rd.string() + ".partial"), fs::path(log)}) fs::remove_all(f);
    const double timeout_s = o_.timeout_s > 0 ? o_.timeout_s : INFINITY;  // 0: no limit
    const ChildResult c = tools::study::runChild(runArgv(p, twin), log, timeout_s, cancel);
    row->wall_s = c.wall_s;
    if (c.cancelled) return 130;
    if (c.exit_code == kExitOutputError) {
      std::cerr << "gpeio table1: " << p.seq.name << " " << twin
                << ": the run could not write its output: " << tools::study::lastLine(log) << "\n";
      return kExitOutputError;
    }
    const std::string last = tools::study::lastLine(log);
    if (c.timed_out) return row->status = "timeout", row->reason = "exceeded --timeout " + fmtSeconds(o_.timeout_s), 0;
    if (!c.launch_error.empty()) return row->status = "failed", row->reason = c.launch_error, 0;
    if (c.term_signal != 0)
      return row->status = "failed", row->reason = "killed by signal " + std::to_string(c.term_signal) + ": " + last, 0;
    if (c.exit_code == 3) return row->status = "did not initialise", row->reason = last, 0;
    if (c.exit_code != 0)
      return row->status = "failed", row->reason = "gpeio run exit " + std::to_string(c.exit_code) + ": " + last, 0;
    try {
      row->restarts = json::parse(std::ifstream(rd / "run.json")).value("failures", NAN);
    } catch (const std::exception&) {
    }
    try {
      row->m = evaluateRun(p, rd);
    } catch (const io::OutputError&) {
      throw;
    } catch (const std::exception& e) {
      row->status = "eval failed";
      row->reason = e.what();
      return 0;
    }
    row->status = "ok";
    if (!(row->m.rms_m <= o_.diverge_threshold_m)) {
      row->status = "diverged";
      row->reason = "position RMS " + fmt(row->m.rms_m, 3) + " m > --diverge-threshold " +
                    fmt(o_.diverge_threshold_m, 3) + " m";
    }
    return 0;
  }

  const Table1Options& o_;
  std::vector<SequencePlan> plans_;
  std::string exe_;
  std::vector<Job> jobs_;
  std::vector<std::map<std::string, RunRow>> rows_;  ///< per plan, by twin
};

// ---- tables --------------------------------------------------------------------------------

std::string twinLabel(const std::string& twin) { return twin == "ct-imu" ? "CT-IMU" : "GP-IMU"; }

/// The row status of a sequence for the table: "not found", the open error, or the runs'.
std::string sequenceStatus(const SequencePlan& p, const std::map<std::string, RunRow>& rows) {
  if (!p.loc.found) return p.loc.problem.empty() ? "not found" : "not readable";
  if (!p.error.empty()) return "not readable";
  std::set<std::string> st;
  for (const auto& [t, r] : rows) st.insert(r.status);
  return st.size() == 1 ? *st.begin() : "mixed";
}

std::string publishedLabel(const Published::Column& c) {
  std::string l = c.source == "paper" && (c.method == "CT-IMU" || c.method == "GP-IMU")
                      ? "paper " + c.method
                      : c.method + " (" + c.modality + ")";
  if (c.metric == "mpe_pct_whole") l += ", whole-sequence fit";
  return l;
}

std::size_t sourceIndex(const Published& pub, const std::string& key) {
  for (std::size_t i = 0; i < pub.sources.size(); ++i)
    if (pub.sources[i].first == key) return i + 1;
  return 0;
}

std::string oursCell(const SequencePlan& p, const std::map<std::string, RunRow>& rows,
                     const std::string& twin, bool pct) {
  if (!p.loc.found) return "not found";
  if (!p.error.empty()) return "not readable";
  const auto it = rows.find(twin);
  if (it == rows.end()) return "not run";
  const RunRow& r = it->second;
  if (r.status != "ok" && r.status != "diverged") return r.status;
  const std::string v = fmt(pct ? r.m.mpe_pct : r.m.rms_m, pct ? 2 : 3);
  return r.status == "diverged" ? v + " (diverged)" : v;
}

std::string mdEscape(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  return s;
}

std::string tableMarkdown(const Table1Options& o, const Table1Runner& run, const Published& pub) {
  std::ostringstream md;
  md << "# Table I: CT-IMU and GP-IMU on the Table-I sequences\n\n"
     << "Written by `gpeio table1` from the sequences in `" << o.data_dir << "`, gpeio "
     << tools::sourceVersion() << "; the command and every setting are in `manifest.json`. Our "
     << "figures: each twin from events with `gpeio run`'s defaults on the whole recording, "
     << "evaluated as `gpeio eval` does by default (SE(3) fit on the first 5 s, interpolated "
     << "association). Published figures: the sources below, each on the real recording.\n\n";
  const auto pubCols = [&](bool pct) {
    std::vector<const Published::Column*> cols;
    for (const auto& c : pub.columns)
      if ((c.metric != "rms_m") == pct) cols.push_back(&c);
    return cols;
  };
  const auto table = [&](bool pct) {
    const auto cols = pubCols(pct);
    md << "| sequence |";
    for (const std::string& t : o.twins) md << " gpeio " << twinLabel(t) << " |";
    for (const auto* c : cols) md << " " << publishedLabel(*c) << " [" << sourceIndex(pub, c->source) << "] |";
    md << "\n|---|";
    for (std::size_t k = 0; k < o.twins.size() + cols.size(); ++k) md << "---|";
    md << "\n";
    for (std::size_t i = 0; i < run.plans().size(); ++i) {
      const SequencePlan& p = run.plans()[i];
      md << "| " << p.seq.name << " |";
      for (const std::string& t : o.twins) md << " " << oursCell(p, run.rows(i), t, pct) << " |";
      for (const auto* c : cols) {
        const auto it = c->value.find(p.seq.name);
        md << " " << (it == c->value.end() ? "-" : it->second) << " |";
      }
      md << "\n";
    }
  };
  md << "## Position RMS after an SE(3) fit on the first 5 s [m] (the paper's metric)\n\n";
  table(false);
  md << "\n## Mean position error [% of the path length] (the peers' metric)\n\n";
  table(true);
  md << "\n## Runs\n\n| sequence | twin | status | recording | calibration | ground truth | "
        "matched poses | seconds | alignment | path m | ATE m | restarts | wall s | reason |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const fs::path data(o.data_dir);
  for (std::size_t i = 0; i < run.plans().size(); ++i) {
    const SequencePlan& p = run.plans()[i];
    if (!p.loc.found || !p.error.empty()) {
      const std::string why = !p.error.empty() ? p.error
                              : !p.loc.problem.empty() ? p.loc.problem
                                                       : "looked for " + joinNames(p.loc.looked_for);
      md << "| " << p.seq.name << " | - | " << sequenceStatus(p, run.rows(i)) << " | - | - | - | - | - | - | - | - | - | - | "
         << mdEscape(why) << " |\n";
      continue;
    }
    for (const auto& [t, r] : run.rows(i)) {
      md << "| " << p.seq.name << " | " << t << " | " << r.status << " | "
         << fs::relative(p.loc.dataset_path, data).string() << " (" << p.loc.container << ") | "
         << mdEscape(p.calibration) << " | " << fs::relative(p.loc.groundtruth_path, data).string() << " ("
         << p.gt_frame << ") | " << r.m.matched << " | " << fmt(r.m.duration_s, 1) << " | "
         << (r.m.alignment.empty() ? "-" : r.m.alignment) << " | "
         << fmt(r.m.path_m, 2) << " | " << fmt(r.m.ate_m, 3) << " | " << fmt(r.restarts, 0) << " | "
         << fmt(r.wall_s, 0) << " | " << mdEscape(r.reason) << " |\n";
    }
  }
  md << "\n## Sources of the published figures\n\n";
  for (std::size_t k = 0; k < pub.sources.size(); ++k)
    md << "[" << k + 1 << "] " << pub.sources[k].second << ".\n";
  md << "\nThe published figures are read from `" << fs::path(o.published).filename().string()
     << "` (one line per figure, with its metric and source). `-`: the source gives no figure.\n";
  return md.str();
}

std::string tableCsv(const Table1Options& o, const Table1Runner& run, const Published& pub) {
  std::ostringstream f;
  f << "sequence,status";
  for (const std::string& t : o.twins)
    for (const char* k : {"status", "rms_m", "mpe_pct", "path_m", "ate_m", "restarts", "alignment"})
      f << ',' << t << '_' << k;
  for (const auto& c : pub.columns)
    f << ',' << csvField("published " + c.method + " " + c.modality + " " + c.metric + " [" + c.source + "]");
  f << ",recording,calibration,ground_truth,looked_for\n";
  for (std::size_t i = 0; i < run.plans().size(); ++i) {
    const SequencePlan& p = run.plans()[i];
    f << p.seq.name << ',' << csvField(sequenceStatus(p, run.rows(i)));
    for (const std::string& t : o.twins) {
      const auto it = run.rows(i).find(t);
      if (it == run.rows(i).end()) {
        f << ",,,,,,,";
        continue;
      }
      const RunRow& r = it->second;
      f << ',' << csvField(r.status) << ',' << (std::isfinite(r.m.rms_m) ? fmt(r.m.rms_m, 6) : "")
        << ',' << (std::isfinite(r.m.mpe_pct) ? fmt(r.m.mpe_pct, 4) : "") << ','
        << (std::isfinite(r.m.path_m) ? fmt(r.m.path_m, 3) : "") << ','
        << (std::isfinite(r.m.ate_m) ? fmt(r.m.ate_m, 6) : "") << ','
        << (std::isfinite(r.restarts) ? fmt(r.restarts, 0) : "") << ',' << r.m.alignment;
    }
    for (const auto& c : pub.columns) {
      const auto it = c.value.find(p.seq.name);
      f << ',' << (it == c.value.end() ? "-" : it->second);
    }
    f << ',' << csvField(p.loc.found ? p.loc.dataset_path : "") << ',' << csvField(p.calibration) << ','
      << csvField(p.loc.found ? p.loc.groundtruth_path + " (" + p.gt_frame + ")" : "") << ','
      << csvField(joinNames(p.loc.looked_for, "; ")) << '\n';
  }
  return f.str();
}

/// A path for the manifest: an absolute one inside the source tree (the shipped files) relative
/// to it, anything else as given, so that the record names no machine's folders.
std::string shown(const Table1Options& o, const std::string& path) {
  if (o.source_dir.empty() || !fs::path(path).is_absolute()) return path;
  const fs::path rel = fs::absolute(path).lexically_normal().lexically_relative(fs::absolute(o.source_dir).lexically_normal());
  return rel.empty() || *rel.begin() == ".." ? path : rel.string();
}

json manifestJson(const Table1Options& o, const Table1Runner& run, const std::string& state) {
  json seqs = json::array();
  for (const SequencePlan& p : run.plans()) {
    json s = {{"name", p.seq.name}, {"dataset", p.seq.dataset}, {"found", p.loc.found},
              {"looked_for", p.loc.looked_for}};
    if (!p.loc.problem.empty()) s["problem"] = p.loc.problem;
    if (p.loc.found) {
      s["recording"] = p.loc.dataset_path;
      s["container"] = p.loc.container;
      s["ground_truth"] = p.loc.groundtruth_path;
      if (!p.loc.groundtruth_topic.empty()) s["ground_truth_topic"] = p.loc.groundtruth_topic;
      s["ground_truth_frame"] = p.gt_frame;
      s["calibration"] = p.calibration;
      if (!p.error.empty()) s["error"] = p.error;
      json runs = json::object();
      for (const std::string& t : o.twins) {
        std::vector<std::string> argv = run.runArgv(p, t);
        argv[0] = o.run_exe.empty() ? "gpeio" : o.run_exe;
        for (std::string& a : argv) a = shown(o, a);
        runs[t] = argv;
      }
      s["run_commands"] = runs;
    }
    seqs.push_back(s);
  }
  return {{"format", "gpeio table1 v1"},
          {"state", state},
          {"source_version", tools::sourceVersion()},
          {"command_line", o.command_line},
          {"effective", {{"data", o.data_dir}, {"out", o.out},
                         {"twins", o.twins}, {"jobs", o.jobs}, {"timeout_s", o.timeout_s},
                         {"diverge_threshold_m", o.diverge_threshold_m},
                         {"calib_dir", shown(o, o.calib_dir)}, {"published", shown(o, o.published)},
                         {"run_exe", o.run_exe.empty() ? "gpeio (this executable)" : o.run_exe},
                         {"evaluation", "gpeio eval defaults: SE(3) fit on the first 5 s, interpolated "
                                        "association; rms_m = windowed trans RMSE, mpe_pct = windowed "
                                        "trans_mean_pct_of_length"}}},
          {"sequences", seqs}};
}

/// The sequences asked for (all eight by default); throws naming an unknown one.
std::vector<Table1Sequence> selectedSequences(const std::vector<std::string>& names) {
  if (names.empty()) return table1Sequences();
  std::vector<Table1Sequence> r;
  std::set<std::string> seen;
  for (const std::string& n : names) {
    if (!seen.insert(n).second) throw std::runtime_error("--sequences: '" + n + "' given twice");
    bool ok = false;
    for (const Table1Sequence& s : table1Sequences())
      if (s.name == n) r.push_back(s), ok = true;
    if (!ok) {
      std::vector<std::string> all;
      for (const Table1Sequence& s : table1Sequences()) all.push_back(s.name);
      throw std::runtime_error("--sequences: '" + n + "' is not a Table-I sequence (" + joinNames(all) + ")");
    }
  }
  return r;
}

}  // namespace

const std::vector<Table1Sequence>& table1Sequences() {
  static const std::vector<Table1Sequence> s = {
      {"dynamic_translation", "ecd"}, {"dynamic_6dof", "ecd"}, {"poster_translation", "ecd"},
      {"poster_6dof", "ecd"},         {"boxes_6dof", "ecd"},   {"shapes_6dof", "ecd"},
      {"indoor_flying1", "mvsec"},    {"indoor_flying2", "mvsec"}};
  return s;
}

SequenceLocation locateSequence(const std::string& data_dir, const Table1Sequence& s) {
  SequenceLocation l;
  const fs::path d(data_dir);
  const auto tryFile = [&](const std::string& rel) {
    l.looked_for.push_back(rel);
    return fs::is_regular_file(d / rel);
  };
  if (s.dataset == "ecd") {
    if (tryFile(s.name + ".bag")) {
      l.found = true, l.container = "bag";
      l.dataset_path = l.groundtruth_path = (d / (s.name + ".bag")).string();
      return l;
    }
    for (const std::string& rel : {s.name, s.name + "/" + s.name}) {
      l.looked_for.push_back(rel + "/events.txt");
      if (fs::is_regular_file(d / rel / "events.txt")) {
        l.found = true, l.container = "ecd-folder";
        l.dataset_path = (d / rel).string();
        l.groundtruth_path = tools::study::datasetGroundTruth(l.dataset_path);
        return l;
      }
    }
    if (tryFile(s.name + ".zip")) l.problem = (d / (s.name + ".zip")).string() + ": a zip is not read; unzip it into " + (d / s.name).string() + "/";
    return l;
  }
  const auto pair = [&](const std::string& ext, const char* container) {
    const std::string data = s.name + "_data." + ext, gt = s.name + "_gt." + ext;
    const bool has_data = tryFile(data), has_gt = tryFile(gt);
    if (has_data && has_gt) {
      l.found = true, l.container = container;
      l.dataset_path = (d / data).string(), l.groundtruth_path = (d / gt).string();
    } else if (has_data != has_gt && l.problem.empty()) {
      l.problem = (d / (has_data ? data : gt)).string() + " without " + (has_data ? gt : data) +
                  ": both files are needed (events and IMU, ground truth)";
    }
    return l.found;
  };
  if (pair("hdf5", "mvsec-hdf5")) return l;
  if (pair("bag", "mvsec-bag")) {
    l.problem.clear();
    // MVSEC's bags hold both DAVIS cameras: the left one's streams, as the paper uses. The
    // names are MVSEC's (daniilidis-group/mvsec: website/content/data_format/index.md lists
    // /davis/left/{events,image_raw,imu} in NAME_data.bag and /davis/left/pose, a PoseStamped,
    // in NAME_gt.bag; tools/mvsec_simple_reader/mvsec_reader.py, load_bag, reads
    // /davis/left/camera_info beside image_raw in the data bag, and mvsec_h5py.py, convert_gt,
    // writes the gt bag's pose topic as the HDF5 ground truth that io/mvsec.h reads).
    l.topics = {"events=/davis/left/events", "imu=/davis/left/imu", "frames=/davis/left/image_raw",
                "camera_info=/davis/left/camera_info"};
    l.groundtruth_topic = "/davis/left/pose";
  }
  return l;
}

int runTable1(const Table1Options& o) {
  if (o.data_dir.empty() || !fs::is_directory(o.data_dir)) {
    std::cerr << "gpeio table1: --data '" << o.data_dir << "': no such folder (put the Table-I "
              << "sequences in one folder; README.md lists the files)\n";
    return 2;
  }
  if (o.twins.empty()) throw std::runtime_error("--twins: give at least one of ct-imu, gp-imu");
  std::set<std::string> seen;
  for (const std::string& t : o.twins) {
    if (t != "ct-imu" && t != "gp-imu") throw std::runtime_error("--twins: '" + t + "' is not ct-imu or gp-imu");
    if (!seen.insert(t).second) throw std::runtime_error("--twins: '" + t + "' given twice");
  }
  if (o.jobs < 1) throw std::runtime_error("--jobs " + std::to_string(o.jobs) + ": must be at least 1");
  if (!(o.timeout_s >= 0) || !std::isfinite(o.timeout_s))
    throw std::runtime_error("--timeout " + std::to_string(o.timeout_s) + ": must be a finite number >= 0");
  if (!(o.diverge_threshold_m > 0) || !std::isfinite(o.diverge_threshold_m))
    throw std::runtime_error("--diverge-threshold " + std::to_string(o.diverge_threshold_m) + ": must be a finite number > 0");
  const std::vector<Table1Sequence> seqs = selectedSequences(o.sequences);
  const Published pub = readPublished(o.published);

  const fs::path out(o.out), md = out / "table1.md", csv = out / "table1.csv", manifest = out / "manifest.json";
  if (!o.force) {
    for (const fs::path& f : {md, csv})
      if (fs::exists(f)) {
        std::cerr << "gpeio table1: '" << f.string() << "' exists; pass --force to replace it\n";
        return 2;
      }
    if (fs::exists(out) && !fs::is_directory(out)) {
      std::cerr << "gpeio table1: --out '" << o.out << "' exists and is not a folder\n";
      return 2;
    }
    if (fs::is_directory(out) && !fs::is_empty(out) && !fs::exists(manifest)) {
      std::cerr << "gpeio table1: --out '" << o.out << "' exists and is not a table1 folder (no "
                << "manifest.json); pass --force to use it\n";
      return 2;
    }
  }

  std::vector<SequencePlan> plans;
  std::size_t found = 0;
  for (const Table1Sequence& s : seqs) {
    const SequenceLocation loc = locateSequence(o.data_dir, s);
    if (!loc.found) {
      std::cerr << "gpeio table1: " << s.name << ": "
                << (loc.problem.empty() ? "not found" : loc.problem) << "; looked for "
                << joinNames(loc.looked_for) << " in " << o.data_dir << "\n";
      plans.push_back({s, loc, {}, "camera", "", ""});
      continue;
    }
    plans.push_back(planSequence(o, s, loc));
    if (!plans.back().error.empty())
      std::cerr << "gpeio table1: " << s.name << ": " << plans.back().error << "\n";
    else
      ++found;
  }
  if (found == 0) {
    std::cerr << "gpeio table1: no Table-I sequence found and readable in " << o.data_dir
              << " (see the lines above); nothing written\n";
    return 4;
  }
  Table1Runner runner(o, std::move(plans));
  fs::create_directories(out);
  fs::remove(md), fs::remove(csv);  // only with --force (checked above): the new table replaces them
  tools::study::writeFileAtomic(manifest.string(), manifestJson(o, runner, "running").dump(2) + "\n");
  std::cerr << "gpeio table1: " << found << " of " << seqs.size() << " sequences found, "
            << runner.runCount() << " runs (" << joinNames(o.twins) << "), " << o.jobs
            << " at a time -> " << o.out << "\n";

  const int code = runner.runAll();
  if (code == 130) {
    std::cerr << "gpeio table1: interrupted; no table written (the finished runs are in " << o.out
              << "; rerun the same command to redo them all)\n";
    tools::study::writeFileAtomic(manifest.string(), manifestJson(o, runner, "interrupted").dump(2) + "\n");
    return 130;
  }
  if (code != 0) return code;
  tools::study::writeFileAtomic(csv.string(), tableCsv(o, runner, pub));
  tools::study::writeFileAtomic(md.string(), tableMarkdown(o, runner, pub));
  tools::study::writeFileAtomic(manifest.string(), manifestJson(o, runner, "complete").dump(2) + "\n");
  std::cerr << "gpeio table1: wrote " << md.string() << " and " << csv.string() << "\n";
  return 0;
}

}  // namespace gpeio::harness

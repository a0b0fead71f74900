// The data of gpeio report (see report_data.h): per-pose errors, 3-sigma bounds and NEES of
// a run, the rows and Monte-Carlo NEES of a study, as CSV files plus their manifest entries.
#include "gpeio/harness/report_data.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "gpeio/core/io/output_file.h"
#include "gpeio/harness/study_exec.h"

namespace gpeio::harness {

void relativePaths(nlohmann::json* j, const std::filesystem::path& base) {
  namespace fs = std::filesystem;
  if (j->is_object() || j->is_array()) {
    for (auto& v : *j) relativePaths(&v, base);
    return;
  }
  if (!j->is_string()) return;
  const std::string s = j->get<std::string>();
  if (s.empty() || s.front() != '/' || s.find('\n') != std::string::npos) return;
  std::error_code ec;
  const fs::path from = fs::weakly_canonical(fs::absolute(base), ec);
  const fs::path to = ec ? fs::path(s) : fs::weakly_canonical(fs::path(s), ec);
  if (ec) return;
  const fs::path r = to.lexically_relative(from);
  if (!r.empty()) *j = r.string();
}

}  // namespace gpeio::harness

#if GPEIO_HAVE_EVAL
namespace gpeio::harness {

namespace fs = std::filesystem;
using json = nlohmann::json;
namespace study = tools::study;

namespace {


/// Per-pose CSV of one run: aligned estimate and ground truth, errors in the ground-truth
/// world frame, 1-sigma from the covariance (rotated the same way), NEES. Returns a summary.
json gatherRun(const fs::path& run_dir, const fs::path& dataset, const fs::path& out,
               const std::string& tag, eval::AlignMethod align,
               std::vector<eval::NeesSample>* nees_out = nullptr) {
  using namespace gpeio::eval;
  // The same ground truth as gpeio montecarlo's eval step (Hermite with groundtruth_full.txt).
  const GroundTruthTrajectory truth = readGroundTruthFile(study::datasetGroundTruth(dataset.string()));
  const auto& gt = truth.poses;
  const auto est = readPoseFile((run_dir / "trajectory.txt").string());
  std::vector<StampedCovariance> cov;
  const bool has_cov = fs::exists(run_dir / "covariance.txt");
  if (has_cov) cov = readCovarianceFile((run_dir / "covariance.txt").string());
  EvalConfig cfg;
  cfg.alignment.method = align;
  cfg.nees_alignment = NeesAlignment::Headline;  // the plots' errors, sigmas and NEES agree
  const EvalResult r = evaluate(gt, est, cfg, has_cov ? &cov : nullptr, truth.ratesOrNull());
  const Association as = associate(gt, est, cfg.association, truth.ratesOrNull());
  const auto aligned = applyAlignment(r.windowed.alignment, as.est);
  std::map<Timestamp, const Mat6*> cov_at;
  for (const auto& c : cov) cov_at[c.t_ns] = &c.P;
  std::map<Timestamp, NeesSample> nees_at;
  for (const auto& n : r.nees) nees_at[n.t_ns] = n;
  const std::string csv = tag + "_errors.csv";
  io::OutputFile file((out / csv).string());
  std::ostream& f = file.stream();
  f << "t_s,est_x,est_y,est_z,gt_x,gt_y,gt_z,err_x,err_y,err_z,err_norm,sig_x,sig_y,sig_z,"
       "err_yaw_deg,sig_yaw_deg,err_rot_deg,nees_pos,nees_ori,nees_pose\n";
  const double deg = 180.0 / M_PI;
  const Timestamp t0 = as.est.empty() ? 0 : as.est.front().t_ns;
  for (size_t k = 0; k < aligned.size(); ++k) {
    const Timestamp t = as.est[k].t_ns;
    const Vec3 pe = aligned[k].T_w_b.translation(), pg = as.gt[k].T_w_b.translation();
    const Vec3 e = pg - pe;
    const Mat3 R = aligned[k].T_w_b.so3().matrix();
    const Vec3 phi = (aligned[k].T_w_b.so3().inverse() * as.gt[k].T_w_b.so3()).log();
    const Vec3 ew = R * phi;  // small-angle rotation error in the world frame
    f << toSeconds(t - t0) << "," << pe.x() << "," << pe.y() << "," << pe.z() << "," << pg.x()
      << "," << pg.y() << "," << pg.z() << "," << e.x() << "," << e.y() << "," << e.z() << ","
      << e.norm() << ",";
    // the covariance is indexed by the raw estimate time (est_index keeps the stamp)
    const auto c = cov_at.find(t);
    if (c != cov_at.end()) {
      const double s2 = r.windowed.alignment.scale * r.windowed.alignment.scale;
      const Mat3 Sp = s2 * R * c->second->topLeftCorner<3, 3>() * R.transpose();
      const Mat3 So = R * c->second->bottomRightCorner<3, 3>() * R.transpose();
      f << std::sqrt(Sp(0, 0)) << "," << std::sqrt(Sp(1, 1)) << "," << std::sqrt(Sp(2, 2)) << ","
        << ew.z() * deg << "," << std::sqrt(So(2, 2)) * deg << ",";
    } else {
      f << ",,," << ew.z() * deg << ",,";
    }
    f << phi.norm() * deg << ",";
    const auto n = nees_at.find(t);
    if (n != nees_at.end()) f << n->second.pos << "," << n->second.ori << "," << n->second.pose << "\n";
    else f << ",,\n";
  }
  file.commit();
  if (nees_out) *nees_out = r.nees;
  json j = json::parse(toJson(r, false));
  const NeesBand b3 = neesBand(3, 1), b6 = neesBand(6, 1);
  return {{"errors_csv", csv},
          {"t0_s", toSeconds(t0)},
          {"eval", j},
          {"has_cov", has_cov},
          {"band3_1run", {b3.lo, b3.hi}},
          {"band6_1run", {b6.lo, b6.hi}},
          {"align_window_s", toSeconds(cfg.alignment.window_ns)},
          {"align", eval::toString(cfg.alignment.method)}};
}

}  // namespace

json runSection(const fs::path& run_dir, const fs::path& out, const std::string& tag,
                eval::AlignMethod align, std::vector<eval::NeesSample>* nees) {
  const json rj = json::parse(std::ifstream(run_dir / "run.json"));
  const fs::path dataset = rj.value("dataset", "");
  if (dataset.empty() || !fs::exists(dataset / "groundtruth.txt")) {
    throw std::runtime_error((run_dir / "run.json").string() + ": dataset '" + dataset.string() +
                             "' has no groundtruth.txt");
  }
  json j = gatherRun(run_dir, dataset, out, tag, align, nees);
  j["run"] = rj;
  j["run_dir"] = fs::absolute(run_dir).string();
  j["tag"] = tag;
  if (fs::exists(run_dir / "timing.csv")) j["timing_csv"] = fs::absolute(run_dir / "timing.csv").string();
  if (fs::exists(run_dir / "failures.txt")) j["failures_txt"] = fs::absolute(run_dir / "failures.txt").string();
  return j;
}

/// Study: results rows, one representative run per (scene, method) and the Monte-Carlo NEES
/// of the first sweep point of each (scene, method) over its seeds.
json studySection(const fs::path& dir, const fs::path& out, eval::AlignMethod align) {
  json s = json::parse(std::ifstream(dir / "study.json"));
  auto rows = study::readResults((dir / "results.jsonl").string(), false);
  std::stable_sort(rows.begin(), rows.end(), [](const json& a, const json& b) {
    return a.value("index", 0LL) < b.value("index", 0LL);
  });  // rows are appended in completion order
  study::writeResultsJsonl((out / "results.jsonl").string(), rows);
  std::map<std::string, std::vector<const json*>> groups;  // scene|method|params -> rows
  std::vector<std::string> order;
  for (const json& r : rows) {
    const std::string key = r.value("scene", "") + "|" + r.value("method", "") + "|" +
                            r.value("params", json::object()).dump();
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&r);
  }
  json reps = json::array(), mc = json::array();
  std::map<std::string, bool> have_rep;
  for (const std::string& key : order) {
    const std::string sm = key.substr(0, key.find('|', key.find('|') + 1));
    if (have_rep[sm]) continue;  // first sweep point (in run order) of this scene|method
    have_rep[sm] = true;
    std::vector<std::vector<eval::NeesSample>> nees_runs;
    std::vector<std::string> ids;
    for (const json* r : groups[key]) {
      if (r->value("status", "") != "ok") continue;
      const fs::path rd = dir / r->value("run_dir", "");
      if (!fs::exists(rd / "run" / "run.json")) continue;
      std::vector<eval::NeesSample> nees;
      try {
        const std::string tag = "run_" + r->value("id", "");
        json sec = runSection(rd / "run", out, tag, align, &nees);
        if (ids.empty()) reps.push_back(sec);
        if (!nees.empty()) nees_runs.push_back(nees), ids.push_back(r->value("id", ""));
      } catch (const io::OutputError&) {
        throw;  // a full disk stops the report; an unreadable run is only skipped
      } catch (const std::exception& e) {
        std::cerr << "gpeio report: skipping " << rd.string() << ": " << e.what() << "\n";
      }
    }
    if (nees_runs.empty()) continue;
    try {
      const eval::MonteCarloNees m = eval::monteCarloNees(nees_runs);
      const std::string csv = "mcnees_" + std::to_string(mc.size()) + ".csv";
      io::OutputFile file((out / csv).string());
      std::ostream& f = file.stream();
      f << "t_s,pos,ori,pose\n";
      for (size_t k = 0; k < m.t_ns.size(); ++k) {
        f << toSeconds(m.t_ns[k] - m.t_ns.front()) << "," << m.pos[k] << "," << m.ori[k] << ","
          << m.pose[k] << "\n";
      }
      file.commit();
      mc.push_back({{"group", key}, {"csv", csv}, {"runs", m.runs}, {"ids", ids},
                    {"band3", {m.band3.lo, m.band3.hi}}, {"band6", {m.band6.lo, m.band6.hi}},
                    {"mean_pos", m.mean_pos}, {"mean_ori", m.mean_ori},
                    {"frac_pos_in_band", m.frac_pos_in_band}, {"frac_ori_in_band", m.frac_ori_in_band}});
    } catch (const io::OutputError&) {
      throw;
    } catch (const std::exception& e) {
      std::cerr << "gpeio report: no Monte-Carlo NEES for " << key << ": " << e.what() << "\n";
    }
  }
  s.erase("runs");
  return {{"study", s}, {"results_jsonl", "results.jsonl"}, {"examples", reps}, {"mc_nees", mc},
          {"n_rows", rows.size()}};
}

}  // namespace gpeio::harness
#endif

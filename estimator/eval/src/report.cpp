// JSON and text renderings of evaluation results (strings only; tools write the files).
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gpeio/eval/evaluate.h"

namespace gpeio::eval {
namespace {

using nlohmann::json;

json statsJson(const ErrorStats& s) {
  return {{"n", s.n}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std}, {"min", s.min}, {"max", s.max}};
}

json alignJson(const AlignmentResult& a) {
  const auto& q = a.T_gt_est.quat();
  const auto& t = a.T_gt_est.translation();
  return {{"requested", toString(a.requested)},
          {"method_used", a.method_used},
          {"fallback", a.fallback},
          {"note", a.note},
          {"scale", a.scale},
          {"t_gt_est_xyz", {t.x(), t.y(), t.z()}},
          {"q_gt_est_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"n_used", a.n_used},
          {"t_begin_ns", a.t_begin_ns},
          {"t_end_ns", a.t_end_ns},
          {"principal_std_m", {a.principal_std_m(0), a.principal_std_m(1), a.principal_std_m(2)}},
          {"horizontal_std_m", a.horizontal_std_m},
          {"fit_residual_m", a.fit_residual_m},
          {"rotation_vs_orientations_deg", a.rotation_vs_orientations_deg}};
}

json absJson(const AbsoluteResult& r, bool per_pose) {
  json j = {{"alignment", alignJson(r.alignment)},
            {"trans_m", statsJson(r.trans_m)},
            {"rot_deg", statsJson(r.rot_deg)},
            {"trans_rmse_pct_of_length", r.trans_rmse_pct},
            {"trans_mean_pct_of_length", r.trans_mean_pct}};
  if (per_pose) {
    j["trans_per_pose_m"] = r.trans_per_pose_m;
    j["rot_per_pose_deg"] = r.rot_per_pose_deg;
  }
  return j;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void absRow(std::ostringstream& o, const char* label, const AbsoluteResult& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "  %-26s %9.4f %9.4f %9.4f %8.3f %8.3f %9.3f %9.3f\n", label,
                r.trans_m.rmse, r.trans_m.mean, r.trans_m.max, r.trans_rmse_pct,
                r.trans_mean_pct, r.rot_deg.rmse, r.rot_deg.mean);
  o << buf;
  o << "  " << std::string(26, ' ') << " alignment " << r.alignment.method_used << " on "
    << r.alignment.n_used << " poses ["
    << fmt("%.3f", toSeconds(r.alignment.t_begin_ns)) << ", "
    << fmt("%.3f", toSeconds(r.alignment.t_end_ns)) << "] s";
  if (r.alignment.scale != 1.0) o << ", scale " << fmt("%.5f", r.alignment.scale);
  if (r.alignment.rotation_vs_orientations_deg > 0)
    o << ", " << fmt("%.2f", r.alignment.rotation_vs_orientations_deg)
      << " deg from the orientations' rotation";
  o << "\n";
  if (r.alignment.rotation_vs_orientations_deg > 1.0)
    o << "  " << std::string(26, ' ') << " WARNING: the position fit's rotation is "
      << fmt("%.1f", r.alignment.rotation_vs_orientations_deg)
      << " deg from the one the window's orientations give (a window too small for its"
         " position errors, or orientations off); rotation errors of that size after this"
         " alignment may be the fit's own\n";
  if (r.alignment.fallback) o << "  " << std::string(26, ' ') << " FALLBACK: " << r.alignment.note << "\n";
}

}  // namespace

std::string toJson(const EvalResult& r, bool per_pose) {
  json j;
  j["format"] = "gpeio eval v1";
  j["association"] = {{"method", r.association_method}, {"n_est", r.n_est}, {"n_gt", r.n_gt},
                      {"n_matched", r.n_matched}, {"n_unmatched", r.n_unmatched},
                      {"max_abs_dt_ns", r.max_abs_dt_ns}, {"t_first_ns", r.t_first_ns},
                      {"t_last_ns", r.t_last_ns}, {"duration_s", r.duration_s}};
  j["path_length_m"] = r.path_length_m;
  j["path_length_matched_m"] = r.path_length_matched_m;
  j["windowed"] = absJson(r.windowed, per_pose);
  j["ate_all_se3"] = absJson(r.ate, per_pose);
  json rel = json::array();
  for (const auto& e : r.relative)
    rel.push_back({{"length_m", e.length_m}, {"length_pct", e.length_pct},
                   {"trans_m", statsJson(e.trans_m)}, {"trans_pct", statsJson(e.trans_pct)},
                   {"yaw_deg", statsJson(e.yaw_deg)}, {"gravity_deg", statsJson(e.gravity_deg)},
                   {"rot_deg", statsJson(e.rot_deg)}});
  j["relative"] = rel;
  if (r.has_nees) {
    j["nees"] = {{"n_steps", r.nees_summary.n_steps}, {"n_missing_cov", r.nees_missing},
                 {"mean_pos", r.nees_summary.mean_pos}, {"mean_ori", r.nees_summary.mean_ori},
                 {"mean_pose", r.nees_summary.mean_pose},
                 {"alignment", r.nees_alignment.method_used}};
    if (per_pose) {
      json t = json::array(), p = json::array(), o = json::array(), x = json::array();
      for (const auto& s : r.nees) t.push_back(s.t_ns), p.push_back(s.pos), o.push_back(s.ori), x.push_back(s.pose);
      j["nees"]["t_ns"] = t, j["nees"]["pos"] = p, j["nees"]["ori"] = o, j["nees"]["pose"] = x;
    }
  }
  if (per_pose) j["t_ns"] = r.t_ns;
  return j.dump(2);
}

std::string toJson(const MonteCarloNees& mc, bool per_step) {
  json j = {{"format", "gpeio mc-nees v1"}, {"runs", mc.runs}, {"confidence", mc.confidence},
            {"n_steps", mc.t_ns.size()}, {"mean_pos", mc.mean_pos}, {"mean_ori", mc.mean_ori},
            {"mean_pose", mc.mean_pose}, {"band3", {mc.band3.lo, mc.band3.hi}},
            {"band6", {mc.band6.lo, mc.band6.hi}}, {"frac_pos_in_band", mc.frac_pos_in_band},
            {"frac_ori_in_band", mc.frac_ori_in_band}, {"frac_pose_in_band", mc.frac_pose_in_band}};
  if (per_step) {
    j["t_ns"] = mc.t_ns;
    j["pos"] = mc.pos;
    j["ori"] = mc.ori;
    j["pose"] = mc.pose;
  }
  return j.dump(2);
}

std::string toText(const EvalResult& r) {
  std::ostringstream o;
  o << "Association: " << r.association_method << ", " << r.n_matched << " of " << r.n_est
    << " estimate poses matched (" << r.n_unmatched << " unmatched, max |dt| "
    << fmt("%.2f", r.max_abs_dt_ns * 1e-6) << " ms), span " << fmt("%.3f", r.duration_s)
    << " s, ground-truth path length " << fmt("%.3f", r.path_length_m) << " m (matched poses "
    << fmt("%.3f", r.path_length_matched_m) << " m)\n\n";
  o << "Absolute errors            RMSE[m]   mean[m]    max[m]  RMS[%L] mean[%L]  rotRMS[deg] rotMean\n";
  absRow(o, "configured alignment", r.windowed);
  absRow(o, "ATE (SE3 on all poses)", r.ate);
  if (!r.relative.empty()) {
    o << "\nRelative errors (rpg_trajectory_evaluation style)\n"
      << "  length[m]  (%L)   pairs  trans RMSE[m]  trans mean[m]  mean[%len]  yaw mean[deg]  rot mean[deg]\n";
    for (const auto& e : r.relative) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "  %9.2f %5.1f %7zu %14.4f %14.4f %11.3f %14.3f %14.3f\n",
                    e.length_m, e.length_pct, e.trans_m.n, e.trans_m.rmse, e.trans_m.mean,
                    e.trans_pct.mean, e.yaw_deg.mean, e.rot_deg.mean);
      o << buf;
    }
  }
  if (r.has_nees) {
    o << "\nNEES (single run, time-averaged over " << r.nees_summary.n_steps << " poses, "
      << r.nees_missing << " without covariance): position " << fmt("%.3f", r.nees_summary.mean_pos)
      << " (expect 3), orientation " << fmt("%.3f", r.nees_summary.mean_ori)
      << " (expect 3), pose " << fmt("%.3f", r.nees_summary.mean_pose) << " (expect 6); "
      << "alignment " << r.nees_alignment.method_used << "\n";
  }
  return o.str();
}

std::string toText(const MonteCarloNees& mc) {
  std::ostringstream o;
  o << "Monte-Carlo NEES over " << mc.runs << " runs, " << mc.t_ns.size() << " common steps ("
    << fmt("%.0f", mc.confidence * 100) << " % two-sided bands)\n"
    << "  position    " << fmt("%.3f", mc.mean_pos) << "  band [" << fmt("%.3f", mc.band3.lo) << ", "
    << fmt("%.3f", mc.band3.hi) << "]  steps in band " << fmt("%.1f", 100 * mc.frac_pos_in_band) << " %\n"
    << "  orientation " << fmt("%.3f", mc.mean_ori) << "  band [" << fmt("%.3f", mc.band3.lo) << ", "
    << fmt("%.3f", mc.band3.hi) << "]  steps in band " << fmt("%.1f", 100 * mc.frac_ori_in_band) << " %\n"
    << "  pose (6dof) " << fmt("%.3f", mc.mean_pose) << "  band [" << fmt("%.3f", mc.band6.lo) << ", "
    << fmt("%.3f", mc.band6.hi) << "]  steps in band " << fmt("%.1f", 100 * mc.frac_pose_in_band) << " %\n";
  return o.str();
}

}  // namespace gpeio::eval

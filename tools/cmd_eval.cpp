// gpeio eval: trajectory accuracy (aligned absolute errors, ATE, relative errors) and, given
// covariance files, NEES consistency of one or several (Monte-Carlo) runs against ground truth.
// Definitions: estimator/eval/README.md (gpeio/eval/evaluate.h).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/core/io/output_file.h"

#if GPEIO_HAVE_EVAL
#include "gpeio/eval/evaluate.h"
#endif

namespace gpeio::tools {

#if GPEIO_HAVE_EVAL
namespace {

struct EvalOptions {
  std::string gt, gt_format = "auto", est_format = "auto", align = "se3", assoc = "interp",
              nees_align = "gauge", gt_frame = "body", est_frame = "body";
  std::string calib, dataset;  ///< where T_b_c comes from when the frames differ
  std::vector<std::string> est, cov;
  double window_s = 5.0, min_extent = 0.05, max_dt_s = 0.01, max_gap_s = 0.025, t_offset_s = 0.0;
  std::vector<double> rel_pct = {10, 20, 30, 40, 50}, rel_m;
  bool no_fallback = false, no_relative = false, per_pose = false, force = false;
  std::string json_out;
};

/// T_b_c from --calib (cam0's T_cam_imu) or else --dataset's calibration, and what it came from.
std::pair<SE3d, std::string> bodyToCamera(const EvalOptions& o) {
  if (!o.calib.empty()) {
    io::DatasetCalibration c;
    io::applyCalibrationFiles(c, "", {o.calib, ""});
    if (!c.extrinsics_known)
      throw std::runtime_error(o.calib + ": cam0 has no T_cam_imu (or T_B_C); --gt-frame and "
                               "--est-frame differ, so eval needs the camera-IMU transform");
    return {c.camera_imu.T_b_c, o.calib + " (--calib)"};
  }
  if (!o.dataset.empty()) {
    const io::DatasetCalibration c = io::openDataset(o.dataset)->calibration();
    if (!c.extrinsics_known)
      throw std::runtime_error(o.dataset + ": the dataset gives no camera-IMU transform (no "
                               "camera.yaml with T_cam_imu); give it with --calib FILE");
    return {c.camera_imu.T_b_c, "the dataset (" + o.dataset + ")"};
  }
  throw std::runtime_error("--gt-frame " + o.gt_frame + " and --est-frame " + o.est_frame +
                           " differ: give the camera-IMU transform with --calib FILE (Kalibr "
                           "camchain with T_cam_imu) or --dataset PATH");
}

int runEval(const EvalOptions& o) {
  namespace fs = std::filesystem;
  using namespace gpeio::eval;
  const PoseFrame gt_frame = parsePoseFrame(o.gt_frame, "--gt-frame");
  const PoseFrame est_frame = parsePoseFrame(o.est_frame, "--est-frame");
  if (!o.cov.empty() && o.cov.size() != o.est.size()) {
    std::cerr << "gpeio eval: give one --cov per --est (" << o.est.size() << " estimates, "
              << o.cov.size() << " covariance files)\n";
    return 2;
  }
  if (!o.json_out.empty() && fs::exists(o.json_out) && !o.force) {
    std::cerr << "gpeio eval: '" << o.json_out << "' exists; pass --force to overwrite\n";
    return 2;
  }
  EvalConfig cfg;
  cfg.alignment.method = parseAlignMethod(o.align);
  cfg.alignment.window_ns = o.window_s > 0 ? fromSecondsChecked(o.window_s, "--align-window") : 0;
  cfg.alignment.min_extent_m = o.min_extent;
  cfg.alignment.allow_fallback = !o.no_fallback;
  if (o.assoc == "nearest") cfg.association.method = AssociationMethod::Nearest;
  else if (o.assoc == "interp") cfg.association.method = AssociationMethod::Interpolate;
  else if (o.assoc == "linear") cfg.association.method = AssociationMethod::Linear;
  else throw std::runtime_error("--assoc must be nearest, interp or linear, got '" + o.assoc + "'");
  if (o.nees_align == "gauge") cfg.nees_alignment = NeesAlignment::Gauge;
  else if (o.nees_align == "same") cfg.nees_alignment = NeesAlignment::Headline;
  else throw std::runtime_error("--nees-align must be gauge or same, got '" + o.nees_align + "'");
  cfg.association.max_dt_ns = fromSecondsChecked(o.max_dt_s, "--max-dt");
  cfg.association.max_gap_ns = fromSecondsChecked(o.max_gap_s, "--max-gap");
  cfg.association.time_offset_ns = fromSecondsChecked(o.t_offset_s, "--t-offset");
  cfg.relative.lengths_pct = o.rel_pct;
  cfg.relative.lengths_m = o.rel_m;
  cfg.compute_relative = !o.no_relative;

  // The estimate is converted to the ground truth's frame (T_w_c = T_w_b T_b_c or back).
  SE3d T_est_gt;  // T_x_y from the estimate's frame x to the ground truth's y
  std::string frames = std::string("frames: estimate ") + toString(est_frame) +
                       ", ground truth " + toString(gt_frame);
  if (gt_frame != est_frame) {
    const auto [T_b_c, from] = bodyToCamera(o);
    T_est_gt = est_frame == PoseFrame::Body ? T_b_c : T_b_c.inverse();
    frames += " (the estimate is converted with T_b_c from " + from + ")";
  }
  const GroundTruthTrajectory truth = readGroundTruthFile(o.gt, parsePoseFileFormat(o.gt_format));
  const auto& gt = truth.poses;
  std::cout << "ground truth: " << o.gt << " (" << gt.size() << " poses, format "
            << toString(o.gt_format == "auto" ? detectPoseFileFormat(o.gt)
                                              : parsePoseFileFormat(o.gt_format))
            << ")\nassociation: "
            << associationName(cfg.association.method, truth.ratesOrNull() != nullptr)
            << (truth.rates.empty() ? "" : " (the ground truth carries v_w and omega_b)")
            << "\n" << frames << "\nalignment: " << o.align;
  if (o.window_s > 0) std::cout << " fitted on the first " << o.window_s << " s\n";
  else std::cout << " fitted on all poses\n";
  nlohmann::json runs = nlohmann::json::array();
  std::vector<std::vector<NeesSample>> nees_runs;
  for (std::size_t i = 0; i < o.est.size(); ++i) {
    auto est = readPoseFile(o.est[i], parsePoseFileFormat(o.est_format));
    std::vector<StampedCovariance> cov;
    if (!o.cov.empty()) cov = readCovarianceFile(o.cov[i]);
    if (gt_frame != est_frame) {
      est = changePoseFrame(est, T_est_gt);
      cov = changeCovarianceFrame(cov, T_est_gt);
    }
    const EvalResult r =
        evaluate(gt, est, cfg, o.cov.empty() ? nullptr : &cov, truth.ratesOrNull());
    std::cout << "\n=== estimate " << o.est[i] << " ===\n" << toText(r);
    auto j = nlohmann::json::parse(toJson(r, o.per_pose));
    j["estimate_file"] = o.est[i];
    j["ground_truth_file"] = o.gt;
    j["ground_truth_frame"] = toString(gt_frame);
    j["estimate_frame"] = toString(est_frame);
    if (!o.cov.empty()) j["covariance_file"] = o.cov[i];
    runs.push_back(j);
    if (r.has_nees) nees_runs.push_back(r.nees);
  }
  nlohmann::json out;
  if (runs.size() == 1) {
    out = runs[0];
  } else {
    out["format"] = "gpeio eval-multi v1";
    out["runs"] = runs;
    double w = 0, m = 0, a = 0;
    for (const auto& j : runs) {
      w += j["windowed"]["trans_m"]["rmse"].get<double>();
      m += j["windowed"]["trans_mean_pct_of_length"].get<double>();
      a += j["ate_all_se3"]["trans_m"]["rmse"].get<double>();
    }
    const double n = static_cast<double>(runs.size());
    out["mean_over_runs"] = {{"windowed_trans_rmse_m", w / n}, {"windowed_trans_mean_pct", m / n},
                             {"ate_rmse_m", a / n}};
    std::cout << "\nmean over " << runs.size() << " runs: windowed RMSE " << w / n
              << " m, MPE " << m / n << " %, ATE RMSE " << a / n << " m\n";
  }
  if (!nees_runs.empty()) {
    const MonteCarloNees mc = monteCarloNees(nees_runs);
    std::cout << "\n" << toText(mc);
    out["mc_nees"] = nlohmann::json::parse(toJson(mc, o.per_pose));
  }
  if (!o.json_out.empty()) {
    io::writeTextFile(o.json_out, out.dump(2) + "\n");  // complete or not there
    std::cout << "\nwrote " << o.json_out << "\n";
  }
  return 0;
}

}  // namespace

void registerEval(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto o = std::make_shared<EvalOptions>();
  auto* cmd = app.add_subcommand(
      "eval", "Trajectory accuracy (aligned position/rotation error, ATE, relative error) and NEES");
  cmd->add_option("--gt", o->gt, "Ground truth: TUM, ECD groundtruth.txt, EuRoC data.csv, "
                                 "simulator groundtruth_full.txt, or a ROS bag's PoseStamped / "
                                 "Odometry topic (FILE.bag or FILE.bag:/topic)")
      ->required()
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            const std::string f = eval::bagPathAndTopic(s).first;
            return std::filesystem::is_regular_file(f) ? "" : "no such file: '" + f + "'";
          },
          "FILE"));
  cmd->add_option("--est", o->est, "Estimate file(s) (TUM 't_s px py pz qx qy qz qw'); repeat "
                                   "for Monte-Carlo runs")->required()->check(CLI::ExistingFile);
  cmd->add_option("--cov", o->cov, "Covariance file(s), one per --est (gpeio pose covariance v1)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--gt-format", o->gt_format, "auto|tum|csv|euroc|full|bag")->capture_default_str();
  cmd->add_option("--gt-frame", o->gt_frame,
                  "body|camera: the frame the ground truth's poses are of (simulator, EuRoC: "
                  "body; ECD, MVSEC: camera; estimator/core/calib/README.md)")
      ->capture_default_str();
  cmd->add_option("--est-frame", o->est_frame,
                  "body|camera: the estimate's frame (gpeio run writes body unless --frame camera)")
      ->capture_default_str();
  cmd->add_option("--calib", o->calib,
                  "Kalibr camchain with T_cam_imu: T_b_c for converting between the frames")
      ->check(CLI::ExistingFile);
  cmd->add_option("--dataset", o->dataset,
                  "Dataset whose calibration gives T_b_c (instead of --calib)");
  cmd->add_option("--est-format", o->est_format, "auto|tum|csv|euroc|full")->capture_default_str();
  cmd->add_option("--align", o->align, "se3|posyaw|sim3|none|se3-first|posyaw-first")->capture_default_str();
  cmd->add_option("--align-window", o->window_s, "Alignment window from the first matched pose [s]; <= 0: all poses")->capture_default_str()->check(finiteIn(-1e9, 1e9));
  cmd->add_option("--min-extent", o->min_extent, "Position spread [m] below which a position-only fit is degenerate")->capture_default_str()->check(finiteIn(0, 1e9));
  cmd->add_option("--nees-align", o->nees_align,
                  "gauge|same: NEES under the first pose's yaw and position (posyaw-first; none "
                  "stays none), the estimator's gauge, or under --align itself")
      ->capture_default_str();
  cmd->add_flag("--no-fallback", o->no_fallback, "Fail instead of falling back to an orientation-based fit");
  cmd->add_option("--assoc", o->assoc,
                  "nearest|interp|linear: interp is cubic Hermite when the ground truth carries "
                  "velocities (groundtruth_full.txt), else linear/SLERP; linear forces linear/SLERP")
      ->capture_default_str();
  cmd->add_option("--max-dt", o->max_dt_s, "nearest: max |t_gt - t_est| [s]")->capture_default_str()->check(finiteIn(0, 1e6));
  cmd->add_option("--max-gap", o->max_gap_s, "interp, linear: max ground-truth gap bridged [s]")->capture_default_str()->check(finiteIn(0, 1e6));
  cmd->add_option("--t-offset", o->t_offset_s, "Added to estimate times before matching [s]")->capture_default_str()->check(finiteIn(-1e9, 1e9));
  cmd->add_option("--rel-pct", o->rel_pct, "Relative-error lengths, % of the path length")->delimiter(',')->check(finiteIn(0, 100, true));
  cmd->add_option("--rel-lengths", o->rel_m, "Relative-error lengths in metres (overrides --rel-pct)")->delimiter(',')->check(finiteIn(0, 1e9, true));
  cmd->add_flag("--no-relative", o->no_relative, "Skip the relative errors");
  cmd->add_option("--json", o->json_out, "Write the results as JSON to this file");
  cmd->add_flag("--per-pose", o->per_pose, "Include per-pose errors (and per-step NEES) in the JSON");
  cmd->add_flag("--force", o->force, "Overwrite an existing --json file");
  cmd->callback([o, result] { result->exit_code = runEval(*o); });
}
#else
void registerEval(CLI::App& app, std::shared_ptr<CommandResult> result) {
  registerUnavailable(app, result, "eval", "gpeio::eval");
}
#endif

}  // namespace gpeio::tools

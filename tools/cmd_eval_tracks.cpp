// gpeio eval-tracks --dataset DIR --tracks FILE --out DIR2 [--force]
// Accuracy of feature tracks on a simulated ECD folder (gpeio simulate output). Each track
// follows a surface point of the scene; it is found by back-projecting pixels around the
// track's first observation from the ground-truth camera pose (T_w_c = T_w_b * T_b_c,
// groundtruth.txt interpolated, camera.yaml) into the scene meshes (scene_effective.yaml,
// simulator RayCaster):
//   --anchor best (default): the rays through a 5 x 5 grid of pixels 0.5 px apart centred on
//     the first observation give up to 25 surface points; the tracked point is the one whose
//     ground-truth projections fit the track best (least mean distance over its later
//     observations). At a silhouette corner the first observation's own error can put its
//     ray on the other surface (box vs floor); the grid lets the evaluation pick the surface
//     the track actually follows. A track that slides still shows its error: no fixed point
//     within 1 px of its start explains a slide.
//   --anchor first: the hit of the first observation's ray alone (the old definition; it
//     counts the first observation's error in every later one).
// The track error is the pixel distance between each later observation and the tracked
// point's projection (distorted pixels, as measured). Tracks whose rays all miss the geometry
// are counted and skipped. Lifetime = last - first observation time. Validation: the
// simulator's ideal tracks (exact projections + N(0, sigma^2) pixel noise) score about
// sigma sqrt(pi/2) (0.63 px at sigma 0.5) with the default anchor on every scene (test
// frontend.eval_tracks_ideal). Writes DIR2/track_accuracy.json and prints a table.
// --details also writes track_errors.csv (every later observation) and track_first_errors.csv
// (each track's first observation against the point refined on the later ones alone, with the
// true image velocity there): the first observation's own error, which the anchor hides.
// --patch-depths H adds to each track_errors.csv row patch_depth_step, the largest relative step
// of the scene's camera depth between neighbouring rays of a 9 x 9 grid spanning +-H px about the
// row's true pixel: well above 0.1, a patch of half-size H straddles an occlusion edge.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>

#include "commands.h"
#include "run_setup.h"

#if defined(GPEIO_HAVE_FRONTEND) && defined(GPEIO_HAVE_SIMULATOR) && defined(GPEIO_HAVE_EVAL)
#include <nlohmann/json.hpp>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/eval/association.h"
#include "gpeio/sim/ground_truth.h"
#include "gpeio/sim/scene.h"

namespace gpeio::tools {
namespace {

namespace fs = std::filesystem;

struct EvalTracksOpts {
  std::string dataset, tracks, out;
  bool force = false, details = false;
  std::string anchor = "best";
  io::CalibrationFiles calib;  ///< --calib / --imu-calib over camera.yaml
  double max_error_px = 20;  ///< observations farther than this count as "lost" (reported)
  double patch_depths_px = 0;  ///< --patch-depths: half-size of the depth grid (0: not written)
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

int runEvalTracks(const EvalTracksOpts& o) {
  const io::EcdFolder folder = io::findEcdFolder(o.dataset);
  const fs::path scene_path = fs::path(o.dataset) / "scene_effective.yaml";
  for (const auto& [name, p] : {std::pair<std::string, std::string>{"groundtruth.txt", folder.groundtruth},
                                {"camera.yaml", folder.camera_yaml}})
    if (p.empty() && !(name == "camera.yaml" && !o.calib.camchain.empty())) {
      std::cerr << "gpeio eval-tracks: " << (fs::path(o.dataset) / name).string() << ": missing\n";
      return 2;
    }
  if (!fs::exists(scene_path)) {
    std::cerr << "gpeio eval-tracks: " << scene_path.string()
              << ": missing (needs a simulated dataset)\n";
    return 2;
  }
  const fs::path out(o.out), json_path = out / "track_accuracy.json";
  if (fs::exists(json_path) && !o.force) {
    std::cerr << "gpeio eval-tracks: '" << json_path.string() << "' exists; pass --force\n";
    return 2;
  }
  io::DatasetOpenOptions open;
  open.calibration = o.calib;  // --calib / --imu-calib by openDataset's rule, as track and run
  std::string sources;
  open.calibration_sources = &sources;
  const io::DatasetCalibration dataset_calib = io::openDataset(o.dataset, open)->calibration();
  std::cerr << "gpeio eval-tracks: calibration\n" << indentLines(sources, "  ");
  if (!dataset_calib.has_camera) throw std::runtime_error(o.dataset + ": no camera");
  const CameraImuCalib* calib = &dataset_calib.camera_imu;
  const CameraModel& cam = calib->camera;
  const auto gt = io::readEcdGroundTruth(folder.groundtruth);
  if (gt.size() < 2) throw std::runtime_error(folder.groundtruth + ": fewer than 2 poses");
  const sim::SceneConfig scene = sim::loadScene(scene_path.string());
  const sim::RayCaster caster(scene.meshes);
  const Timestamp shift = fromSecondsChecked(calib->time_shift_s, "timeshift_cam_imu");

  auto poseAt = [&](Timestamp t_cam, SE3d* T_w_c) {
    const Timestamp t = t_cam + shift;
    if (t < gt.front().t_ns || t > gt.back().t_ns) return false;
    auto it = std::lower_bound(gt.begin(), gt.end(), t,
                               [](const StampedPose& p, Timestamp tt) { return p.t_ns < tt; });
    if (it == gt.begin()) ++it;
    *T_w_c = eval::interpolatePose(*(it - 1), *it, t) * calib->T_b_c;
    return true;
  };

  if (o.anchor != "best" && o.anchor != "first") {
    std::cerr << "gpeio eval-tracks: --anchor must be best or first, got '" << o.anchor << "'\n";
    return 2;
  }
  struct TrackAcc {
    bool valid = false;
    Vec3 p_w = Vec3::Zero();
    Timestamp t0 = 0, t1 = 0;
    int n = 0;
    double sum = 0;
    std::vector<FeatureObservation> obs;  ///< every observation, first one included
  };
  std::map<std::int64_t, TrackAcc> acc;
  std::vector<double> errs;
  size_t n_obs = 0, no_hit = 0, no_pose = 0, not_projected = 0, far = 0;
  io::TrackReader reader(o.tracks);
  FeatureObservation ob;
  while (reader.next(ob)) {
    ++n_obs;
    TrackAcc& a = acc[ob.feature_id];
    if (a.obs.empty()) a.t0 = ob.t_ns;
    a.t1 = ob.t_ns;
    a.obs.push_back(ob);
  }
  std::unique_ptr<io::OutputFile> det, first;  ///< --details: later rows; each track's first row
  if (o.details) {
    fs::create_directories(out);
    det = std::make_unique<io::OutputFile>((out / "track_errors.csv").string());
    det->stream() << "feature_id,t_ns,age_s,u,v,u_gt,v_gt,depth_m"
                  << (o.patch_depths_px > 0 ? ",patch_depth_step" : "") << "\n";
    first = std::make_unique<io::OutputFile>((out / "track_first_errors.csv").string());
    first->stream() << "feature_id,t_ns,next_dt_s,later_obs,u,v,u_gt,v_gt,vu_gt,vv_gt,depth_m,"
                       "later_mean_err_px\n";
  }
  const int half = o.anchor == "best" ? 2 : 0;  // grid of (2 half + 1)^2 pixels, 0.5 px apart
  // --patch-depths: the largest relative depth step between 4-neighbours of a 9 x 9 grid of rays
  // spanning +-H px about px, |z1 - z2| / min(z1, z2) (inf where one ray hits and the other misses).
  // A surface has small steps (a plane seen at 80 deg from its normal: about 0.1 for 3 px at
  // H = 12 and 200 px focal length); an occlusion edge between two surfaces the depth ratio
  // minus 1.
  auto patchDepthStep = [&](const SE3d& T_c_w, const Eigen::Vector2d& px) {
    const SE3d T_w_c = T_c_w.inverse();
    constexpr int kN = 9;
    double z[kN][kN];
    for (int iy = 0; iy < kN; ++iy) {
      for (int ix = 0; ix < kN; ++ix) {
        const Eigen::Vector2d d(ix - (kN - 1) / 2, iy - (kN - 1) / 2);
        const Vec3 b = cam.unprojectBearing(px + o.patch_depths_px / ((kN - 1) / 2) * d);
        double s = 0;
        z[iy][ix] = caster.intersect(T_w_c.translation(), T_w_c.so3() * b, 1e-3, 1e3, &s)
                        ? s * b.z() : std::numeric_limits<double>::infinity();
      }
    }
    double step = 0;
    auto pair = [&](double z1, double z2) {
      if (std::isinf(z1) && std::isinf(z2)) return;
      step = std::max(step, std::isinf(z1) || std::isinf(z2)
                                ? std::numeric_limits<double>::infinity()
                                : std::abs(z1 - z2) / std::min(z1, z2));
    };
    for (int iy = 0; iy < kN; ++iy)
      for (int ix = 0; ix < kN; ++ix) {
        if (ix + 1 < kN) pair(z[iy][ix], z[iy][ix + 1]);
        if (iy + 1 < kN) pair(z[iy][ix], z[iy + 1][ix]);
      }
    return step;
  };

  for (auto& [id, a] : acc) {
    SE3d T_w_c0;
    if (!poseAt(a.obs.front().t_ns, &T_w_c0)) {
      no_pose += a.obs.size();
      continue;
    }
    // Later observations with a ground-truth pose (the first one defines the point).
    std::vector<std::pair<const FeatureObservation*, SE3d>> later;
    for (size_t k = 1; k < a.obs.size(); ++k) {
      SE3d T;
      if (poseAt(a.obs[k].t_ns, &T)) later.emplace_back(&a.obs[k], T.inverse());
      else ++no_pose;
    }
    // Cost of the surface point seen at pixel px at the first observation's time: the summed
    // (capped) distance of its projections to the later observations. False: the ray misses.
    auto pointCost = [&](const Eigen::Vector2d& px, Vec3* p_w, double* cost) {
      const Vec3 dir = T_w_c0.so3() * cam.unprojectBearing(px);
      double s = 0;
      if (!caster.intersect(T_w_c0.translation(), dir, 1e-3, 1e3, &s)) return false;
      *p_w = T_w_c0.translation() + s * dir;
      *cost = 0;
      for (const auto& [obs, T_c_w] : later) {
        Eigen::Vector2d uv;
        *cost += cam.project(T_c_w * *p_w, &uv) ? std::min((uv - obs->pixel).norm(), o.max_error_px)
                                                : o.max_error_px;
      }
      return true;
    };
    double best_cost = 1e300;
    Eigen::Vector2d best_px = a.obs.front().pixel;
    for (int dy = -half; dy <= half; ++dy) {
      for (int dx = -half; dx <= half; ++dx) {
        const Eigen::Vector2d px = a.obs.front().pixel + 0.5 * Eigen::Vector2d(dx, dy);
        Vec3 p_w;
        double cost = 0;
        if (!pointCost(px, &p_w, &cost)) continue;
        if (cost < best_cost) best_cost = cost, a.p_w = p_w, a.valid = true, best_px = px;
      }
    }
    if (!a.valid) {
      ++no_hit;
      continue;
    }
    if (first && !later.empty()) {
      // The first observation's own error: the point is refined on the later observations
      // alone (pattern search from the best grid pixel down to 1/64 px), so the first
      // observation does not fix it and its error is not quantised to the 0.5 px grid.
      Vec3 p_ref = a.p_w;
      for (double step = 0.25; step >= 1.0 / 64; step *= 0.5) {
        for (bool moved = true; moved;) {
          moved = false;
          for (int k = 0; k < 8; ++k) {
            static const int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
            const Eigen::Vector2d px = best_px + step * Eigen::Vector2d(kDx[k], kDy[k]);
            Vec3 p_w;
            double cost = 0;
            if (pointCost(px, &p_w, &cost) && cost < best_cost) {
              best_cost = cost, best_px = px, p_ref = p_w, moved = true;
            }
          }
        }
      }
      const FeatureObservation& o0 = a.obs.front();
      const Vec3 p_c = T_w_c0.inverse() * p_ref;
      // True image velocity at t0 (central difference over +-1 ms), px/s.
      Eigen::Vector2d vel(std::nan(""), std::nan(""));
      SE3d Tm, Tp;
      Eigen::Vector2d um, up;
      const Timestamp h_ns = 1000000;
      if (poseAt(o0.t_ns - h_ns, &Tm) && poseAt(o0.t_ns + h_ns, &Tp) &&
          cam.project(Tm.inverse() * p_ref, &um) && cam.project(Tp.inverse() * p_ref, &up))
        vel = (up - um) / (2e-9 * double(h_ns));
      // best_px is the refined point's projection at t0 (its ray was cast from there).
      first->stream() << std::setprecision(10) << id << "," << o0.t_ns << "," << toSeconds(later.front().first->t_ns - o0.t_ns)
                      << "," << later.size() << "," << o0.pixel.x() << "," << o0.pixel.y() << ","
                      << best_px.x() << "," << best_px.y() << "," << vel.x() << "," << vel.y() << ","
                      << p_c.z() << "," << best_cost / double(later.size()) << "\n";
    }
    for (const auto& [obs, T_c_w] : later) {
      Eigen::Vector2d uv;
      const Vec3 p_c = T_c_w * a.p_w;
      if (!cam.project(p_c, &uv)) {
        ++not_projected;
        continue;
      }
      const double e = (uv - obs->pixel).norm();
      if (det) {
        det->stream() << obs->feature_id << "," << obs->t_ns << "," << toSeconds(obs->t_ns - a.t0) << ","
             << obs->pixel.x() << "," << obs->pixel.y() << "," << uv.x() << "," << uv.y() << ","
             << p_c.z();
        if (o.patch_depths_px > 0) {
          det->stream() << "," << patchDepthStep(T_c_w, uv);
        }
        det->stream() << "\n";
      }
      if (e > o.max_error_px) ++far;
      errs.push_back(e);
      a.sum += e;
      ++a.n;
    }
    a.obs.clear();
    a.obs.shrink_to_fit();
  }
  if (det) det->commit();
  if (first) first->commit();
  std::vector<double> life, track_mean;
  for (const auto& [id, a] : acc) {
    life.push_back(toSeconds(a.t1 - a.t0));
    if (a.n > 0) track_mean.push_back(a.sum / a.n);
  }
  double mean = 0;
  for (double e : errs) mean += e;
  mean = errs.empty() ? std::nan("") : mean / double(errs.size());
  nlohmann::json j;
  j["dataset"] = o.dataset;
  j["tracks_file"] = o.tracks;
  j["anchor"] = o.anchor;
  j["tracks"] = acc.size();
  j["observations"] = n_obs;
  j["evaluated_observations"] = errs.size();
  j["tracks_first_ray_missed"] = no_hit;
  j["observations_without_pose"] = no_pose;
  j["observations_not_projectable"] = not_projected;
  j["observations_error_above_max"] = far;
  j["max_error_px"] = o.max_error_px;
  j["mean_error_px"] = mean;
  j["median_error_px"] = quantile(errs, 0.5);
  j["p90_error_px"] = quantile(errs, 0.9);
  j["median_track_mean_error_px"] = quantile(track_mean, 0.5);
  j["median_lifetime_s"] = quantile(life, 0.5);
  j["mean_lifetime_s"] = [&] {
    double s = 0;
    for (double l : life) s += l;
    return life.empty() ? 0.0 : s / double(life.size());
  }();
  fs::create_directories(out);
  io::writeTextFile(json_path.string(), j.dump(2) + "\n");
  std::printf("%-28s %7s %9s %9s %9s %9s %11s\n", "dataset", "tracks", "obs", "mean px",
              "median px", "p90 px", "median life s");
  std::printf("%-28s %7zu %9zu %9.3f %9.3f %9.3f %11.3f\n",
              fs::path(o.dataset).filename().string().c_str(), acc.size(), errs.size(), mean,
              quantile(errs, 0.5), quantile(errs, 0.9), quantile(life, 0.5));
  std::printf("(first rays missing the scene: %zu tracks; observations without pose %zu, behind "
              "camera %zu, error > %.0f px %zu) -> %s\n",
              no_hit, no_pose, not_projected, o.max_error_px, far, json_path.string().c_str());
  return 0;
}

}  // namespace

void registerEvalTracks(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "eval-tracks", "Feature-track accuracy on a simulated dataset against ground-truth "
                     "projections of the ray-cast surface point of each track");
  auto o = std::make_shared<EvalTracksOpts>();
  cmd->add_option("--dataset", o->dataset, "Simulated ECD folder (gpeio simulate output)")->required();
  cmd->add_option("--tracks", o->tracks, "Track file (gpeio tracks v1)")->required();
  cmd->add_option("--anchor", o->anchor,
                  "Tracked surface point: best (of the ray hits of a 5x5 grid, 0.5 px apart, "
                  "around the first observation: the best fit to the track) or first (the "
                  "first observation's ray)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output directory (track_accuracy.json)")->required();
  addCalibrationOptions(*cmd, o->calib);
  cmd->add_flag("--force", o->force, "Replace an existing track_accuracy.json");
  CLI::Option* details = cmd->add_flag("--details", o->details, "Also write per-observation errors (track_errors.csv) and each track's first "
                                    "observation's error (track_first_errors.csv)");
  cmd->add_option("--patch-depths", o->patch_depths_px,
                  "With --details: add each row's largest relative depth step between neighbouring "
                  "rays of a 9x9 grid spanning +-H px about its true pixel (0: off)")
      ->check(finiteIn(0, 1e3))
      ->needs(details);  // the column is in track_errors.csv: alone it would be silently ignored
  cmd->add_option("--max-error", o->max_error_px, "Error counted as gross above this, px (20)")
      ->check(finiteIn(0, 1e6, true));
  cmd->callback([o, result] { result->exit_code = runEvalTracks(*o); });
}

}  // namespace gpeio::tools

#else
namespace gpeio::tools {
void registerEvalTracks(CLI::App& app, std::shared_ptr<CommandResult> result) {
  registerUnavailable(app, result, "eval-tracks", "gpeio::frontend / simulator / eval");
}
}  // namespace gpeio::tools
#endif

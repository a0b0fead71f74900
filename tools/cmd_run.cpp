// gpeio run: the back-end (CT-IMU or GP-IMU twin) over a dataset folder, from a feature-track
// file (--tracks) or from the event front-end. Writes, into OUT (via OUT.partial, renamed
// when complete, so an interrupted run never looks finished; every write is checked, a failed
// one, e.g. a full disk, exits 74 naming the file):
//   trajectory.txt  TUM (t_s px py pz qx qy qz qw), one pose per grid knot, body frame
//                   (or camera frame with --frame camera)
//   covariance.txt  "gpeio pose covariance v1" of every trajectory pose (in the frame written)
//   states.txt      per trajectory pose: world velocity of the body (IMU) frame and the
//                   estimated accelerometer / gyroscope biases (t_s vx vy vz bax bay baz bgx bgy bgz)
//   timing.csv      per step: preintegration / solve / marginalization / covariance times,
//                   window knots, landmarks, factor counts, iterations, outliers
//   failures.txt    detected failures (time, reason) and the restarts that followed, and
//                   vision outages (no observation for more than 0.5 s of data: IMU only)
//   run.json        summary: method, dataset, wall time, real-time factor, counts
//   observations.csv  with --observation-log (diagnosis): each observation that entered the
//                   window, was gated, and each track dropped for its gated observations
// SIGINT / SIGTERM stop the run within a second: what was estimated is written to OUT.partial
// (run.json says "interrupted": true), OUT is left as it was, exit 130. With --force an
// existing OUT is replaced only by a complete new run (swapped in at the end). A complete run
// that estimated no pose (the estimator never initialised) writes OUT and exits 3.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "run_provenance.h"
#include "run_setup.h"

#if GPEIO_HAVE_PIPELINE && GPEIO_HAVE_EVAL
#include "gpeio/core/io/kalibr.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/core/io/tum.h"
#include "gpeio/eval/trajectory_io.h"
#include "gpeio/frontend/error_model.h"
#include "gpeio/harness/simulated_dataset.h"
#include "gpeio/pipeline/pipeline.h"
#include "dataset_options.h"
#endif

namespace gpeio::tools {

#if GPEIO_HAVE_PIPELINE && GPEIO_HAVE_EVAL
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_stop_signal{0};
// SA_RESETHAND: a second Ctrl-C ends the process at once (OUT is still untouched).
extern "C" void onRunSignal(int sig) {
  g_stop_signal.store(sig);
  g_stop.store(true);
}

/// SIGINT and SIGTERM set g_stop while the run is in progress; the old handlers come back after.
class StopSignals {
 public:
  StopSignals() {
    g_stop.store(false);
    g_stop_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = onRunSignal;
    sa.sa_flags = SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

struct RunOptions {
  std::string dataset, method = "gp-imu", tracks, out, init = "auto", frame = "body";
  std::vector<std::string> sets;
  std::string profile;  ///< --profile, applied before the --set overrides
  DatasetCliOptions open;
  bool force = false, no_covariance = false, quiet = false, landmark_truth = false;
  bool observation_log = false;  ///< --observation-log: OUT/observations.csv
  double max_duration_s = 0;
  double contrast_hint = 0.3;
  bool no_lag_lead = false;  ///< front-end: TrackerConfig::threshold_lag_contrast 0, not contrast_hint
  int frontend_threads = 2;  ///< the tracker beside the back-end uses both cores of a 2-core machine
  pipeline::FrontendBacklogConfig backlog;  ///< --frontend-max-rate, --frontend-max-lag
};

void writeTiming(const std::string& path, const std::vector<backend::StepStats>& st) {
  io::OutputFile file(path);
  std::ostream& f = file.stream();
  f << "t_s,preint_s,solve_s,marg_s,cov_s,total_s,knots,landmarks,projection_factors,"
       "motion_factors,iterations,outliers\n";
  f << std::setprecision(9);
  for (const auto& s : st)
    f << toSeconds(s.t_ns) << ',' << s.t_preint_s << ',' << s.t_solve_s << ',' << s.t_marg_s
      << ',' << s.t_cov_s << ',' << s.t_total_s << ',' << s.knots << ',' << s.landmarks << ','
      << s.projection_factors << ',' << s.motion_factors << ',' << s.solver_iterations << ','
      << s.outliers_removed << '\n';
  file.commit();
}

void writeObservationLog(const std::string& path, const std::vector<backend::ObservationEvent>& ev) {
  io::OutputFile file(path);
  std::ostream& f = file.stream();
  f << "event,feature_id,t_ns,landmark,chi2\n";
  static const char* const kind[] = {"used", "gated", "track_dropped"};
  for (const auto& e : ev)
    f << kind[e.kind] << ',' << e.feature_id << ',' << e.t_ns << ',' << e.landmark << ',' << e.chi2 << '\n';
  file.commit();
}

/// The back-end configuration of the run; warns about what the dataset does not give.
backend::BackendConfig runConfig(const RunOptions& o, const pipeline::RunDataset& data) {
  backend::BackendConfig cfg = pipeline::backendConfigFor(data, o.method);
  // The observation model of the track source (the event tracker's, or what the track file
  // declares), before the overrides.
  if (o.tracks.empty())
    backend::applyTrackErrorModel(cfg, frontend::eventTrackerErrorModel());
  else if (std::filesystem::exists(o.tracks))
    if (const auto m = io::readTrackErrorModel(o.tracks)) backend::applyTrackErrorModel(cfg, *m);
  applyProfile(cfg, o.profile);
  for (const auto& s : o.sets) applyOverride(cfg, s);
  if (o.init == "gt") {
    if (!data.first_gt)
      throw std::runtime_error(o.dataset + ": --init gt needs groundtruth_full.txt");
    cfg.init_mode = backend::InitMode::GroundTruth;
  }
  if (!o.tracks.empty() && !std::filesystem::exists(o.tracks))
    throw std::runtime_error(o.tracks + ": no such track file");
  if (o.tracks.empty() && !data.source->has(io::DatasetStream::Frames))
    throw std::runtime_error(data.source->where(io::DatasetStream::Frames) +
                             ": missing; the event front-end needs intensity frames for corner "
                             "detection (give --tracks FILE to run the back-end alone)");
  if (const io::ImuRepairs& r = data.imu_repairs; r.first_line > 0)
    std::cerr << "gpeio run: warning: " << data.source->where(io::DatasetStream::Imu) << ": dropped "
              << r.duplicates_dropped << " exact duplicate sample(s) and reordered " << r.pairs_reordered
              << " swapped neighbour pair(s), the first at line " << r.first_line
              << " (run.json imu_repairs)\n";
  if (!data.calib.imu_noise_known)
    std::cerr << "gpeio run: no imu.yaml in " << o.dataset << " and no --imu-calib"
              << "; assuming the DAVIS (ECD) IMU noise densities\n";
  if (!data.calib.extrinsics_known)
    std::cerr << "gpeio run: warning: no camera.yaml in " << o.dataset
              << " and no --calib with T_cam_imu; using T_b_c = identity\n";
  return cfg;
}

/// Covariance, ground-truth start and landmark truth as the options ask.
void prepareEstimator(backend::Estimator& est, const RunOptions& o,
                      const pipeline::RunDataset& data) {
  est.setComputeCovariance(!o.no_covariance);
  est.setRecordObservations(o.observation_log);
  if (data.first_gt && o.init == "gt") est.setInitialState(*data.first_gt);
  if (est.config().landmark_truth_init && !o.landmark_truth)
    throw std::invalid_argument("--set landmark_truth_init=1 needs --landmark-truth");
  if (o.landmark_truth) {
    if (!data.source->has(io::DatasetStream::Landmarks))
      throw std::runtime_error(data.source->where(io::DatasetStream::Landmarks) +
                               ": missing; --landmark-truth needs the simulator's landmarks");
    std::map<std::int64_t, Vec3> truth;
    for (const io::Landmark& l : data.source->landmarks()) truth[l.id] = l.p_w;
    est.setLandmarkTruth(std::move(truth));
  }
}

/// The progress line on stderr, at most once a second (none with --quiet).
pipeline::ProgressFn progressLine(const RunOptions& o, Timestamp t_first, Timestamp t_stop,
                                  std::chrono::steady_clock::time_point wall0,
                                  const std::vector<StampedPose>& traj) {
  return [&o, t_first, t_stop, wall0, &traj, last = wall0](Timestamp t_ns,
                                                           std::size_t n_obs) mutable {
    const auto now = std::chrono::steady_clock::now();
    if (o.quiet || now - last <= std::chrono::seconds(1)) return;
    last = now;
    const double done = toSeconds(t_ns - t_first), total = toSeconds(t_stop - t_first);
    const double wall = std::chrono::duration<double>(now - wall0).count();
    std::cerr << "\r[run " << o.method << "] data " << std::fixed << std::setprecision(1) << done
              << "/" << total << " s, " << n_obs << " observations, " << traj.size()
              << " poses, ETA " << (done > 0 ? wall * (total - done) / done : 0) << " s   "
              << std::flush;
  };
}

int runRun(const RunOptions& o) {
  namespace fs = std::filesystem;
  const fs::path out(o.out), partial(o.out + ".partial");
  if (fs::exists(out) && !o.force) {
    std::cerr << "gpeio run: '" << o.out << "' exists; pass --force to replace it\n";
    return 2;
  }
  if (o.frame != "body" && o.frame != "camera")
    throw std::invalid_argument("--frame must be body or camera, got '" + o.frame + "'");
  if (o.init != "auto" && o.init != "gt")
    throw std::invalid_argument("--init must be auto or gt, got '" + o.init + "'");
  if (o.landmark_truth && o.init != "gt")
    throw std::invalid_argument("--landmark-truth needs --init gt (the truth's world frame)");

  // An in-process run of `gpeio montecarlo` hands its simulated source; else the recording.
  std::shared_ptr<const io::DatasetSource> source = harness::takeBoundDataset(o.dataset);
  if (!source) source = openCameraDataset("run", o.dataset, o.open);
  if (!source) return 2;
  const pipeline::RunDataset data = pipeline::loadRunDataset(std::move(source));
  const backend::BackendConfig cfg = runConfig(o, data);
  const std::string tracks = o.tracks;
  const bool use_frontend = tracks.empty();
  backend::Estimator est(cfg);
  prepareEstimator(est, o, data);

  const Timestamp t_first = data.imu.front().t_ns, t_last = data.imu.back().t_ns;
  const Timestamp t_stop =
      o.max_duration_s > 0 ? std::min(t_last, t_first + fromSecondsChecked(o.max_duration_s, "--max-duration")) : t_last;
  const StopSignals stop_signals;

  // Observations: the track file, or the event front-end in its own thread.
  pipeline::PipelineOptions po;
  po.t_stop_ns = t_stop;
  po.tracks_file = tracks;
  po.frontend.tracker.contrast_hint = o.contrast_hint;
  po.frontend.tracker.threshold_lag_contrast = o.no_lag_lead ? 0.0 : o.contrast_hint;
  po.frontend.tracker.num_threads = o.frontend_threads;
  po.backlog = o.backlog;
  const nlohmann::json fe_config =
      use_frontend ? frontendConfigJson(po.frontend) : nlohmann::json();  // for run.json
  std::vector<StampedPose> traj;
  std::vector<eval::StampedCovariance> covs;
  std::vector<NavState> states;
  auto collect = [&](std::vector<backend::Estimate>&& estimates) {
    for (const auto& e : estimates) {
      SE3d T = e.state.T_w_b;
      Mat6 P = e.pose_cov;
      if (o.frame == "camera") {
        // T_w_b Exp(xi) T_b_c = T_w_c Exp(Ad(T_b_c^-1) xi).
        T = T * cfg.calib.T_b_c;
        const Mat6 A = cfg.calib.T_b_c.inverse().Adj();
        P = A * P * A.transpose();
      }
      traj.push_back({e.state.t_ns, T});
      states.push_back(e.state);
      if (e.has_covariance) covs.push_back({e.state.t_ns, P});
    }
  };

  Timestamp t_reached = t_first;
  const auto wall0 = std::chrono::steady_clock::now();
  const pipeline::PipelineResult res = pipeline::runPipeline(
      data, est, po, &g_stop, collect,
      [&t_reached, line = progressLine(o, t_first, t_stop, wall0, traj)](
          Timestamp t_ns, std::size_t n) mutable {
        t_reached = t_ns;
        line(t_ns, n);
      });
  // Only a signal makes the run incomplete.
  const auto interruptedBySignal = [] { return g_stop_signal.load() != 0; };
  const std::size_t n_obs = res.drive.observations;
  const pipeline::FrontendStreamStats& fe_stats = res.frontend;
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!o.quiet) std::cerr << "\n";
  if (const pipeline::FrontendBacklogStats& b = fe_stats.backlog; b.engaged)
    std::cerr << "gpeio run: warning: events outran the front-end's budget of " << o.backlog.rate_hz
              << " events/s by more than " << o.backlog.max_lag_s << " s of lag; "
              << b.events_decimated << " events decimated between t = " << std::fixed
              << std::setprecision(6) << toSeconds(b.first_ns) << " and " << toSeconds(b.last_ns)
              << " s (run.json frontend_backlog)\n"
              << std::defaultfloat;

  if (fs::exists(partial)) {
    std::cerr << "gpeio run: replacing the incomplete output of an earlier run in "
              << partial.string() << "\n";
    fs::remove_all(partial);
  }
  fs::create_directories(partial);
  double solve_total = 0;
  for (const auto& s : est.stats()) solve_total += s.t_total_s;
  const double data_s = traj.size() > 1 ? toSeconds(traj.back().t_ns - traj.front().t_ns) : 0.0;
  bool interrupted = interruptedBySignal();
  const auto left = [&] {
    return "incomplete output left in " + partial.string() + "; " + o.out +
           (fs::exists(out) ? " left as it was" : " not created");
  };
  try {
    io::writeTum((partial / "trajectory.txt").string(), traj);
    if (!o.no_covariance) eval::writeCovarianceFile((partial / "covariance.txt").string(), covs);
    writeTiming((partial / "timing.csv").string(), est.stats());
    if (o.observation_log) writeObservationLog((partial / "observations.csv").string(), est.observationEvents());
    {
      io::OutputFile file((partial / "states.txt").string());
      std::ostream& f = file.stream();
      f << "# t_s vx vy vz bax bay baz bgx bgy bgz (world velocity of the body frame; biases)\n";
      for (const NavState& s : states) {
        f << std::fixed << std::setprecision(9) << toSeconds(s.t_ns) << std::defaultfloat
          << std::setprecision(12);
        for (const Vec3* v : {&s.v_w, &s.b_a, &s.b_g})
          for (int i = 0; i < 3; ++i) f << ' ' << (*v)[i];
        f << '\n';
      }
      file.commit();
    }
    {
      io::OutputFile file((partial / "failures.txt").string());
      std::ostream& f = file.stream();
      f << "# t_s reason\n";
      // The estimator's failures and the vision outages, in time order.
      std::vector<std::pair<Timestamp, std::string>> lines;
      for (const auto& fl : est.failures()) lines.emplace_back(fl.t_ns, fl.what);
      for (const pipeline::VisionOutage& v : res.vision_outages) {
        std::ostringstream why;
        // At rest an event camera sees no events: said apart from a loss of the scene.
        why << std::fixed << std::setprecision(3)
            << (v.imu_static ? "vision outage at rest (IMU static)" : "vision outage")
            << ": no observations for "
            << toSeconds(v.to_ns - v.from_ns) << " s (IMU only) from " << toSeconds(v.from_ns) << " s to ";
        if (v.to_end) why << "the end of the run";
        else why << toSeconds(v.to_ns) << " s";
        lines.emplace_back(v.from_ns, why.str());
      }
      std::stable_sort(lines.begin(), lines.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& [t, why] : lines) f << toSeconds(t) << ' ' << why << '\n';
      file.commit();
    }
    nlohmann::json j;
    j["method"] = o.method;
    j["dataset"] = fs::absolute(o.dataset).string();
    j["tracks"] = use_frontend ? std::string("front-end") : fs::absolute(tracks).string();
    if (use_frontend) {
      j["frontend_events"] = fe_stats.events;
      j["frontend_frames"] = fe_stats.frames;
      j["frontend_observations"] = fe_stats.observations;
      j["frontend_busy_s"] = fe_stats.busy_s;
      j["frontend_cpu_s"] = fe_stats.cpu_s;
      j["frontend_threads"] = o.frontend_threads;
      j["frontend_reader_cpu_s"] = fe_stats.reader_cpu_s;
      j["frontend_workers_cpu_s"] = fe_stats.workers_cpu_s;
      const double fe_data = toSeconds(fe_stats.t_last_ns - fe_stats.t_first_ns);
      j["frontend_realtime_factor"] = fe_stats.cpu_s > 0 ? fe_data / fe_stats.cpu_s : 0.0;
      const pipeline::FrontendBacklogStats& b = fe_stats.backlog;
      j["frontend_backlog"] = {{"engaged", b.engaged},
                               {"rate_hz", o.backlog.rate_hz},
                               {"lag_limit_s", o.backlog.max_lag_s},
                               {"max_lag_s", b.max_lag_s},
                               {"events_decimated", b.events_decimated},
                               {"first_t_s", b.engaged ? nlohmann::json(toSeconds(b.first_ns)) : nlohmann::json()},
                               {"last_t_s", b.engaged ? nlohmann::json(toSeconds(b.last_ns)) : nlohmann::json()}};
    }
    j["frame"] = o.frame;
    j["init"] = o.init;
    j["profile"] = o.profile;
    j["overrides"] = o.sets;
    j["poses"] = traj.size();
    j["observations_read"] = n_obs;
    j["failures"] = est.failures().size();
    j["imu_repairs"] = {{"duplicates_dropped", data.imu_repairs.duplicates_dropped},
                        {"pairs_reordered", data.imu_repairs.pairs_reordered},
                        {"first_line", data.imu_repairs.first_line}};
    j["vision_outages"] = nlohmann::json::array();
    for (const pipeline::VisionOutage& v : res.vision_outages)
      j["vision_outages"].push_back({{"from_s", toSeconds(v.from_ns)}, {"to_s", toSeconds(v.to_ns)},
                                     {"duration_s", toSeconds(v.to_ns - v.from_ns)}, {"to_end", v.to_end},
                                     {"imu_static", v.imu_static}});
    if (o.landmark_truth) {
      auto summary = [](const backend::LandmarkDepthErrors::Sum& s) {
        nlohmann::json r = {{"n", s.n}};
        if (s.n > 0) {
          r["mean"] = s.sum / s.n;
          r["rms"] = std::sqrt(s.sq_sum / s.n);
        }
        return r;
      };
      j["landmark_relative_depth_error"] = {{"marginalized", summary(est.landmarkDepthErrors().marginalized)}};
    }
    j["wall_s"] = wall_s;
    j["backend_s"] = solve_total;
    j["data_s"] = data_s;
    j["realtime_factor"] = wall_s > 0 ? data_s / wall_s : 0.0;
    j["backend_realtime_factor"] = solve_total > 0 ? data_s / solve_total : 0.0;
    interrupted = interruptedBySignal();  // a signal while writing: still not complete
    j["interrupted"] = interrupted;
    j["source_version"] = sourceVersion();
    j["config"] = {{"backend", backendConfigJson(cfg)}, {"frontend", fe_config}};
    io::writeTextFile((partial / "run.json").string(), j.dump(2) + "\n");
  } catch (const io::OutputError& e) {
    std::cerr << "gpeio run: " << e.what() << "; " << left() << "\n";  // one line: study logs
    return 74;  // EX_IOERR: an output could not be written
  }
  if (interrupted) {
    std::cerr << "gpeio run: interrupted by "
              << (g_stop_signal.load() == SIGTERM ? "SIGTERM" : "SIGINT") << " at "
              << std::setprecision(4) << toSeconds(t_reached - t_first) << " s of "
              << toSeconds(t_stop - t_first) << " s of data (" << traj.size()
              << " poses); " << left() << "\n";
    return 130;
  }
  io::commitDirectory(partial.string(), out.string());
  // Each restart is a warning too: a run that recovered from a failure is not a clean one.
  const std::size_t n_warn = std::min<std::size_t>(est.failures().size(), 20);
  for (std::size_t i = 0; i < n_warn; ++i)
    std::cerr << "gpeio run: warning: t=" << toSeconds(est.failures()[i].t_ns) << " s: "
              << est.failures()[i].what << "\n";
  if (est.failures().size() > n_warn)
    std::cerr << "gpeio run: warning: " << est.failures().size() - n_warn << " more failures in "
              << (out / "failures.txt").string() << "\n";
  std::cout << "gpeio run: " << traj.size() << " poses over " << std::setprecision(4) << data_s
            << " s in " << wall_s << " s wall (" << (wall_s > 0 ? data_s / wall_s : 0)
            << "x real time), " << est.failures().size() << " failures -> " << o.out << "\n";
  if (!traj.empty()) return 0;
  std::cerr << "gpeio run: the estimator did not initialise (" << n_obs << " observations over "
            << toSeconds(t_stop - t_first) << " s of IMU data; too short or too little parallax): "
            << o.out << " holds empty estimates; exit 3\n";
  return 3;
}

}  // namespace
#endif

void registerRun(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand("run", "Run the back-end (CT-IMU or GP-IMU) over a dataset");
#if GPEIO_HAVE_PIPELINE && GPEIO_HAVE_EVAL
  auto o = std::make_shared<RunOptions>();
  std::string keys;
  for (const auto& [k, d] : overrideKeys()) keys += "\n    " + k + ": " + d;
  cmd->add_option("--dataset", o->dataset,
                  "Recording: ECD-style folder (imu.txt, camera), AEDAT4 file, ROS1 bag or MVSEC "
                  "HDF5 file")
      ->required();
  addDatasetOptions(cmd, o->open);
  cmd->add_option("--method", o->method, "ct-imu or gp-imu (default gp-imu)");
  cmd->add_option("--tracks", o->tracks,
                  "Feature-track file (# gpeio tracks v1); without it the event front-end runs "
                  "on the folder's events and frames, in a thread beside the back-end");
  cmd->add_option("--contrast-hint", o->contrast_hint,
                  "Front-end: the sensor's contrast threshold C if known (0.3)")
      ->check(finiteIn(0, 10, true));
  cmd->add_flag("--no-lag-lead", o->no_lag_lead,
                "Front-end: emit the solved positions, not moved forward along the flow by the "
                "contrast threshold's predicted lag");
  cmd->add_option("--frontend-threads", o->frontend_threads,
                  "Front-end tracker threads (2; features split by id, identical output for any count)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--frontend-max-rate", o->backlog.rate_hz,
                  "Front-end: events per second of data it keeps up with; beyond that and the lag "
                  "below, events are decimated and counted in run.json (4e6; 0: no limit)")
      ->check(finiteIn(0, 1e12));
  cmd->add_option("--frontend-max-lag", o->backlog.max_lag_s,
                  "Front-end: seconds of backlog at that rate before events are decimated (0.25)")
      ->check(finiteIn(0, 1e6, true));
  cmd->add_option("--out", o->out, "Output folder (must not exist unless --force)")->required();
  cmd->add_option("--profile", o->profile,
                  "Named back-end profile, applied before --set: paper (the paper's fixed Qc, "
                  "pixel noise only and Ceres' trust region; estimator/backend/README.md)");
  cmd->add_option("--set", o->sets, "Back-end override key=value (repeatable); keys:" + keys);
  cmd->add_option("--init", o->init, "auto (from IMU + tracks) or gt (diagnosis only)");
  cmd->add_option("--frame", o->frame, "Pose frame written: body (IMU, default) or camera");
  cmd->add_option("--max-duration", o->max_duration_s, "Stop after this many seconds of data")
      ->check(finiteIn(0, 1e6, true));
  cmd->add_flag("--no-covariance", o->no_covariance, "Skip the marginal covariance (faster)");
  cmd->add_flag("--landmark-truth", o->landmark_truth,
                "Diagnosis only, with --init gt: read the dataset's landmarks.txt; run.json gets "
                "the landmarks' depth errors (and --set landmark_truth_init=1 starts them there)");
  cmd->add_flag("--observation-log", o->observation_log,
                "Diagnosis: write observations.csv (each observation used in the window or gated, "
                "each track dropped for its gated observations)");
  cmd->add_flag("--force", o->force, "Replace an existing output folder");
  cmd->add_flag("--quiet", o->quiet, "No progress line");
  cmd->callback([o, result] {
    try {
      result->exit_code = runRun(*o);
    } catch (const std::exception& e) {
      std::cerr << "gpeio run: " << e.what() << "\n";
      result->exit_code = 1;
    }
  });
#else
  cmd->callback([result] {
    std::cerr << "gpeio run: built without the back-end\n";
    result->exit_code = 1;
  });
#endif
}

}  // namespace gpeio::tools

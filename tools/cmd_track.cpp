// gpeio track --dataset PATH --out DIR2 [--calib FILE] [--topic S=T] [--force] [--viz] ...
// Runs the front-end alone (frontend::Pipeline: detection on the dataset's frames,
// event-by-event tracking, feature manager) over a recording opened with io::openDataset (ECD
// folder, AEDAT4, ROS1 bag, MVSEC HDF5) and writes the pushed tracks
// to DIR2/tracks.txt (the feature-track file of README.md; measured, distorted pixels),
// optionally PNGs of a few frames with the recent track tails in DIR2/viz/. Events are
// streamed (memory flat); observations are kept in a reorder buffer only until
// Pipeline::outputTimeBound() allows writing them in time order. Output goes to
// tracks.txt.partial first and is renamed at the end; Ctrl-C stops cleanly (the partial
// file stays, exit 130). Progress on stderr.
// A recording without frames (e.g. the real ECD slices, events only) or without a camera
// calibration (and no --calib) is refused with a message naming what is missing (exit 2).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <set>

#include "commands.h"

#if defined(GPEIO_HAVE_FRONTEND)
#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/frontend/error_model.h"
#include "gpeio/frontend/image_io.h"
#include "gpeio/frontend/pipeline.h"
#include "dataset_options.h"

namespace gpeio::tools {
namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t g_interrupted = 0;
void onTrackSigint(int) { g_interrupted = 1; }

struct TrackOpts {
  std::string dataset, out;
  DatasetCliOptions open;
  bool force = false, viz = false, lifecycle = false;
  double max_duration = 0;
  double min_parallax = -1;  ///< feature manager's release gate, px; < 0 = its default
  bool no_ransac = false;    ///< feature manager without its epipolar RANSAC gate
  int threads = 1, viz_frames = 6;
  int update_every = -1;  ///< tracker update_every_n_events; < 0 = its default
  double viz_tail_s = 0.3;
  double contrast_hint = 0.3;
  std::string solver = "linear";
  bool no_verify = false, no_correct = false;
  double verify_qspeed = -1;  ///< --verify-quadrant-speed (FrameVerifyConfig)
  double border_margin = -1;  ///< TrackerConfig::border_margin_px; < 0 = its default
  bool no_reid = false;
  double reid_keep = -1;    ///< ReidConfig::keep_s; < 0 = its default
  double reid_radius = -1;  ///< ReidConfig::search_radius_px; < 0 = its default
  std::string checks_out;  ///< --checks-out: CSV of every frame check (debug output)
  std::string obs_diag;    ///< --obs-diagnostics: CSV, one row per observation of tracks.txt
  bool no_lag_lead = false;
  bool no_first_event_skip = false;
  double lag_lead_max = frontend::TrackerConfig{}.threshold_lag_max_px;
  double verify_qdamp = -1, verify_qshift = -1, verify_qncc = -2, verify_ncc = -2, verify_offset = -1, reanchor = -1, max_deform = -1;
};

// Writes observations in t_ns order using the pipeline's time bound.
class SortedTrackWriter {
 public:
  /// Writes path.partial (io::OutputFile); close() renames it to path, closeAsPartial() keeps it.
  explicit SortedTrackWriter(const std::string& path) : f_(path) {
    f_.write(io::kTracksHeader);
    f_.write("\n# written by gpeio track: t_ns feature_id u v (distorted pixels)\n");
    f_.write(io::formatTrackErrorModel(frontend::eventTrackerErrorModel()) + "\n");
  }
  void add(const std::vector<FeatureObservation>& obs) { buf_.insert(buf_.end(), obs.begin(), obs.end()); }
  /// Called for every observation as it is written (in file order).
  std::function<void(const FeatureObservation&)> on_write;
  void flush(Timestamp bound) {
    std::stable_sort(buf_.begin(), buf_.end(),
                     [](const FeatureObservation& a, const FeatureObservation& b) { return a.t_ns < b.t_ns; });
    size_t n = 0;
    while (n < buf_.size() && buf_[n].t_ns < bound) {
      const auto& o = buf_[n++];
      if (o.t_ns < last_) throw std::logic_error("gpeio track: internal ordering error");
      last_ = o.t_ns;
      char line[96];
      const int len = std::snprintf(line, sizeof line, "%lld %lld %.6f %.6f\n", (long long)o.t_ns,
                                    (long long)o.feature_id, o.pixel.x(), o.pixel.y());
      f_.write(std::string_view(line, static_cast<std::size_t>(len)));
      if (on_write) on_write(o);
    }
    written_ += n;
    buf_.erase(buf_.begin(), buf_.begin() + std::ptrdiff_t(n));
    max_buf_ = std::max(max_buf_, buf_.size());
  }
  void close() { f_.commit(); }
  void closeAsPartial() { f_.closeAsPartial(); }
  size_t written() const { return written_; }
  size_t maxBuffered() const { return max_buf_; }

 private:
  io::OutputFile f_;
  std::vector<FeatureObservation> buf_;
  Timestamp last_ = std::numeric_limits<Timestamp>::min();
  size_t written_ = 0, max_buf_ = 0;
};

int runTrack(const TrackOpts& o) {
  const std::unique_ptr<io::DatasetSource> src = openCameraDataset("track", o.dataset, o.open);
  if (!src) return 2;
  if (!src->has(io::DatasetStream::Frames)) {
    std::cerr << "gpeio track: " << src->where(io::DatasetStream::Frames)
              << ": missing; the front-end needs intensity frames for corner detection "
                 "(event-only recordings such as the real ECD slices cannot be tracked)\n";
    return 2;
  }
  const std::vector<io::FrameRef> stamps = src->frames();
  if (stamps.empty()) {
    std::cerr << "gpeio track: " << src->where(io::DatasetStream::Frames) << ": no frames\n";
    return 2;
  }
  const io::DatasetCalibration calib = src->calibration();
  const ImageF first = src->loadFrame(stamps.front());
  CameraModel cam = calib.camera_imu.camera;
  if (cam.width <= 0 || cam.height <= 0) {
    cam.width = first.width;
    cam.height = first.height;
  }
  if (first.width != cam.width || first.height != cam.height)
    throw std::runtime_error(stamps.front().location + ": frame is " + std::to_string(first.width) +
                             "x" + std::to_string(first.height) + " but the camera is " +
                             std::to_string(cam.width) + "x" + std::to_string(cam.height));
  const fs::path out(o.out);
  const fs::path tracks_path = out / "tracks.txt", partial = out / "tracks.txt.partial";
  if (fs::exists(tracks_path) && !o.force) {
    std::cerr << "gpeio track: '" << tracks_path.string() << "' exists; pass --force to replace it\n";
    return 2;
  }
  fs::create_directories(out);
  if (o.viz) fs::create_directories(out / "viz");
  // --force: an existing tracks.txt is replaced only when the new one is complete

  frontend::PipelineConfig pc;
  pc.tracker.num_threads = std::max(1, o.threads);
  pc.tracker.contrast_hint = o.contrast_hint;
  if (o.update_every > 0) pc.tracker.update_every_n_events = o.update_every;
  if (o.solver == "exact") pc.tracker.solver = frontend::PatchSolver::GaussNewton;
  else if (o.solver == "ceres") pc.tracker.solver = frontend::PatchSolver::Ceres;
  else if (o.solver != "linear")
    throw std::invalid_argument("--solver: expected linear, exact or ceres, got '" + o.solver + "'");
  auto& vc = pc.tracker.verify;
  vc.enabled = !o.no_verify;
  vc.correct_position = !o.no_correct;
  if (o.verify_ncc > -2) vc.min_ncc = o.verify_ncc;
  if (o.verify_qncc > -2) vc.min_quadrant_ncc = o.verify_qncc;
  if (o.verify_qshift >= 0) vc.max_quadrant_shift_px = o.verify_qshift;
  if (o.verify_qspeed >= 0) vc.quadrant_shift_per_speed_s = o.verify_qspeed;
  if (o.border_margin >= 0) pc.tracker.border_margin_px = o.border_margin;
  pc.tracker.reid.enabled = !o.no_reid;
  if (o.reid_keep >= 0) pc.tracker.reid.keep_s = o.reid_keep;
  if (o.reid_radius >= 0) pc.tracker.reid.search_radius_px = o.reid_radius;
  pc.tracker.threshold_lag_contrast = o.no_lag_lead ? 0.0 : o.contrast_hint;
  pc.tracker.threshold_lag_max_px = o.lag_lead_max;
  pc.tracker.first_event_skip = !o.no_first_event_skip;
  if (o.verify_qdamp >= 0) vc.align.quadrant_damping = o.verify_qdamp;
  if (o.verify_offset >= 0) vc.max_disagreement_px = o.verify_offset;
  if (o.reanchor >= 0) vc.reanchor_deformation = o.reanchor;
  if (o.max_deform >= 0) vc.max_deformation = o.max_deform;
  if (o.min_parallax >= 0) pc.manager.min_parallax_px = o.min_parallax;
  pc.manager.ransac = !o.no_ransac;
  vc.record_checks = !o.checks_out.empty();
  if (vc.record_checks && fs::exists(o.checks_out) && !o.force) {
    std::cerr << "gpeio track: '" << o.checks_out << "' exists; pass --force to replace it\n";
    return 2;
  }
  pc.record_tracks = o.lifecycle;
  pc.record_updates = !o.obs_diag.empty();
  if (pc.record_updates && fs::exists(o.obs_diag) && !o.force) {
    std::cerr << "gpeio track: '" << o.obs_diag << "' exists; pass --force to replace it\n";
    return 2;
  }
  frontend::Pipeline fe(cam, pc);
  std::unique_ptr<io::OutputFile> life;
  if (o.lifecycle) {
    life = std::make_unique<io::OutputFile>((out / "track_lifecycle.csv").string());
    life->write("feature_id,first_t_ns,last_t_ns,updates,released,end,last_u,last_v\n");
  }
  auto writeEnded = [&] {
    if (!life) return;
    for (const auto& r : fe.takeEndedTracks()) {
      char line[160];
      const int len = std::snprintf(line, sizeof line, "%lld,%lld,%lld,%llu,%d,%s,%.2f,%.2f\n",
                                    (long long)r.feature_id, (long long)r.first_t_ns,
                                    (long long)r.last_t_ns, (unsigned long long)r.updates,
                                    r.released ? 1 : 0, frontend::trackEndName(r.end),
                                    r.last_pixel.x(), r.last_pixel.y());
      life->write(std::string_view(line, static_cast<std::size_t>(len)));
    }
  };
  SortedTrackWriter writer(tracks_path.string());
  // --obs-diagnostics: every tracker update is kept (keyed by feature and time, unique per
  // feature) until its observation is written; a row per written observation.
  struct DiagRow {
    frontend::TrackUpdate u;
    double track_mean_quality = 0, flow_angle_change = 0;
  };
  std::map<std::pair<std::int64_t, Timestamp>, DiagRow> diag_pending;
  struct DiagTrack {
    double quality_sum = 0;
    std::uint64_t n = 0;
    float last_flow_angle = 0;
  };
  std::map<std::int64_t, DiagTrack> diag_tracks;
  std::unique_ptr<io::OutputFile> diag;
  if (pc.record_updates) {
    diag = std::make_unique<io::OutputFile>(o.obs_diag);
    diag->write("t_ns,feature_id,quality,track_mean_quality,flow_angle,flow_angle_change,batch_events,"
                "evaluations,step_px,theta,batch_span_s,age_s,frames_passed,check_ncc,"
                "check_quadrant_shift,check_deformation\n");
    writer.on_write = [&](const FeatureObservation& ob) {
      const auto it = diag_pending.find({ob.feature_id, ob.t_ns});
      if (it == diag_pending.end())
        throw std::logic_error("gpeio track: no tracker update for an observation of feature " +
                               std::to_string(ob.feature_id));
      const DiagRow& r = it->second;
      const auto& u = r.u;
      char line[320];
      const int len = std::snprintf(
          line, sizeof line, "%lld,%lld,%.5f,%.5f,%.5f,%.5f,%d,%d,%.5f,%.5f,%.6f,%.6f,%d,%.5f,%.4f,%.4f\n",
          (long long)u.t_ns, (long long)u.feature_id, double(u.quality), r.track_mean_quality,
          double(u.flow_angle), r.flow_angle_change, u.batch_events, u.evaluations, double(u.step_px),
          double(u.theta), double(u.batch_span_s), double(u.age_s), u.frames_passed,
          double(u.check_ncc), double(u.check_quadrant_shift), double(u.check_deformation));
      diag->write(std::string_view(line, static_cast<std::size_t>(len)));
      diag_pending.erase(it);
    };
  }

  io::EventStreamOptions eo;
  eo.batch_size = 10000;
  eo.width = cam.width;
  eo.height = cam.height;
  const std::unique_ptr<io::EventStream> reader = src->openEvents(eo);

  // Time window.
  Timestamp t_start = stamps.front().t_ns, t_end = std::numeric_limits<Timestamp>::max();
  std::vector<Event> batch;
  bool have = reader->next(batch);
  if (have && !batch.empty()) t_start = std::min(t_start, batch.front().t_ns);
  if (o.max_duration > 0) t_end = t_start + fromSecondsChecked(o.max_duration, "--max-duration");

  // Visualisation: frames spread evenly over the frames inside the window.
  std::set<size_t> viz_idx;
  size_t n_in = 0;
  for (const auto& s : stamps) n_in += (s.t_ns < t_end) ? 1 : 0;
  if (o.viz && n_in > 0)
    for (int k = 0; k < o.viz_frames; ++k)
      viz_idx.insert(std::min(n_in - 1, size_t((k + 0.5) * double(n_in) / o.viz_frames)));
  std::map<std::int64_t, std::deque<std::pair<Timestamp, Eigen::Vector2d>>> tails;
  std::set<std::int64_t> released;
  const Timestamp tail_ns = fromSeconds(o.viz_tail_s);
  auto snapshot = [&](Timestamp now) {
    std::set<std::int64_t> alive;
    for (const auto& f : fe.features()) {
      alive.insert(f.feature_id);
      tails[f.feature_id].push_back({now, f.pixel});
    }
    for (auto it = tails.begin(); it != tails.end();) {
      auto& d = it->second;
      while (!d.empty() && d.front().first < now - tail_ns) d.pop_front();
      if (!alive.count(it->first) || d.empty()) {
        released.erase(it->first);
        it = tails.erase(it);
      } else {
        ++it;
      }
    }
  };

  g_interrupted = 0;
  auto old_handler = std::signal(SIGINT, onTrackSigint);
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_progress = wall0;
  size_t next_frame = 0;
  Timestamp sim_t = t_start;
  auto pushOut = [&] {
    for (const auto& u : fe.takeTrackerUpdates()) {
      DiagTrack& t = diag_tracks[u.feature_id];
      DiagRow r;
      r.u = u;
      r.flow_angle_change = t.n == 0 ? 0.0 : std::remainder(double(u.flow_angle) - t.last_flow_angle, 6.283185307179586);
      t.quality_sum += u.quality;
      r.track_mean_quality = t.quality_sum / double(++t.n);
      t.last_flow_angle = u.flow_angle;
      diag_pending[{u.feature_id, u.t_ns}] = r;
    }
    auto obs = fe.takeObservations();
    for (const auto& ob : obs) released.insert(ob.feature_id);
    writer.add(obs);
    writer.flush(fe.outputTimeBound());
    writeEnded();
  };
  auto feedFrame = [&](size_t i) {
    const auto& s = stamps[i];
    const ImageF img = i == 0 ? first : src->loadFrame(s);
    fe.addFrame(s.t_ns, img);
    if (viz_idx.count(i)) {
      std::vector<frontend::VizTrack> vt;
      for (const auto& [id, d] : tails) {
        if (!released.count(id)) continue;
        frontend::VizTrack t;
        t.id = id;
        for (const auto& p : d) t.tail.push_back(p.second);
        vt.push_back(std::move(t));
      }
      char name[64];
      std::snprintf(name, sizeof(name), "frame_%06zu.png", i);
      frontend::writeTrackOverlayPng((out / "viz" / name).string(), img, vt, 3, true);
    }
  };
  bool done = false;
  while (have && !done && !g_interrupted) {
    size_t a = 0;
    while (a < batch.size()) {
      if (batch[a].t_ns >= t_end) {
        done = true;
        break;
      }
      // Events before the next frame, then the frame.
      const Timestamp tf = next_frame < stamps.size() ? stamps[next_frame].t_ns
                                                      : std::numeric_limits<Timestamp>::max();
      size_t b = a;
      while (b < batch.size() && batch[b].t_ns < tf && batch[b].t_ns < t_end) ++b;
      if (b > a) {
        fe.addEvents(batch.data() + a, b - a);
        sim_t = batch[b - 1].t_ns;
        a = b;
      }
      if (a < batch.size() && batch[a].t_ns >= tf && tf < t_end) feedFrame(next_frame++);
    }
    snapshot(sim_t);
    pushOut();
    const auto now = std::chrono::steady_clock::now();
    if (now - last_progress > std::chrono::seconds(2)) {
      last_progress = now;
      const double el = std::chrono::duration<double>(now - wall0).count();
      double frac = double(next_frame) / double(stamps.size());  // frames span the recording
      if (o.max_duration > 0)
        frac = std::max(frac, toSeconds(sim_t - t_start) / o.max_duration);
      std::fprintf(stderr, "gpeio track: %.2f M events, sim t = %.2f s, %zu observations, ETA %.0f s\n",
                   fe.stats().events * 1e-6, toSeconds(sim_t - t_start), writer.written(),
                   frac > 1e-6 ? el * (1 - std::min(1.0, frac)) / frac : 0.0);
    }
    if (!done) have = reader->next(batch);
  }
  std::signal(SIGINT, old_handler);
  if (g_interrupted) {
    writer.flush(fe.outputTimeBound());
    writer.closeAsPartial();
    std::cerr << "gpeio track: interrupted; the observations so far are in " << partial.string()
              << " (not renamed)\n";
    return 130;
  }
  fe.finish();
  pushOut();
  writer.flush(std::numeric_limits<Timestamp>::max());
  writer.close();
  if (life) life->commit();
  if (diag) diag->commit();
  if (vc.record_checks) {
    io::OutputFile chk(o.checks_out);
    chk.write("feature_id,t_ns,last_obs_t_ns,birth_t_ns,u_birth,v_birth,u_last,v_last,vu,vv,u_pred,v_pred,u_aligned,"
              "v_aligned,ncc,iterations,deformation,quadrant_shift,quadrant_limit,outcome\n");
    for (const auto& c : fe.tracker().frameChecks()) {
      char line[320];
      const int len = std::snprintf(
          line, sizeof line, "%lld,%lld,%lld,%lld,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.4f,%.4f,%.4f,%.4f,%.5f,%d,%.4f,%.4f,%.4f,%s\n",
          (long long)c.feature_id, (long long)c.t_ns, (long long)c.last_obs_t_ns, (long long)c.birth_t_ns,
          c.birth_px.x(), c.birth_px.y(), c.c_last.x(),
          c.c_last.y(), c.vel.x(), c.vel.y(), c.c_pred.x(), c.c_pred.y(), c.c_aligned.x(),
          c.c_aligned.y(), c.ncc, c.iterations, c.deformation, c.quadrant_shift, c.quadrant_limit,
          frontend::frameCheckOutcomeName(c.outcome));
      chk.write(std::string_view(line, static_cast<std::size_t>(len)));
    }
    chk.commit();
  }
  const auto& st = fe.stats();
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::printf("gpeio track: %llu events, %llu frames, %.2f s of data in %.1f s wall (%.2f M events/s)\n",
              (unsigned long long)st.events, (unsigned long long)st.frames,
              toSeconds(sim_t - t_start), el, st.events * 1e-6 / std::max(1e-9, el));
  std::printf("  features born %llu, lost %llu, rejected %llu, tracks pushed %llu; tracker "
              "observations %llu, pushed %llu (max reorder buffer %zu)\n",
              (unsigned long long)st.tracks_born, (unsigned long long)st.tracks_lost,
              (unsigned long long)st.tracks_rejected, (unsigned long long)st.tracks_released,
              (unsigned long long)st.tracker_updates, (unsigned long long)st.observations_out,
              writer.maxBuffered());
  const auto& ts = fe.tracker().stats();
  std::printf("  tracker: %llu patch events, %llu updates, %llu patch passes (model builds)\n",
              (unsigned long long)ts.patch_events, (unsigned long long)ts.updates,
              (unsigned long long)ts.evaluations);
  std::printf("  frame verification: %llu checks, dropped %llu (alignment/NCC) + %llu "
              "(offset/deformation), %llu re-anchored, mean offset of kept %.3f px\n",
              (unsigned long long)ts.frame_checks, (unsigned long long)ts.frame_dropped_ncc,
              (unsigned long long)ts.frame_dropped_offset, (unsigned long long)ts.frame_reanchored,
              ts.frame_mean_offset_px);
  if (pc.tracker.reid.enabled && pc.tracker.verify.enabled) {
    std::uint64_t expired = 0;
    std::string why;
    for (size_t k = 0; k < ts.reid_expired.size(); ++k) {
      expired += ts.reid_expired[k];
      why += std::string(k ? ", " : "") + frontend::reidStageName(frontend::ReidStage(k)) + " " +
             std::to_string(ts.reid_expired[k]);
    }
    std::printf("  re-identification: %llu banked, %llu revived, %llu expired (furthest step: %s), "
                "%llu waiting at the end\n",
                (unsigned long long)ts.banked, (unsigned long long)ts.revived,
                (unsigned long long)expired, why.c_str(),
                (unsigned long long)(ts.banked - ts.revived - expired));
  }
  std::printf("  wrote %s (%zu observations)%s\n", tracks_path.string().c_str(), writer.written(),
              o.viz ? (", viz PNGs in " + (out / "viz").string()).c_str() : "");
  return 0;
}

}  // namespace

void registerTrack(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "track", "Front-end only: detect, track events and gate tracks over a recording (ECD folder, "
               "AEDAT4, ROS1 bag, MVSEC HDF5); writes tracks.txt (and --viz PNGs)");
  auto o = std::make_shared<TrackOpts>();
  cmd->add_option("--dataset", o->dataset,
                  "Recording: ECD folder (events.txt, images.txt, camera), AEDAT4 file, ROS1 bag or "
                  "MVSEC HDF5 file (with events and frames)")
      ->required();
  addDatasetOptions(cmd, o->open);
  cmd->add_option("--out", o->out, "Output directory (tracks.txt, viz/)")->required();
  cmd->add_flag("--force", o->force, "Replace an existing tracks.txt");
  cmd->add_flag("--lifecycle", o->lifecycle,
                "Also write track_lifecycle.csv: every track's span, updates, release and end");
  cmd->add_option("--checks-out", o->checks_out,
                  "Also write this CSV: every frame check (feature, frame time, birth frame time and "
                  "pixel, last position, "
                  "velocity, predicted start, aligned position, NCC, iterations, outcome)");
  cmd->add_option("--obs-diagnostics", o->obs_diag,
                  "Also write this CSV: one row per observation of tracks.txt, in its order, with "
                  "the tracker's diagnostics of the update that made it (quality, the track's "
                  "running mean quality, flow angle and its change, batch events, LM evaluations, "
                  "step, rotation, batch span, age, frame checks passed and the last one's NCC, "
                  "quadrant shift and deformation; tools/README.md)");
  cmd->add_flag("--viz", o->viz, "Write PNGs of a few frames with the recent track tails");
  cmd->add_option("--max-duration", o->max_duration, "Process only the first S seconds (0 = all)")
      ->check(finiteIn(0, 1e6));
  cmd->add_option("--threads", o->threads, "Tracker threads (1)")->check(finiteIn(1, 64));
  cmd->add_option("--min-parallax", o->min_parallax,
                  "Release a track once it has moved this many px (8; short real recordings with "
                  "little motion need less)")
      ->check(finiteIn(0, 1000));
  cmd->add_flag("--no-ransac", o->no_ransac,
                "Release tracks without the epipolar RANSAC verification (it needs >= 1 px median "
                "disparity over 50 ms and 12 tracks)");
  cmd->add_option("--contrast-hint", o->contrast_hint,
                  "Tracker contrast_hint: the sensor's contrast threshold C if known (0.3, the "
                  "simulated scenes' C; 1.0 = rpg_eklt batch sizes, 3x fewer events per batch)")
      ->check(finiteIn(0, 10, true));
  cmd->add_option("--update-every", o->update_every,
                  "Tracker: update each feature every N of its events (update_every_n_events, " +
                      std::to_string(frontend::TrackerConfig{}.update_every_n_events) + ")")
      ->check(finiteIn(1, 1e6));
  cmd->add_option("--solver", o->solver,
                  "Patch solver: linear (cached linearised model, default), exact (LM on the "
                  "exact cost), ceres");
  cmd->add_option("--border-margin", o->border_margin,
                  "Track a feature until its centre is this close to the image border, px, on the "
                  "part of the patch inside the image (2; 12 = the whole patch inside)")
      ->check(finiteIn(0, 1e3));
  cmd->add_option("--reid-keep", o->reid_keep,
                  "Re-identification: how long a lost track waits in the bank, s (ReidConfig::keep_s, " +
                      std::to_string(int(frontend::ReidConfig{}.keep_s)) + ")")
      ->check(finiteIn(0, 1e3));
  cmd->add_option("--reid-radius", o->reid_radius,
                  "Re-identification: a candidate corner is at most this far from the predicted position, "
                  "px (ReidConfig::search_radius_px, " + std::to_string(int(frontend::ReidConfig{}.search_radius_px)) + ")")
      ->check(finiteIn(0, 1e3));
  cmd->add_option("--lag-lead-max", o->lag_lead_max,
                  "Clamp the threshold-lag lead to this many px (TrackerConfig::threshold_lag_max_px, 0.15; "
                  "0 = not clamped)")
      ->check(finiteIn(0, 100));
  cmd->add_flag("--no-reid", o->no_reid,
                "Never continue a lost track under its id when its corner is detected again");
  cmd->add_flag("--no-first-event-skip", o->no_first_event_skip,
                "Use every event: also a pixel's first after a rest of the scene "
                "(TrackerConfig::first_event_skip; README section 2)");
  cmd->add_flag("--no-lag-lead", o->no_lag_lead,
                "Emit the solved positions, not moved forward along the flow by the contrast "
                "threshold's predicted lag (contrast_hint as C; README section 2)");
  cmd->add_option("--viz-frames", o->viz_frames, "Number of visualised frames (6)")->check(finiteIn(1, 1000));
  cmd->add_flag("--no-verify", o->no_verify,
                "Disable the frame verification (align each feature's patch to every frame)");
  cmd->add_flag("--no-correct", o->no_correct,
                "Frame verification only drops features; no position correction");
  cmd->add_option("--verify-ncc", o->verify_ncc, "Frame verification: min NCC (0.95)")->check(finiteIn(-1, 1));
  cmd->add_option("--verify-quadrant-ncc", o->verify_qncc,
                  "Frame verification: min NCC of each textured patch quadrant (-1 = off)")
      ->check(finiteIn(-1, 1));
  cmd->add_option("--verify-quadrant-speed", o->verify_qspeed,
                  "Frame verification: quadrant-shift limit added per px/s of track speed, s (0.002)")
      ->check(finiteIn(0, 1));
  cmd->add_option("--verify-quadrant-shift", o->verify_qshift,
                  "Frame verification: max shift a patch quadrant pulls away, px (0.3)")
      ->check(finiteIn(0, 1e3));
  cmd->add_option("--verify-quadrant-damping", o->verify_qdamp,
                  "Frame verification: damping of the quadrant shift (x trace/2; 0.1)")
      ->check(finiteIn(0, 1e6));
  cmd->add_option("--verify-offset", o->verify_offset,
                  "Frame verification: max |frame - event| position, px (1.5)")
      ->check(finiteIn(0, 1e3));
  cmd->add_option("--reanchor", o->reanchor,
                  "Frame verification: re-anchor the template beyond this deformation (0.05)")
      ->check(finiteIn(0, 1e3));
  cmd->add_option("--max-deform", o->max_deform,
                  "Frame verification: drop beyond this deformation (0.6)")
      ->check(finiteIn(0, 1e3));
  cmd->callback([o, result] { result->exit_code = runTrack(*o); });
}

}  // namespace gpeio::tools

#else
namespace gpeio::tools {
void registerTrack(CLI::App& app, std::shared_ptr<CommandResult> result) {
  registerUnavailable(app, result, "track", "gpeio::frontend");
}
}  // namespace gpeio::tools
#endif

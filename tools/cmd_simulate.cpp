// gpeio simulate: run a scene file and write an ECD folder plus the simulator's extras, or
// with --format bag a ROS1 bag in the ECD topic layout plus its calibration files. Output goes
// to OUT.partial first and is renamed to OUT only when complete, so an interrupted run
// (Ctrl-C) never leaves an output that looks finished.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "bag_calib.h"
#include "commands.h"

#ifdef GPEIO_HAVE_SIMULATOR
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/core/io/rosbag.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/harness/simulated_dataset.h"
#include "gpeio/sim/frame_sim.h"
#include "gpeio/sim/simulator.h"
#endif

namespace gpeio::tools {

#ifdef GPEIO_HAVE_SIMULATOR
namespace {

std::atomic<bool> g_cancel{false};
// C linkage ignores the anonymous namespace: the name must be unique in the program.
extern "C" void gpeioSimulateOnSigint(int) { g_cancel.store(true); }

/// The progress bar on stderr (redrawn in place on a terminal, every 10 % otherwise).
class ProgressBar {
 public:
  explicit ProgressBar(bool tty) : tty_(tty) {}
  void draw(const sim::SimulationProgress& p) {
    const double frac = p.t_end_ns > 0 ? double(p.t_ns) / double(p.t_end_ns) : 1.0;
    const double eta = frac > 1e-6 ? p.wall_s * (1 - frac) / frac : 0;
    const int w = 30, fill = static_cast<int>(frac * w + 0.5);
    if (!tty_ && frac < 1.0 && frac < last_frac_ + 0.1) return;
    last_frac_ = frac;
    std::fprintf(stderr, "%s[%.*s%*s] %5.1f%%  sim %.2f/%.2f s  events %llu  renders %llu  ETA %.0f s%s",
                 tty_ ? "\r" : "", fill, "==============================", w - fill, "",
                 100 * frac, toSeconds(p.t_ns), toSeconds(p.t_end_ns),
                 static_cast<unsigned long long>(p.events),
                 static_cast<unsigned long long>(p.renders), eta, tty_ ? "" : "\n");
  }

 private:
  bool tty_;
  double last_frac_ = -1;
};

/// Streams events and frames into the output folder and draws the progress bar.
class FolderSink final : public sim::SimulationSink {
 public:
  FolderSink(const std::filesystem::path& dir, bool tty)
      : dir_(dir), events_((dir / "events.txt").string()), progress_(tty) {
    std::filesystem::create_directories(dir / "images");
  }
  void onEvents(const std::vector<Event>& ev) override { events_.write(ev); }
  void onFrame(const sim::ApsFrame& f) override {
    char name[64];
    std::snprintf(name, sizeof(name), "images/frame_%08zu.png", images_.size());
    sim::writeFramePng((dir_ / name).string(), f.image);
    images_.push_back({f.t_ns, name});
  }
  void onProgress(const sim::SimulationProgress& p) override { progress_.draw(p); }
  void close() { events_.close(); }
  const std::vector<io::ImageStamp>& images() const { return images_; }

 private:
  std::filesystem::path dir_;
  io::EventWriter events_;
  std::vector<io::ImageStamp> images_;
  ProgressBar progress_;
};

// The ECD bags' topics (rpg_dvs_ros driver names; ground truth of the motion-capture system).
constexpr const char* kBagEvents = "/dvs/events";
constexpr const char* kBagImu = "/dvs/imu";
constexpr const char* kBagImage = "/dvs/image_raw";
constexpr const char* kBagCameraInfo = "/dvs/camera_info";
constexpr const char* kBagPose = "/optitrack/davis";

/// Streams events (as EventArrays of at most 1 ms or 50,000 events, each stamped with its
/// first event's time, like the DVS driver's packets) and frames into a bag.
class BagSink final : public sim::SimulationSink {
 public:
  BagSink(io::RosbagWriter& bag, const CameraModel& cam, bool tty)
      : bag_(bag), cam_(cam), progress_(tty) {}
  void onEvents(const std::vector<Event>& ev) override {
    for (const Event& e : ev) {
      if (!pending_.empty() && (e.t_ns - pending_.front().t_ns >= kArrayNs || pending_.size() >= kArrayMax))
        flush();
      pending_.push_back(e);
    }
  }
  void onFrame(const sim::ApsFrame& f) override {
    bag_.writeImage(kBagImage, f.t_ns, f.image.width, f.image.height, sim::quantizeTo8Bit(f.image));
  }
  void onProgress(const sim::SimulationProgress& p) override { progress_.draw(p); }
  void flush() {
    if (pending_.empty()) return;
    bag_.writeEvents(kBagEvents, pending_.front().t_ns, cam_.width, cam_.height, pending_);
    pending_.clear();
  }

 private:
  static constexpr Timestamp kArrayNs = 1'000'000;
  static constexpr std::size_t kArrayMax = 50'000;
  io::RosbagWriter& bag_;
  CameraModel cam_;
  std::vector<Event> pending_;
  ProgressBar progress_;
};

/// The rest of a bag after the run: IMU, camera info, and the ground truth as the camera's
/// pose T_w_c = T_w_b T_b_c (what the ECD's motion capture gives on /optitrack/davis).
void writeBagRest(io::RosbagWriter& bag, const sim::SceneConfig& scene, const sim::SimulationOutput& out) {
  for (const ImuSample& s : out.imu) bag.writeImu(kBagImu, s);
  bag.writeCameraInfo(kBagCameraInfo, out.t0_ns, scene.calib.camera);
  for (const sim::GroundTruthRow& r : out.groundtruth)
    bag.writePose(kBagPose, {r.t_ns, r.T_w_b * scene.calib.T_b_c});
}

int runSimulate(const std::string& scene_path, double duration, long long seed,
                const std::string& out_dir, bool force, bool no_render,
                const std::vector<std::string>& sets, const std::string& format) {
  namespace fs = std::filesystem;
  const fs::path out(out_dir);
  if (format != "folder" && format != "bag") {
    std::cerr << "gpeio simulate: --format must be folder or bag, got '" << format << "'\n";
    return 2;
  }
  if (fs::exists(out) && !force) {
    std::cerr << "gpeio simulate: output '" << out_dir << "' exists; pass --force to replace it\n";
    return 2;
  }
  // A bag has no field for T_b_c or the IMU noise (the ECD's bags do not either): they go
  // beside it as Kalibr files, so a run can be given the scene's own calibration.
  const BagCalibFiles bag_calib = bagCalibFiles(out);
  if (format == "bag" && !force)
    for (const std::string& f : {bag_calib.camchain, bag_calib.imu})
      if (fs::exists(f)) {
        std::cerr << "gpeio simulate: '" << f << "' exists; pass --force to replace it\n";
        return 2;
      }
  sim::SceneLoadOptions load_opt;
  for (const std::string& kv : sets) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "gpeio simulate: --set expects key.path=value, got '" << kv << "'\n";
      return 2;
    }
    load_opt.overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  sim::SceneConfig scene = sim::loadScene(scene_path, load_opt);
  if (seed >= 0) sim::applySeed(&scene, static_cast<std::uint64_t>(seed));
  sim::Simulator simulator(scene);
  sim::SimulationOptions opt;
  opt.duration_ns = duration > 0 ? fromSecondsChecked(duration, "--duration") : 0;
  opt.render = !no_render;
  opt.cancel = &g_cancel;
  g_cancel = false;
  const fs::path partial = out.string() + ".partial";
  sim::SimulationOutput res;
  if (format == "bag") {
    io::RosbagWriter bag(out.string(), force);  // OUT.partial until close()
    BagSink sink(bag, scene.calib.camera, isatty(2) != 0);
    auto old_handler = std::signal(SIGINT, gpeioSimulateOnSigint);
    res = simulator.run(opt, &sink);
    std::signal(SIGINT, old_handler);
    if (isatty(2)) std::fprintf(stderr, "\n");
    if (res.cancelled) {
      std::cerr << "gpeio simulate: interrupted; no bag written\n";
      return 130;  // the writer removes its partial file
    }
    sink.flush();
    writeBagRest(bag, scene, res);
    io::writeKalibrCamchain(bag_calib.camchain, scene.calib, force);
    io::writeKalibrImu(bag_calib.imu, scene.imu.noise, force);
    bag.close();
  } else {
    fs::remove_all(partial);
    fs::create_directories(partial);
    auto old_handler = std::signal(SIGINT, gpeioSimulateOnSigint);
    FolderSink sink(partial, isatty(2) != 0);
    res = simulator.run(opt, &sink);
    std::signal(SIGINT, old_handler);
    sink.close();
    if (isatty(2)) std::fprintf(stderr, "\n");
    if (res.cancelled) {
      std::cerr << "gpeio simulate: interrupted; incomplete output left in " << partial.string()
                << "\n";
      return 130;
    }
    harness::writeSimulatedDataset(partial.string(), scene, res, sink.images(), false);
    io::commitDirectory(partial.string(), out.string());  // --force: swapped in only when complete
  }
  std::cout << "gpeio simulate: " << scene.name << ", " << toSeconds(res.t1_ns - res.t0_ns)
            << " s simulated in " << res.wall_s << " s: " << res.num_events << " events, "
            << res.num_renders << " renders, " << res.imu.size() << " IMU samples, " << res.num_frames
            << " frames, "
            << res.landmarks.size() << " landmarks, " << res.tracks.size()
            << " track observations -> " << out_dir << "\n";
  if (format == "bag")
    std::cout << "gpeio simulate: calibration beside the bag; run it with --calib "
              << bag_calib.camchain << " --imu-calib " << bag_calib.imu << "\n";
  return 0;
}

}  // namespace
#endif

void registerSimulate(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "simulate", "Simulate a scene file into an ECD folder (events, IMU, frames, ground truth)");
  auto scene = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto duration = std::make_shared<double>(0.0);
  auto seed = std::make_shared<long long>(-1);
  auto force = std::make_shared<bool>(false);
  auto no_render = std::make_shared<bool>(false);
  auto sets = std::make_shared<std::vector<std::string>>();
  auto format = std::make_shared<std::string>("folder");
  cmd->add_option("--scene", *scene, "Scene file (scenes/<name>.yaml)")->required();
  cmd->add_option("--out", *out, "Output directory, or bag file with --format bag (must not exist "
                                 "unless --force)")->required();
  cmd->add_option("--format", *format,
                  "folder: ECD text folder plus the simulator's extras; bag: a ROS1 bag in the "
                  "ECD layout (/dvs/events dvs_msgs/EventArray, /dvs/imu, /dvs/image_raw, "
                  "/dvs/camera_info, /optitrack/davis PoseStamped of the camera), with OUT.camchain.yaml "
                  "and OUT.imu.yaml (Kalibr: T_cam_imu, IMU noise) beside it for --calib / --imu-calib")
      ->capture_default_str();
  cmd->add_option("--duration", *duration,
                  "Simulated seconds (default: the scene's duration_s, else the whole trajectory)")
      ->check(finiteIn(0, 1e5, true));
  cmd->add_option("--seed", *seed, "Master seed (default: the scene's seed)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--force", *force, "Replace an existing output directory");
  cmd->add_flag("--no-render", *no_render,
                "IMU, ground truth, landmarks and ideal tracks only (no events or frames)");
  cmd->add_option("--set", *sets,
                  "Override a scene key before validation, e.g. --set events.C_pos=0.2 "
                  "(repeatable; the value is YAML; an unknown key is an error)");
  cmd->callback([=] {
#ifdef GPEIO_HAVE_SIMULATOR
    result->exit_code = runSimulate(*scene, *duration, *seed, *out, *force, *no_render, *sets, *format);
#else
    std::cerr << "gpeio simulate: built without the simulator\n";
    result->exit_code = 2;
#endif
  });
}

}  // namespace gpeio::tools

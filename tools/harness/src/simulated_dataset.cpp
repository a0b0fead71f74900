// Simulated datasets read in memory (see simulated_dataset.h).
#include "gpeio/harness/simulated_dataset.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/core/io/output_file.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/sim/faults.h"
#include "gpeio/sim/simulator.h"

namespace gpeio::harness {

namespace fs = std::filesystem;

void writeSimulatedDataset(const std::string& dir, const sim::SceneConfig& scene,
                           const sim::SimulationOutput& out,
                           const std::vector<io::ImageStamp>& images, bool in_memory_frames) {
  const std::string d = dir + "/";
  // The nan_imu fault writes non-finite samples on purpose (a reader must refuse them).
  const bool nan_fault = std::any_of(scene.faults.begin(), scene.faults.end(), [](const sim::FaultConfig& f) {
    return f.type == sim::FaultType::NanImu;
  });
  io::writeEcdImu(d + "imu.txt", out.imu, false, nan_fault);
  std::vector<StampedPose> gt;
  std::vector<io::GroundTruthState> full;
  for (const sim::GroundTruthRow& r : out.groundtruth) {
    gt.push_back({r.t_ns, r.T_w_b});
    io::GroundTruthState s;
    s.state.t_ns = r.t_ns;
    s.state.T_w_b = r.T_w_b;
    s.state.v_w = r.v_w;
    s.state.b_a = r.b_a;
    s.state.b_g = r.b_g;
    s.omega_b = r.omega_b;
    full.push_back(s);
  }
  io::writeEcdGroundTruth(d + "groundtruth.txt", gt);
  io::writeGroundTruthFull(d + "groundtruth_full.txt", full);
  std::vector<io::Landmark> lms;
  for (const sim::SimLandmark& l : out.landmarks) lms.push_back({l.id, l.p_w});
  io::writeLandmarks(d + "landmarks.txt", lms);
  io::TrackErrorModel ideal_noise;  // independent N(0, pixel_sigma^2) per axis
  ideal_noise.sigma_px = scene.tracks.pixel_sigma;
  io::writeTracks(d + "tracks_ideal.txt", out.tracks, false, &ideal_noise);
  if (!in_memory_frames) io::writeEcdImages(d + "images.txt", images);
  if (scene.calib.camera.distortion != Distortion::Equidistant) {
    io::writeEcdCalib(d + "calib.txt", scene.calib.camera);
  }
  io::writeKalibrCamchain(d + "camera.yaml", scene.calib);
  io::writeKalibrImu(d + "imu.yaml", scene.imu.noise);
  io::writeTextFile(d + "scene_effective.yaml", sim::sceneToYaml(scene));
  if (!scene.faults.empty()) io::writeTextFile(d + "faults.txt", sim::faultsTable(scene.faults));
}

namespace {

/// The PNG round trip of the text path, in memory: 8-bit quantization as sim::writeFramePng,
/// then the front-end's readIntensityImage conversion (OpenCV, scale 1/255).
ImageF asDecodedPng(const ImageF& image) {
  std::vector<std::uint8_t> px = sim::quantizeTo8Bit(image);
  const cv::Mat m(image.height, image.width, CV_8UC1, px.data());
  cv::Mat f;
  m.convertTo(f, CV_32F, 1.0 / 255.0);
  ImageF img(f.cols, f.rows);
  for (int y = 0; y < f.rows; ++y) {
    const float* row = f.ptr<float>(y);
    for (int x = 0; x < f.cols; ++x) img.at(x, y) = row[x];
  }
  return img;
}

/// The simulator's render loop in its own thread; events wait in a bounded queue, frames
/// (decoded as from their PNG files) until they are loaded.
class LiveSimulation final : public sim::SimulationSink {
 public:
  LiveSimulation(const sim::SceneConfig& scene, std::shared_ptr<const sim::Trajectory> traj,
                 sim::SimulationOptions opt, std::size_t bound)
      : scene_path_(scene.path), bound_(std::max<std::size_t>(1, bound)) {
    opt.render = true;
    opt.cancel = &cancel_;
    thread_ = std::thread([this, scene, traj, opt] {
      try {
        sim::Simulator simulator(scene, traj);
        simulator.run(opt, this);
      } catch (...) {
        std::lock_guard<std::mutex> lk(m_);
        error_ = std::current_exception();
      }
      std::lock_guard<std::mutex> lk(m_);
      finished_ = true;
      cv_.notify_all();
    });
  }
  ~LiveSimulation() override {
    {
      std::lock_guard<std::mutex> lk(m_);
      cancel_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  LiveSimulation(const LiveSimulation&) = delete;
  LiveSimulation& operator=(const LiveSimulation&) = delete;

  const std::string& scenePath() const { return scene_path_; }

  /// The small outputs, once the simulator has them (before its render loop); rethrows a
  /// simulator error.
  sim::SimulationOutput streams() {
    std::unique_lock<std::mutex> lk(m_);
    cv_.wait(lk, [&] { return have_streams_ || finished_; });
    if (!have_streams_) {
      if (error_) std::rethrow_exception(error_);
      throw std::runtime_error(scene_path_ + ": the simulation ended before its IMU and ground truth");
    }
    return std::move(streams_);
  }

  /// Appends up to n events to out, waiting for the simulator; false when it has finished and
  /// every event was taken. Rethrows a simulator error once the events before it are taken.
  bool pop(std::vector<Event>& out, std::size_t n) {
    std::unique_lock<std::mutex> lk(m_);
    while (out.size() < n) {
      cv_.wait(lk, [&] { return !q_.empty() || finished_; });
      if (q_.empty()) break;
      std::vector<Event>& front = q_.front();
      const std::size_t k = std::min(n - out.size(), front.size() - used_);
      out.insert(out.end(), front.begin() + used_, front.begin() + used_ + k);
      used_ += k;
      queued_ -= k;
      if (used_ == front.size()) {
        q_.pop_front();
        used_ = 0;
      }
      cv_.notify_all();
    }
    if (out.empty() && error_) std::rethrow_exception(error_);
    return !out.empty();
  }

  /// Frame `index` of the simulator (frames are loaded in time order; earlier ones are freed).
  sim::ApsFrame frame(std::size_t index) {
    std::unique_lock<std::mutex> lk(m_);
    cv_.wait(lk, [&] { return frames_made_ > index || finished_; });
    if (index < first_kept_)
      throw std::logic_error(scene_path_ + ": in-memory frame " + std::to_string(index) +
                             " was requested after a later one (frames are read in time order)");
    const auto it = frames_.find(index);
    if (it == frames_.end()) {
      if (error_) std::rethrow_exception(error_);
      throw std::runtime_error(scene_path_ + ": the simulator made " + std::to_string(frames_made_) +
                               " frames, not frame " + std::to_string(index));
    }
    frames_.erase(frames_.begin(), it);
    first_kept_ = index;
    return it->second;
  }

 private:
  void onStreams(const sim::SimulationOutput& out) override {
    std::lock_guard<std::mutex> lk(m_);
    streams_ = out;
    have_streams_ = true;
    cv_.notify_all();
  }
  void onEvents(const std::vector<Event>& ev) override {
    std::unique_lock<std::mutex> lk(m_);
    // the bound holds memory; a waiting reader of a frame never waits for these events (the
    // simulator hands a frame over before the events after its time)
    cv_.wait(lk, [&] { return queued_ < bound_ || cancel_; });
    if (cancel_) return;
    q_.push_back(ev);
    queued_ += ev.size();
    cv_.notify_all();
  }
  void onFrame(const sim::ApsFrame& f) override {
    sim::ApsFrame decoded{f.t_ns, asDecodedPng(f.image)};
    std::lock_guard<std::mutex> lk(m_);
    frames_.emplace(frames_made_++, std::move(decoded));
    cv_.notify_all();
  }

  const std::string scene_path_;
  const std::size_t bound_;
  std::atomic<bool> cancel_{false};
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::vector<Event>> q_;
  std::size_t used_ = 0, queued_ = 0;  // events taken from q_.front(); events in q_ not taken
  std::map<std::size_t, sim::ApsFrame> frames_;
  std::size_t frames_made_ = 0, first_kept_ = 0;
  sim::SimulationOutput streams_;
  bool have_streams_ = false;
  std::exception_ptr error_;
  bool finished_ = false;
  std::thread thread_;  // last: starts after the members above exist
};

/// The live simulation's events in batches of exactly batch_size (as the text reader gives),
/// checked as the text reader checks events.txt.
class LiveEventStream final : public io::EventStream {
 public:
  LiveEventStream(std::shared_ptr<LiveSimulation> live, const io::EventStreamOptions& o)
      : live_(std::move(live)), o_(o) {
    if (o_.batch_size == 0) o_.batch_size = 1;
  }
  bool next(std::vector<Event>& batch) override {
    batch.clear();
    if (!live_->pop(batch, o_.batch_size)) return false;
    for (const Event& e : batch) {
      const bool outside = (o_.width > 0 && e.x >= o_.width) || (o_.height > 0 && e.y >= o_.height);
      if (e.t_ns < last_t_ || outside || (e.polarity != 1 && e.polarity != -1)) {
        throw std::runtime_error(live_->scenePath() + ": simulated event " + std::to_string(count_) +
                                 " (t " + std::to_string(e.t_ns) + " ns, x " + std::to_string(e.x) +
                                 ", y " + std::to_string(e.y) + ", polarity " +
                                 std::to_string(int(e.polarity)) +
                                 ") is out of order, outside the sensor or of no polarity");
      }
      last_t_ = e.t_ns;
      ++count_;
    }
    return true;
  }

 private:
  std::shared_ptr<LiveSimulation> live_;
  io::EventStreamOptions o_;
  Timestamp last_t_ = std::numeric_limits<Timestamp>::min();
  std::uint64_t count_ = 0;
};

/// The dataset folder's small streams (the files writeSimulatedDataset wrote, read by the
/// ECD readers) and the events and frames of the live simulation (none without rendering).
class SimulatedSource final : public io::DatasetSource {
 public:
  SimulatedSource(const std::string& dir, std::shared_ptr<LiveSimulation> live,
                  std::vector<io::FrameRef> frames)
      : path_(dir), folder_(io::listEcdFolder(dir)), live_(std::move(live)), frames_(std::move(frames)) {
    // Events and frames are the live simulation's, never files of the folder.
    folder_.events.clear();
    folder_.images.clear();
  }

  std::string format() const override { return io::formatName(io::FileFormat::EcdFolder); }
  const std::string& path() const override { return path_; }
  bool has(io::DatasetStream s) const override {
    switch (s) {
      case io::DatasetStream::Events: return live_ != nullptr;
      case io::DatasetStream::Frames: return live_ != nullptr && !frames_.empty();
      case io::DatasetStream::Imu: return !folder_.imu.empty();
      case io::DatasetStream::GroundTruth: return !folder_.groundtruth.empty();
      case io::DatasetStream::GroundTruthStates: return !folder_.groundtruth_full.empty();
      case io::DatasetStream::Landmarks: return !folder_.landmarks.empty();
    }
    return false;
  }
  std::string where(io::DatasetStream s) const override {
    const char* file = s == io::DatasetStream::Imu ? "imu.txt"
                       : s == io::DatasetStream::GroundTruth ? "groundtruth.txt"
                       : s == io::DatasetStream::GroundTruthStates ? "groundtruth_full.txt"
                       : s == io::DatasetStream::Landmarks ? "landmarks.txt" : nullptr;
    if (file) return (fs::path(path_) / file).string();
    return path_ + " (" + io::datasetStreamName(s) + ", simulated in memory" +
           (live_ ? " from " + live_->scenePath() : std::string(": none without rendering")) + ")";
  }
  std::unique_ptr<io::EventStream> openEvents(const io::EventStreamOptions& o) const override {
    if (!live_) throw std::runtime_error(where(io::DatasetStream::Events) + ": no events");
    if (opened_.exchange(true))
      throw std::logic_error(where(io::DatasetStream::Events) + ": the events can be read once");
    return std::make_unique<LiveEventStream>(live_, o);
  }
  std::vector<ImuSample> imu() const override {
    return folder_.imu.empty() ? std::vector<ImuSample>{} : io::readEcdImu(folder_.imu);
  }
  std::vector<io::FrameRef> frames() const override { return live_ ? frames_ : std::vector<io::FrameRef>{}; }
  ImageF loadFrame(const io::FrameRef& f) const override {
    const auto it = std::lower_bound(frames_.begin(), frames_.end(), f.t_ns,
                                     [](const io::FrameRef& a, Timestamp t) { return a.t_ns < t; });
    if (!live_ || it == frames_.end() || it->t_ns != f.t_ns)
      throw std::runtime_error(where(io::DatasetStream::Frames) + ": no frame at " +
                               std::to_string(f.t_ns) + " ns");
    sim::ApsFrame fr = live_->frame(static_cast<std::size_t>(it - frames_.begin()));
    if (fr.t_ns != f.t_ns)
      throw std::runtime_error(where(io::DatasetStream::Frames) + ": frame " +
                               std::to_string(it - frames_.begin()) + " is stamped " +
                               std::to_string(fr.t_ns) + " ns, its schedule says " +
                               std::to_string(f.t_ns) + " ns");
    return std::move(fr.image);
  }
  std::vector<StampedPose> groundTruthPoses() const override {
    return folder_.groundtruth.empty() ? std::vector<StampedPose>{}
                                       : io::readEcdGroundTruth(folder_.groundtruth);
  }
  std::vector<io::GroundTruthState> groundTruthStates() const override {
    return folder_.groundtruth_full.empty() ? std::vector<io::GroundTruthState>{}
                                            : io::readGroundTruthFull(folder_.groundtruth_full);
  }
  std::vector<io::Landmark> landmarks() const override {
    return folder_.landmarks.empty() ? std::vector<io::Landmark>{} : io::readLandmarks(folder_.landmarks);
  }
  /// As the ECD folder reader: camera.yaml (else calib.txt) and imu.yaml.
  io::DatasetCalibration calibration() const override {
    io::DatasetCalibration c;
    if (const auto cam = io::loadEcdCamera(folder_)) {
      c.camera_imu = *cam;
      c.has_camera = true;
      c.extrinsics_known = !folder_.camera_yaml.empty();
    }
    if (!folder_.imu_yaml.empty()) {
      c.imu_noise = io::readKalibrImu(folder_.imu_yaml);
      c.imu_noise_known = true;
    }
    return c;
  }

 private:
  std::string path_;
  io::EcdFolder folder_;
  std::shared_ptr<LiveSimulation> live_;
  std::vector<io::FrameRef> frames_;
  mutable std::atomic<bool> opened_{false};
};

/// The stamps of the frames the render loop will make over [t0, t1]: the same frame simulator
/// and frame faults over blank renders (frames whose exposure ends by t1, as Simulator::run).
std::vector<io::FrameRef> frameSchedule(const sim::SceneConfig& scene, Timestamp t0, Timestamp t1,
                                        const std::string& dir) {
  std::vector<io::FrameRef> out;
  if (!scene.frames_enabled) return out;
  const CameraModel& cam = scene.calib.camera;
  sim::FrameSimulator frames(cam.width, cam.height, scene.frames, t0);
  sim::FrameFaults faults(scene.faults);
  const sim::RenderFn blank = [&](Timestamp, ImageF& img) { img = ImageF(cam.width, cam.height, 0.5f); };
  while (frames.nextFrameTime() <= t1 && frames.nextFrameTime() + scene.frames.exposure_ns / 2 <= t1) {
    sim::ApsFrame fr = frames.captureNext(blank);
    faults.apply(&fr);
    out.push_back({fr.t_ns, dir + "/frame " + std::to_string(out.size()) + " (in memory)"});
  }
  return out;
}

}  // namespace


std::shared_ptr<const io::DatasetSource> simulateDataset(const SimulatedDatasetConfig& c,
                                                         const std::string& dataset_dir) {
  sim::SceneLoadOptions load;
  for (const std::string& kv : c.sets) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument(c.scene_path + ": scene override '" + kv +
                                  "' is not section.key=value");
    load.overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  sim::SceneConfig scene = sim::loadScene(c.scene_path, load);
  if (c.seed >= 0) sim::applySeed(&scene, static_cast<std::uint64_t>(c.seed));
  if (fs::exists(dataset_dir))
    throw std::runtime_error(dataset_dir + ": exists (a simulated dataset is written only anew)");
  sim::SimulationOptions opt;
  opt.duration_ns = c.duration_s > 0 ? fromSecondsChecked(c.duration_s, "duration_s") : 0;
  opt.render = false;
  const std::shared_ptr<const sim::Trajectory> traj = sim::makeTrajectory(scene);
  sim::Simulator simulator(scene, traj);
  const auto [t0, t1] = simulator.timeRange(opt);
  // with rendering, the small streams come from the simulator thread before its render loop
  std::shared_ptr<LiveSimulation> live;
  if (c.render) live = std::make_shared<LiveSimulation>(scene, traj, opt, c.max_queued_events);
  const sim::SimulationOutput out = live ? live->streams() : simulator.run(opt);
  const std::string partial = dataset_dir + ".partial";
  fs::remove_all(partial);
  fs::create_directories(partial);
  writeSimulatedDataset(partial, scene, out, {}, c.render);
  io::commitDirectory(partial, dataset_dir);
  return std::make_shared<SimulatedSource>(
      dataset_dir, live,
      c.render ? frameSchedule(scene, t0, t1, dataset_dir) : std::vector<io::FrameRef>{});
}

}  // namespace gpeio::harness

// gpeio inspect <path>: what a dataset folder or file holds (counts, time span, rates,
// resolution, polarity balance, gaps) and what was refused (errors with file:line).
// Exit code 0 when everything parsed, 1 when something was refused, 2 for a bad path.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "commands.h"
#include "gpeio/core/io/aedat4.h"
#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/euroc.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/core/io/rosbag.h"
#include "gpeio/core/io/summary.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/core/io/tum.h"

namespace gpeio::tools {

namespace {

namespace fs = std::filesystem;
using namespace gpeio::io;

std::string duration(double ns) {
  char b[64];
  const double a = std::abs(ns);
  if (a < 1e3) std::snprintf(b, sizeof b, "%.0f ns", ns);
  else if (a < 1e6) std::snprintf(b, sizeof b, "%.3f us", ns * 1e-3);
  else if (a < 1e9) std::snprintf(b, sizeof b, "%.3f ms", ns * 1e-6);
  else std::snprintf(b, sizeof b, "%.3f s", ns * 1e-9);
  return b;
}

/// unit: "ev/s", "Hz", "obs/s" (prefixed with k or M for large rates).
std::string rate(double hz, const char* unit) {
  char b[64];
  if (hz >= 1e6) std::snprintf(b, sizeof b, "%.3f M%s", hz * 1e-6, unit);
  else if (hz >= 1e3) std::snprintf(b, sizeof b, "%.3f k%s", hz * 1e-3, unit);
  else std::snprintf(b, sizeof b, "%.3f %s", hz, unit);
  return b;
}

class Inspector {
 public:
  Inspector(std::ostream& out, int width, int height, DatasetOpenOptions open = {})
      : out_(out), width_(width), height_(height), open_(std::move(open)) {}
  int refused() const { return refused_; }

  void run(const std::string& path) {
    const FileFormat f = detectFormat(path);
    out_ << path << ": " << formatName(f) << "\n";
    switch (f) {
      case FileFormat::EcdFolder: return ecdFolder(path);
      case FileFormat::EurocFolder: return eurocFolder(path);
      case FileFormat::EcdEvents: return guarded([&] { events(path, width_, height_, "  "); });
      case FileFormat::EcdImu: return guarded([&] { imu(readEcdImu(path), "  "); });
      case FileFormat::EurocImuCsv: return guarded([&] { imu(readEurocImu(path), "  "); });
      case FileFormat::EcdGroundTruth:
      case FileFormat::TumTrajectory: return guarded([&] { poses(readTum(path), "  "); });
      case FileFormat::CsvTrajectory: return guarded([&] { poses(readCsvTrajectory(path), "  "); });
      case FileFormat::EurocGroundTruthCsv: return guarded([&] { states(readEurocGroundTruth(path), "  "); });
      case FileFormat::GroundTruthFull: return guarded([&] { full(readGroundTruthFull(path), "  "); });
      case FileFormat::EcdImages: return guarded([&] { images(path, "  "); });
      case FileFormat::EcdCalib: return guarded([&] { camera(readEcdCalib(path), "  "); });
      case FileFormat::Landmarks:
        return guarded([&] { out_ << "  " << readLandmarks(path).size() << " landmarks\n"; });
      case FileFormat::Tracks: return guarded([&] { tracks(path, "  "); });
      case FileFormat::KalibrCamchain: return guarded([&] { camchain(path, "  "); });
      case FileFormat::KalibrImu: return guarded([&] { imuNoise(readKalibrImu(path), "  "); });
      case FileFormat::EurocSensorYaml: return guarded([&] { sensor(path, "  "); });
      case FileFormat::Aedat4:
        guarded([&] { aedat4(path); });
        return guarded([&] { source(path, false); });
      case FileFormat::Rosbag:
        guarded([&] { rosbag(path); });
        return guarded([&] { source(path, false); });
      case FileFormat::MvsecHdf5: return guarded([&] { source(path, true); });
      case FileFormat::Unknown:
        refuse(path + ": format not recognised");
        return;
    }
  }

 private:
  template <typename F>
  void guarded(F&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      refuse(e.what());
    }
  }
  void refuse(const std::string& what) {
    out_ << "  REFUSED: " << what << "\n";
    ++refused_;
  }

  void series(const TimeSeriesSummary& s, const char* unit, const std::string& in) {
    out_ << in << "t " << formatNsAsSeconds(s.first) << " .. " << formatNsAsSeconds(s.last)
         << " s (span " << duration(static_cast<double>(s.last - s.first)) << "), mean rate "
         << rate(s.meanRateHz(), unit) << "\n";
    out_ << in << "gaps: largest " << duration(static_cast<double>(s.largest_gap)) << " (ending at "
         << formatNsAsSeconds(s.largest_gap_at) << " s), median period "
         << duration(s.median_period_ns) << (s.median_exact ? "" : " (histogram, +-0.3%)") << ", "
         << s.gaps_over_5x_median << " gaps > 5x median";
    if (s.zero_intervals) out_ << ", " << s.zero_intervals << " repeated stamps";
    out_ << "\n";
  }

  void events(const std::string& path, int w, int h, const std::string& in) {
    EventReaderConfig cfg;
    cfg.width = w;
    cfg.height = h;
    cfg.allow_empty = true;  // inspection reports "events: 0" instead of refusing the file
    EventReader r(path, cfg);
    const EventSummary s = summarizeEvents(r);
    out_ << in << "events: " << s.time.count << "\n";
    if (s.time.count == 0) return;
    series(s.time, "ev/s", in);
    const double n = static_cast<double>(s.on + s.off);
    char b[160];
    std::snprintf(b, sizeof b, "polarity: ON %llu (%.1f%%), OFF %llu (%.1f%%)",
                  static_cast<unsigned long long>(s.on), 100.0 * s.on / n,
                  static_cast<unsigned long long>(s.off), 100.0 * s.off / n);
    out_ << in << b << "\n";
    out_ << in << "resolution: ";
    if (w > 0 && h > 0) out_ << w << "x" << h << " (from calibration; every event inside)";
    else out_ << (s.max_x + 1) << "x" << (s.max_y + 1) << " (from the largest pixel seen)";
    out_ << "\n";
    for (const std::string& wmsg : s.warnings) out_ << in << "WARNING: " << wmsg << "\n";
  }

  /// Count, ON share and time series of the events `next(batch)` yields to its end.
  template <class Next>
  void eventBatches(Next&& next, const std::string& in) {
    TimeSeriesAccumulator acc;
    std::vector<Event> b;
    std::uint64_t on = 0;
    while (next(b))
      for (const Event& e : b) {
        acc.add(e.t_ns);
        on += e.polarity > 0;
      }
    const TimeSeriesSummary s = acc.summary();
    char line[160];
    std::snprintf(line, sizeof line, "events: %llu (ON %.1f%%)", static_cast<unsigned long long>(s.count),
                  s.count ? 100.0 * static_cast<double>(on) / static_cast<double>(s.count) : 0.0);
    out_ << in << line << "\n";
    if (s.count) series(s, "ev/s", in);
  }

  enum class RecordKind { Events, Imu, Frames };

  /// One stream (AEDAT4) or topic (bag) of events, IMU samples or frames, read to its end.
  template <class Reader, class Config>
  void recordingStream(const std::string& path, const Config& cfg, RecordKind kind, const std::string& in) {
    Reader r(path, cfg);
    TimeSeriesAccumulator acc;
    if (kind == RecordKind::Events) {
      eventBatches([&](std::vector<Event>& b) { return r.nextEvents(b, 1 << 16); }, in);
    } else if (kind == RecordKind::Imu) {
      std::vector<ImuSample> b, all;
      while (r.nextImu(b, 1 << 12)) all.insert(all.end(), b.begin(), b.end());
      imu(all, in);
    } else {
      RecordedFrame f;
      std::string shape;
      while (r.nextFrame(f)) {
        acc.add(f.t_ns);
        shape = std::to_string(f.width) + "x" + std::to_string(f.height) + " " + f.encoding;
      }
      const TimeSeriesSummary s = acc.summary();
      out_ << in << "frames: " << s.count << (s.count ? " (last " + shape + ")" : "") << "\n";
      if (s.count) series(s, "Hz", in);
    }
  }

  void aedat4(const std::string& path) {
    Aedat4Reader r(path);
    out_ << "  compression " << r.compression() << ", " << r.streams().size() << " streams\n";
    for (const Aedat4StreamCount& c : r.countPackets()) {
      const Aedat4Stream& st = c.stream;
      out_ << "  stream " << st.id << " " << st.type << " '" << st.name << "'";
      if (st.width > 0) out_ << " " << st.width << "x" << st.height;
      if (!st.source.empty()) out_ << " from " << st.source;
      out_ << ": " << c.packets << " packets, " << c.stored_bytes << " bytes stored\n";
      Aedat4ReaderConfig cfg;
      cfg.stream_id = st.id;
      if (st.type == "EVTS") guarded([&] { recordingStream<Aedat4Reader>(path, cfg, RecordKind::Events, "    "); });
      else if (st.type == "IMUS") guarded([&] { recordingStream<Aedat4Reader>(path, cfg, RecordKind::Imu, "    "); });
      else if (st.type == "FRME") guarded([&] { recordingStream<Aedat4Reader>(path, cfg, RecordKind::Frames, "    "); });
      else out_ << "    (type not decoded)\n";
    }
  }

  void rosbag(const std::string& path) {
    RosbagReader r(path);
    out_ << "  " << r.topics().size() << " topics\n";
    for (const RosbagTopic& t : r.topics()) {
      out_ << "  " << t.topic << " " << t.datatype << ": " << t.messages << " messages";
      if (t.messages > 1) {
        const double span = static_cast<double>(t.last_ns - t.first_ns);
        out_ << ", record time " << formatNsAsSeconds(t.first_ns) << " .. " << formatNsAsSeconds(t.last_ns)
             << " s (span " << duration(span) << "), "
             << rate(span > 0 ? static_cast<double>(t.messages - 1) / (span * 1e-9) : 0.0, "Hz");
      }
      out_ << "\n";
      RosbagReaderConfig cfg;
      cfg.topic = t.topic;
      const std::string& type = t.datatype;
      if (type == "dvs_msgs/EventArray") guarded([&] { recordingStream<RosbagReader>(path, cfg, RecordKind::Events, "    "); });
      else if (type == "sensor_msgs/Imu") guarded([&] { recordingStream<RosbagReader>(path, cfg, RecordKind::Imu, "    "); });
      else if (type == "sensor_msgs/Image") guarded([&] { recordingStream<RosbagReader>(path, cfg, RecordKind::Frames, "    "); });
      else if (type == "geometry_msgs/PoseStamped" || type == "nav_msgs/Odometry") {
        guarded([&] {
          RosbagReader pr(path, cfg);
          std::vector<StampedPose> all, b;
          while (pr.nextPoses(b, 1 << 12)) all.insert(all.end(), b.begin(), b.end());
          poses(all, "    ");
        });
      } else if (type == "sensor_msgs/CameraInfo") {
        guarded([&] {
          RosbagReader cr(path, cfg);
          RosCameraInfo ci;
          if (cr.nextCameraInfo(ci))
            out_ << "    camera " << ci.width << "x" << ci.height << " fx " << ci.K[0] << " fy " << ci.K[4]
                 << " cx " << ci.K[2] << " cy " << ci.K[5] << ", " << ci.distortion_model << " ("
                 << ci.D.size() << " coefficients)\n";
        });
      } else {
        out_ << "    (type not decoded)\n";
      }
    }
  }

  /// What openDataset makes of the recording (what `gpeio run` / `track` read); with
  /// counts, each stream is read to its end and summarised.
  void source(const std::string& path, bool counts) {
    const std::unique_ptr<DatasetSource> src = openDataset(path, open_);
    out_ << "  as a dataset (" << src->format() << "):\n";
    for (DatasetStream s : {DatasetStream::Events, DatasetStream::Imu, DatasetStream::Frames,
                            DatasetStream::GroundTruth}) {
      out_ << "   " << datasetStreamName(s) << ": " << (src->has(s) ? src->where(s) : "none") << "\n";
      if (!counts || !src->has(s)) continue;
      guarded([&] {
        if (s == DatasetStream::Events) {
          const auto es = src->openEvents({});
          eventBatches([&](std::vector<Event>& b) { return es->next(b); }, "    ");
        } else if (s == DatasetStream::Imu) {
          imu(src->imu(), "    ");
        } else if (s == DatasetStream::Frames) {
          const auto f = src->frames();
          out_ << "    frames: " << f.size() << "\n";
          if (!f.empty()) series(stamps(f, [](const FrameRef& r) { return r.t_ns; }), "Hz", "    ");
        } else {
          poses(src->groundTruthPoses(), "    ");
        }
      });
    }
    const DatasetCalibration c = src->calibration();
    if (c.has_camera) camera(c.camera_imu.camera, "   ");
    else out_ << "   camera: none in the recording (gpeio run / track need --calib FILE)\n";
  }

  template <typename V, typename T>
  TimeSeriesSummary stamps(const V& v, T&& get) {
    TimeSeriesAccumulator acc;
    for (const auto& x : v) acc.add(get(x));
    return acc.summary();
  }

  void imu(const std::vector<ImuSample>& v, const std::string& in) {
    out_ << in << "IMU samples: " << v.size() << "\n";
    if (v.empty()) return;
    series(stamps(v, [](const ImuSample& s) { return s.t_ns; }), "Hz", in);
    Vec3 ma = Vec3::Zero(), mg = Vec3::Zero();
    for (const ImuSample& s : v) {
      ma += s.accel;
      mg += s.gyro;
    }
    ma /= static_cast<double>(v.size());
    mg /= static_cast<double>(v.size());
    out_ << in << "mean accel [" << ma.transpose() << "] m/s^2 (|.| " << ma.norm()
         << "), mean gyro [" << mg.transpose() << "] rad/s\n";
  }

  void poses(const std::vector<StampedPose>& v, const std::string& in) {
    out_ << in << "poses: " << v.size() << "\n";
    if (v.empty()) return;
    series(stamps(v, [](const StampedPose& s) { return s.t_ns; }), "Hz", in);
    double len = 0;
    for (std::size_t i = 1; i < v.size(); ++i)
      len += (v[i].T_w_b.translation() - v[i - 1].T_w_b.translation()).norm();
    out_ << in << "path length " << len << " m\n";
  }

  void states(const std::vector<NavState>& v, const std::string& in) {
    out_ << in << "states: " << v.size() << " (pose, velocity, biases)\n";
    if (v.empty()) return;
    series(stamps(v, [](const NavState& s) { return s.t_ns; }), "Hz", in);
  }

  void full(const std::vector<GroundTruthState>& v, const std::string& in) {
    out_ << in << "states: " << v.size() << " (pose, velocity, rates, biases)\n";
    if (v.empty()) return;
    series(stamps(v, [](const GroundTruthState& s) { return s.state.t_ns; }), "Hz", in);
  }

  void images(const std::string& path, const std::string& in) {
    const auto v = readEcdImages(path, true);
    out_ << in << "images: " << v.size() << " (all files present)\n";
    if (!v.empty()) series(stamps(v, [](const ImageStamp& s) { return s.t_ns; }), "Hz", in);
  }

  void tracks(const std::string& path, const std::string& in) {
    TrackReader r(path);
    FeatureObservation o;
    TimeSeriesAccumulator acc;
    std::set<std::int64_t> ids;
    std::uint64_t n = 0;
    while (r.next(o)) {
      acc.add(o.t_ns);
      ids.insert(o.feature_id);
      ++n;
    }
    out_ << in << "observations: " << n << ", features: " << ids.size() << "\n";
    if (n) series(acc.summary(), "obs/s", in);
  }

  void camera(const CameraModel& c, const std::string& in) {
    out_ << in << "camera ";
    if (c.width > 0) out_ << c.width << "x" << c.height;
    else out_ << "(size not in file)";
    out_ << " fx " << c.fx << " fy " << c.fy
         << " cx " << c.cx << " cy " << c.cy << ", distortion " << distortionName(c.distortion);
    if (c.distortion != Distortion::None) {
      out_ << " [";
      for (std::size_t i = 0; i < c.dist.size(); ++i) out_ << (i ? " " : "") << c.dist[i];
      out_ << "]";
    }
    out_ << "\n";
  }

  void camchain(const std::string& path, const std::string& in) {
    const int n = countKalibrCameras(path);
    out_ << in << "cameras: " << n << "\n";
    for (int i = 0; i < n; ++i) {
      const CameraImuCalib c = readKalibrCamchain(path, i, false);
      out_ << in << "cam" << i << ": ";
      camera(c.camera, "");
      out_ << in << "  T_b_c translation [" << c.T_b_c.translation().transpose()
           << "] m, time shift " << c.time_shift_s << " s\n";
    }
  }

  void imuNoise(const ImuNoise& n, const std::string& in) {
    out_ << in << "accel noise " << n.accel_noise_density << " m/s^2/sqrt(Hz), random walk "
         << n.accel_random_walk << "; gyro noise " << n.gyro_noise_density
         << " rad/s/sqrt(Hz), random walk " << n.gyro_random_walk << "; rate " << n.rate_hz << " Hz\n";
  }

  void sensor(const std::string& path, const std::string& in) {
    const EurocSensor s = readEurocSensorYaml(path);
    out_ << in << "sensor_type " << (s.sensor_type.empty() ? "?" : s.sensor_type) << ", rate "
         << s.rate_hz << " Hz, T_BS translation [" << s.T_b_s.translation().transpose() << "]\n";
    if (s.is_camera) camera(s.camera, in);
    if (s.has_imu_noise) imuNoise(s.imu_noise, in);
  }

  void ecdFolder(const std::string& dir) {
    const EcdFolder f = findEcdFolder(dir);
    int w = width_, h = height_;
    if (!f.camera_yaml.empty()) {
      out_ << " camera.yaml\n";
      guarded([&] {
        camchain(f.camera_yaml, "  ");
        const CameraImuCalib c = readKalibrCamchain(f.camera_yaml);
        if (w == 0 && h == 0) {
          w = c.camera.width;
          h = c.camera.height;
        }
      });
    }
    if (!f.calib.empty()) {
      out_ << " calib.txt\n";
      guarded([&] { camera(readEcdCalib(f.calib, w, h), "  "); });
    }
    out_ << " events.txt\n";
    guarded([&] { events(f.events, w, h, "  "); });
    if (!f.imu.empty()) {
      out_ << " imu.txt\n";
      guarded([&] { imu(readEcdImu(f.imu), "  "); });
    }
    if (!f.imu_yaml.empty()) {
      out_ << " imu.yaml\n";
      guarded([&] { imuNoise(readKalibrImu(f.imu_yaml), "  "); });
    }
    if (!f.groundtruth.empty()) {
      out_ << " groundtruth.txt\n";
      guarded([&] { poses(readEcdGroundTruth(f.groundtruth), "  "); });
    }
    if (!f.groundtruth_full.empty()) {
      out_ << " groundtruth_full.txt\n";
      guarded([&] { full(readGroundTruthFull(f.groundtruth_full), "  "); });
    }
    if (!f.images.empty()) {
      out_ << " images.txt\n";
      guarded([&] { images(f.images, "  "); });
    }
    if (!f.landmarks.empty()) {
      out_ << " landmarks.txt\n";
      guarded([&] { out_ << "  " << readLandmarks(f.landmarks).size() << " landmarks\n"; });
    }
    if (!f.tracks_ideal.empty()) {
      out_ << " tracks_ideal.txt\n";
      guarded([&] { tracks(f.tracks_ideal, "  "); });
    }
  }

  void eurocFolder(const std::string& dir) {
    const EurocFolder f = findEurocFolder(dir);
    if (!f.imu_csv.empty()) {
      out_ << " imu0/data.csv\n";
      guarded([&] { imu(readEurocImu(f.imu_csv), "  "); });
    }
    if (!f.imu_yaml.empty()) {
      out_ << " imu0/sensor.yaml\n";
      guarded([&] { sensor(f.imu_yaml, "  "); });
    }
    if (!f.gt_csv.empty()) {
      out_ << " state_groundtruth_estimate0/data.csv\n";
      guarded([&] { states(readEurocGroundTruth(f.gt_csv), "  "); });
    }
    for (const std::string& c : f.camera_dirs) {
      const fs::path y = fs::path(c) / "sensor.yaml";
      out_ << " " << fs::path(c).filename().string() << "/\n";
      if (fs::is_regular_file(y)) guarded([&] { sensor(y.string(), "  "); });
    }
  }

  std::ostream& out_;
  int width_, height_;
  DatasetOpenOptions open_;
  int refused_ = 0;
};

}  // namespace

void registerInspect(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "inspect",
      "Summarise a dataset folder (ECD, EuRoC) or file (events, IMU, trajectories, tracks, "
      "Kalibr yaml, AEDAT4 recording, ROS1 bag, MVSEC HDF5): counts, time span, rates, "
      "resolution, polarity, gaps, what a run would read, and refused input");
  auto paths = std::make_shared<std::vector<std::string>>();
  auto width = std::make_shared<int>(0);
  auto height = std::make_shared<int>(0);
  cmd->add_option("path", *paths, "Folder(s) or file(s) to inspect")->required();
  cmd->add_option("--width", *width, "Sensor width for bounds checks of events (default: from camera.yaml)")
      ->check(finiteIn(1, 65536));
  cmd->add_option("--height", *height, "Sensor height for bounds checks of events")
      ->check(finiteIn(1, 65536));
  auto topics = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--topic", *topics,
                  "STREAM=TOPIC: the bag topic or AEDAT4 stream (id or name) a stream is read from, "
                  "when the recording has several (STREAM: events, imu, frames, camera_info, "
                  "groundtruth; repeatable)");
  cmd->callback([=] {
    DatasetOpenOptions open;
    try {
      for (const std::string& t : *topics) addTopicChoice(open, t);
    } catch (const std::exception& e) {
      std::cerr << "gpeio inspect: --topic: " << e.what() << "\n";
      result->exit_code = 2;
      return;
    }
    int refused = 0;
    for (const std::string& p : *paths) {
      if (!fs::exists(p)) {
        std::cerr << "gpeio inspect: " << p << ": does not exist\n";
        result->exit_code = 2;
        return;
      }
      Inspector ins(std::cout, *width, *height, open);
      try {
        ins.run(p);
      } catch (const std::exception& e) {
        std::cout << "  REFUSED: " << e.what() << "\n";
        ++refused;
      }
      refused += ins.refused();
    }
    if (refused) std::cout << "refused " << refused << " input(s)\n";
    result->exit_code = refused ? 1 : 0;
  });
}

}  // namespace gpeio::tools

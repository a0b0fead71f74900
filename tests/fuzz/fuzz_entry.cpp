#include "fuzz_entry.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "fuzz_scratch.h"
#include "gpeio/core/io/aedat4.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/euroc.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/core/io/rosbag.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/core/io/tum.h"

namespace gpeio::fuzz {

namespace {

using namespace gpeio::io;

void require(bool ok, const char* what) {
  if (!ok) throw std::logic_error(std::string("fuzz invariant broken: ") + what);
}

template <typename V, typename F>
void requireIncreasing(const V& v, F&& t, bool strict) {
  for (std::size_t i = 1; i < v.size(); ++i)
    require(strict ? t(v[i]) > t(v[i - 1]) : t(v[i]) >= t(v[i - 1]), "time order");
}

template <typename V>
void requireUnitQuats(const V& v) {
  for (const auto& p : v) require(std::abs(p.T_w_b.quat().norm() - 1.0) < 1e-12, "unit quaternion");
}

CameraModel fuzzCamera() {
  CameraModel c;
  c.width = 240;
  c.height = 180;
  c.fx = 199.092366542;
  c.fy = 198.82882047;
  c.cx = 132.192071378;
  c.cy = 110.712660011;
  c.distortion = Distortion::RadTan;
  c.dist = {-0.368436311798, 0.150947243557, -0.000296130534385, -0.000759431726241, 0};
  return c;
}

/// One scratch file per process and extension (fuzz_scratch.h), removed at exit.
class ScratchFile {
 public:
  explicit ScratchFile(const char* ext) : scratch_(std::string("io") + ext), path_(scratch_.path().string()) {}
  const std::string& write(const std::string& bytes) const {
    std::remove(path_.c_str());  // a new file: truncating one in place is slow on some file systems
    std::ofstream f(path_, std::ios::binary | std::ios::trunc);
    f << bytes;
    if (!f) throw std::logic_error("fuzz scratch file: cannot write " + path_);
    return path_;
  }

 private:
  ScratchPath scratch_;
  std::string path_;
};

void requireEvents(const std::vector<Event>& v, Timestamp* last, int width, int height) {
  for (const Event& e : v) {
    require(e.t_ns >= *last, "events sorted");
    require(e.polarity == 1 || e.polarity == -1, "polarity");
    require((width <= 0 || e.x < width) && (height <= 0 || e.y < height), "inside sensor");
    *last = e.t_ns;
  }
}

void requireImu(const std::vector<ImuSample>& v, Timestamp* last) {
  for (const ImuSample& m : v) {
    require(m.t_ns > *last, "imu strictly increasing");
    require(m.accel.allFinite() && m.gyro.allFinite(), "finite imu");
    *last = m.t_ns;
  }
}

void requireFrame(const RecordedFrame& f, Timestamp* last) {
  require(f.t_ns > *last, "frames strictly increasing");
  require(f.width > 0 && f.height > 0 && f.channels > 0, "frame size");
  require(f.pixels.size() == static_cast<std::size_t>(f.width) * f.height * f.channels, "frame pixels");
  *last = f.t_ns;
}

/// Every IMU sample and frame of the recording at path, one reader (of type R) each.
template <class R>
void readImuAndFrames(const std::string& path) {
  {
    R r(path);
    std::vector<ImuSample> b;
    Timestamp last = INT64_MIN;
    while (r.nextImu(b, 3)) requireImu(b, &last);
  }
  R r(path);
  RecordedFrame f;
  Timestamp last = INT64_MIN;
  while (r.nextFrame(f)) requireFrame(f, &last);
}

/// Every stream of an AEDAT4 file: packet counts, events, IMU and frames (one reader each).
void readAedat4(const std::string& path) {
  Aedat4Reader(path).countPackets();
  {
    Aedat4Reader r(path);
    std::vector<Event> b;
    Timestamp last = INT64_MIN;
    while (r.nextEvents(b, 7)) {
      require(!b.empty() && b.size() <= 7, "batch size");
      requireEvents(b, &last, r.stream()->width, r.stream()->height);
    }
  }
  readImuAndFrames<Aedat4Reader>(path);
}

/// Every topic type of a ROS1 bag the reader decodes (one reader each).
void readRosbag(const std::string& path) {
  {
    RosbagReader r(path);
    for (const RosbagTopic& t : r.topics()) require(t.first_ns <= t.last_ns, "topic time span");
    std::vector<Event> b;
    Timestamp last = INT64_MIN;
    while (r.nextEvents(b, 7)) requireEvents(b, &last, 0, 0);
  }
  readImuAndFrames<RosbagReader>(path);
  {
    RosbagReader r(path);
    RosCameraInfo c;
    while (r.nextCameraInfo(c)) require(c.width <= 65535 && c.height <= 65535, "camera size");
  }
  RosbagReader r(path);
  std::vector<StampedPose> b;
  Timestamp last = INT64_MIN;
  while (r.nextPoses(b, 3)) {
    requireUnitQuats(b);
    requireIncreasing(b, [](const StampedPose& x) { return x.t_ns; }, true);
    require(b.front().t_ns > last, "poses strictly increasing");
    last = b.back().t_ns;
  }
}

void run(Target t, const std::string& s) {
  auto mem = [&] { return LineReader::fromMemory(s, "fuzz.txt"); };
  switch (t) {
    case Target::Seconds: {
      Timestamp ns = 0;
      if (parseSecondsToNs(s, &ns)) {
        Timestamp back = 0;
        require(parseSecondsToNs(formatNsAsSeconds(ns), &back) && back == ns, "seconds round trip");
      } else {
        throw std::runtime_error("rejected");
      }
      return;
    }
    case Target::Events: {
      for (bool skip : {false, true}) {
        EventReaderConfig cfg;
        cfg.width = 240;
        cfg.height = 180;
        cfg.batch_size = 5;
        cfg.skip_truncated_last_line = skip;
        EventReader r(mem(), cfg);
        std::vector<Event> b;
        Timestamp last = INT64_MIN;
        while (r.next(b)) {
          require(!b.empty() && b.size() <= 5, "batch size");
          for (const Event& e : b) {
            require(e.t_ns >= last, "events sorted");
            require(e.polarity == 1 || e.polarity == -1, "polarity");
            require(e.x < 240 && e.y < 180, "inside sensor");
            last = e.t_ns;
          }
        }
      }
      return;
    }
    case Target::EcdImu: {
      LineReader lr = mem();
      const auto v = readEcdImu(lr);
      requireIncreasing(v, [](const ImuSample& x) { return x.t_ns; }, true);
      for (const auto& x : v) require(x.accel.allFinite() && x.gyro.allFinite(), "finite imu");
      return;
    }
    case Target::EcdGroundTruth: {
      LineReader lr = mem();
      const auto v = readEcdGroundTruth(lr);
      requireIncreasing(v, [](const StampedPose& x) { return x.t_ns; }, true);
      requireUnitQuats(v);
      return;
    }
    case Target::EcdImages: {
      LineReader lr = mem();
      const auto v = readEcdImages(lr, ".", false);
      requireIncreasing(v, [](const ImageStamp& x) { return x.t_ns; }, true);
      return;
    }
    case Target::EcdCalib: {
      LineReader lr = mem();
      const CameraModel c = readEcdCalib(lr, 240, 180);
      require(c.fx > 0 && c.fy > 0, "positive focal length");
      return;
    }
    case Target::GroundTruthFull: {
      LineReader lr = mem();
      const auto v = readGroundTruthFull(lr);
      requireIncreasing(v, [](const GroundTruthState& x) { return x.state.t_ns; }, true);
      return;
    }
    case Target::Landmarks: {
      LineReader lr = mem();
      for (const Landmark& l : readLandmarks(lr)) require(l.id >= 0 && l.p_w.allFinite(), "landmark");
      return;
    }
    case Target::EurocImu: {
      LineReader lr = mem();
      requireIncreasing(readEurocImu(lr), [](const ImuSample& x) { return x.t_ns; }, true);
      return;
    }
    case Target::EurocGroundTruth: {
      LineReader lr = mem();
      const auto v = readEurocGroundTruth(lr);
      requireIncreasing(v, [](const NavState& x) { return x.t_ns; }, true);
      requireUnitQuats(v);
      return;
    }
    case Target::Tum: {
      LineReader lr = mem();
      requireUnitQuats(readTum(lr));
      return;
    }
    case Target::CsvTrajectory: {
      LineReader lr = mem();
      requireUnitQuats(readCsvTrajectory(lr));
      return;
    }
    case Target::Tracks: {
      const CameraModel cam = fuzzCamera();
      TrackReader r(mem(), &cam);
      FeatureObservation o;
      Timestamp last = INT64_MIN;
      while (r.next(o)) {
        require(o.t_ns >= last && o.feature_id >= 0 && o.pixel.allFinite(), "track observation");
        last = o.t_ns;
      }
      return;
    }
    case Target::KalibrCamchain: {
      const CameraImuCalib c = parseKalibrCamchain(s, "fuzz.yaml", 0, false);
      require(c.camera.fx > 0 && c.camera.width > 0, "valid camera");
      return;
    }
    case Target::KalibrImu: {
      const ImuNoise n = parseKalibrImu(s, "fuzz.yaml");
      require(n.rate_hz > 0, "positive rate");
      return;
    }
    case Target::EurocSensor:
      parseEurocSensorYaml(s, "fuzz.yaml");
      return;
    case Target::Aedat4: {
      static const ScratchFile file(".aedat4");
      readAedat4(file.write(s));
      return;
    }
    case Target::Rosbag: {
      static const ScratchFile file(".bag");
      readRosbag(file.write(s));
      return;
    }
  }
}

}  // namespace

std::vector<Target> allTargets() {
  std::vector<Target> v;
  for (int i = 0; i <= static_cast<int>(Target::Rosbag); ++i) v.push_back(static_cast<Target>(i));
  return v;
}

const char* targetName(Target t) {
  static const char* names[] = {"seconds", "events", "ecd_imu", "ecd_groundtruth", "ecd_images",
                                "ecd_calib", "groundtruth_full", "landmarks", "euroc_imu",
                                "euroc_groundtruth", "tum", "csv_trajectory", "tracks",
                                "kalibr_camchain", "kalibr_imu", "euroc_sensor", "aedat4",
                                "rosbag"};
  return names[static_cast<int>(t)];
}

int runTarget(Target t, const std::uint8_t* data, std::size_t size, std::string* why) {
  const std::string s(reinterpret_cast<const char*>(data), size);
  return acceptOrReject([&] { run(t, s); }, why);
}

}  // namespace gpeio::fuzz

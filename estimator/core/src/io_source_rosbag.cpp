// The ROS1 bag as a DatasetSource (rosbag.h, one RosbagReader per topic): events
// (dvs_msgs/EventArray, or event_camera_msgs/EventPacket where the reader decodes it), IMU
// (sensor_msgs/Imu), frames (sensor_msgs/Image), the camera from the first
// sensor_msgs/CameraInfo, ground-truth poses from geometry_msgs/PoseStamped (preferred) or
// nav_msgs/Odometry. Topics are chosen by type, or by DatasetOpenOptions::topics when a type
// has several.
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/rosbag.h"
#include "io_source_recording.h"

namespace gpeio::io {

namespace {

using detail::StreamChoice;

class RosbagRecordReader final : public detail::RecordReaderOf<RosbagReader> {
 public:
  using RecordReaderOf::RecordReaderOf;
  bool nextPoses(std::vector<StampedPose>& b, std::size_t max) override { return r_.nextPoses(b, max); }
};

/// The camera of a CameraInfo; nullopt when its K is zero (an uncalibrated camera).
std::optional<CameraModel> cameraOf(const RosCameraInfo& info, const std::string& where) {
  CameraModel cam;
  cam.width = info.width;
  cam.height = info.height;
  cam.fx = info.K[0];
  cam.fy = info.K[4];
  cam.cx = info.K[2];
  cam.cy = info.K[5];
  if (cam.fx == 0 && cam.fy == 0) return std::nullopt;
  if (!(cam.fx > 0 && cam.fy > 0) || !std::isfinite(cam.cx) || !std::isfinite(cam.cy))
    throw std::runtime_error(where + ": CameraInfo K has fx " + std::to_string(cam.fx) + ", fy " +
                             std::to_string(cam.fy) + " (must be positive and finite)");
  bool zero = true;
  for (double d : info.D) zero = zero && d == 0;
  const std::string& m = info.distortion_model;
  if (info.D.empty() || zero) {
    cam.distortion = Distortion::None;
  } else if (m == "plumb_bob" && (info.D.size() == 4 || info.D.size() == 5)) {
    cam.distortion = Distortion::RadTan;
    for (std::size_t i = 0; i < info.D.size(); ++i) cam.dist[i] = info.D[i];
  } else if (m == "equidistant" && info.D.size() == 4) {
    cam.distortion = Distortion::Equidistant;
    for (std::size_t i = 0; i < 4; ++i) cam.dist[i] = info.D[i];
  } else {
    throw std::runtime_error(where + ": CameraInfo distortion model '" + m + "' with " +
                             std::to_string(info.D.size()) +
                             " coefficients is not supported (allowed: plumb_bob with 4 or 5, "
                             "equidistant with 4, or all zero)");
  }
  for (double d : cam.dist)
    if (!std::isfinite(d)) throw std::runtime_error(where + ": CameraInfo D is not finite");
  return cam;
}

class RosbagSource final : public detail::RecordingSource {
 public:
  RosbagSource(const std::string& path, const DatasetOpenOptions& o) : RecordingSource(path) {
    const RosbagReader header(path);
    std::vector<std::string> all;
    for (const RosbagTopic& t : header.topics()) all.push_back(t.topic);
    auto choose = [&](const char* key, std::initializer_list<const char*> types) {
      std::vector<std::string> cands;
      for (const char* type : types) {  // in order of preference: the first type present wins
        for (const RosbagTopic& t : header.topics())
          if (t.datatype == type) cands.push_back(t.topic);
        if (!cands.empty()) break;
      }
      return detail::chooseStream(path, o, key, cands, all);
    };
    events_ = choose("events", {"dvs_msgs/EventArray", "event_camera_msgs/EventPacket"});
    imu_ = choose("imu", {"sensor_msgs/Imu"});
    frames_ = choose("frames", {"sensor_msgs/Image"});
    camera_info_ = choose("camera_info", {"sensor_msgs/CameraInfo"});
    poses_ = choose("groundtruth", {"geometry_msgs/PoseStamped", "nav_msgs/Odometry"});
  }

  std::string format() const override { return formatName(FileFormat::Rosbag); }
  bool has(DatasetStream s) const override {
    const StreamChoice* c = choice(s);
    return c && c->present();
  }
  std::string where(DatasetStream s) const override {
    const StreamChoice* c = choice(s);
    if (!c || c->name.empty()) return path() + " (no " + datasetStreamName(s) + " topic)";
    return path() + " topic " + c->name;
  }

  /// Read once (the first CameraInfo message), then kept.
  DatasetCalibration calibration() const override {
    std::lock_guard<std::mutex> lock(calib_mutex_);
    if (calib_) return *calib_;
    DatasetCalibration c;
    if (camera_info_.present()) {
      RosbagReader r(path(), config(camera_info_));
      RosCameraInfo info;
      if (r.nextCameraInfo(info))
        if (const auto cam = cameraOf(info, path() + " topic " + camera_info_.name)) {
          c.camera_imu.camera = *cam;
          c.has_camera = true;
        }
    }
    calib_ = c;
    return c;
  }

 protected:
  std::unique_ptr<detail::RecordReader> openReader(DatasetStream s) const override {
    const StreamChoice* c = choice(s);
    if (!c || !c->present()) throw std::runtime_error(where(s) + ": not in the recording");
    return std::make_unique<RosbagRecordReader>(path(), config(*c));
  }

 private:
  static RosbagReaderConfig config(const StreamChoice& c) {
    if (!c.ambiguous.empty()) throw std::runtime_error(c.ambiguous);
    RosbagReaderConfig cfg;
    cfg.topic = c.name;
    cfg.layout_checked = true;  // by the constructor's reader: one whole-file check per source
    return cfg;
  }
  const StreamChoice* choice(DatasetStream s) const {
    switch (s) {
      case DatasetStream::Events: return &events_;
      case DatasetStream::Imu: return &imu_;
      case DatasetStream::Frames: return &frames_;
      case DatasetStream::GroundTruth: return &poses_;
      default: return nullptr;
    }
  }
  StreamChoice events_, imu_, frames_, camera_info_, poses_;
  mutable std::mutex calib_mutex_;
  mutable std::optional<DatasetCalibration> calib_;
};

}  // namespace

std::unique_ptr<DatasetSource> openRosbagDataset(const std::string& path, const DatasetOpenOptions& o) {
  return std::make_unique<RosbagSource>(path, o);
}

}  // namespace gpeio::io

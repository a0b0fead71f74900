// ROS1 bag reader (format 2.0, through Debian's librosbag-storage), namespace gpeio::io.
// See READERS.md. The messages are decoded here from their serialized bytes (no ROS message
// headers needed): dvs_msgs/EventArray, event_camera_msgs/EventPacket (mono, evt3),
// sensor_msgs/Imu, sensor_msgs/Image (mono8, rgb8, bgr8), sensor_msgs/CameraInfo,
// geometry_msgs/PoseStamped, nav_msgs/Odometry.
//
// Like Aedat4Reader, one reader streams one kind of record from one topic, in the bag's time
// order (rosbag::View by time: one chunk in memory). A topic is found by its message type
// (datatype and md5sum of the connection) when exactly one topic has it; otherwise name it in
// the config. Stamps are the messages' own (each event's ts, the header stamp otherwise).
// Before the library touches the file, every record's header and data length is checked
// against the file size and the caps below, so a cut or corrupt bag fails with its offset.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gpeio/core/io/recording.h"
#include "gpeio/core/types.h"

namespace gpeio::io {

struct RosbagReaderConfig {
  std::string topic;  ///< topic to read; empty = the only topic of the requested type
  std::size_t max_record_header_bytes = 16u << 20;  ///< larger bag record headers are rejected
  std::size_t max_chunk_bytes = 512u << 20;  ///< larger chunks (stored or uncompressed) are rejected
  std::size_t max_message_bytes = 256u << 20;  ///< larger messages are rejected
};

/// One topic of the bag (a connection), with its message count and record-time span.
struct RosbagTopic {
  std::string topic, datatype, md5sum;
  std::uint64_t messages = 0;
  Timestamp first_ns = 0, last_ns = 0;  ///< bag record (receipt) times
};

/// sensor_msgs/CameraInfo without the header's frame id; distortion as stored.
struct RosCameraInfo {
  Timestamp t_ns = 0;
  int width = 0, height = 0;
  std::string distortion_model;  ///< "plumb_bob", "equidistant", ...
  std::vector<double> D;
  std::array<double, 9> K{};   ///< row-major intrinsics
  std::array<double, 9> R{};
  std::array<double, 12> P{};
};

class RosbagReader {
 public:
  /// Checks the record layout and opens the bag; throws RecordError on a missing or bad file.
  explicit RosbagReader(const std::string& path, const RosbagReaderConfig& cfg = {});
  ~RosbagReader();
  RosbagReader(const RosbagReader&) = delete;
  RosbagReader& operator=(const RosbagReader&) = delete;

  const std::vector<RosbagTopic>& topics() const { return topics_; }
  const std::string& path() const { return path_; }

  /// Clears `batch`, fills it with up to max events (dvs_msgs/EventArray or
  /// event_camera_msgs/EventPacket); false at the end.
  bool nextEvents(std::vector<Event>& batch, std::size_t max);
  /// Clears `batch`, fills it with up to max sensor_msgs/Imu samples; false at the end.
  bool nextImu(std::vector<ImuSample>& batch, std::size_t max);
  /// Next sensor_msgs/Image; false at the end.
  bool nextFrame(RecordedFrame& frame);
  bool nextCameraInfo(RosCameraInfo& info);
  /// Clears `batch`, fills it with up to max poses of a geometry_msgs/PoseStamped topic, or
  /// else a nav_msgs/Odometry topic (its pose; the twist is not read); false at the end.
  bool nextPoses(std::vector<StampedPose>& batch, std::size_t max);
  /// The topic this reader delivers (valid after the first next*() call), else nullptr.
  const RosbagTopic* topic() const { return selected_; }

 private:
  struct Impl;
  enum class Kind { None, Events, Imu, Frames, CameraInfo, Poses };
  void select(Kind kind);
  /// Serialized bytes of the next message of the selected topic into msg_; false at the end.
  bool nextMessage();

  std::string path_;
  RosbagReaderConfig cfg_;
  std::unique_ptr<Impl> impl_;
  std::vector<RosbagTopic> topics_;
  Kind kind_ = Kind::None;
  const RosbagTopic* selected_ = nullptr;
  std::vector<std::uint8_t> msg_;
  std::uint64_t msg_index_ = 0;  ///< 1-based index of msg_ on its topic
  std::vector<Event> events_;
  std::size_t cursor_ = 0;
  Timestamp last_t_ = INT64_MIN;
};

}  // namespace gpeio::io

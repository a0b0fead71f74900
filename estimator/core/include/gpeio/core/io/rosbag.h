// ROS1 bag reader (format 2.0, through Debian's librosbag-storage), namespace gpeio::io.
// See estimator/core/README.md (section 3). The messages are decoded here from their serialized bytes (no ROS message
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

#include "gpeio/core/camera.h"
#include "gpeio/core/io/recording.h"
#include "gpeio/core/types.h"

namespace gpeio::io {

struct RosbagReaderConfig {
  std::string topic;  ///< topic to read; empty = the only topic of the requested type
  std::size_t max_record_header_bytes = 16u << 20;  ///< larger bag record headers are rejected
  std::size_t max_chunk_bytes = 512u << 20;  ///< larger chunks (stored or uncompressed) are rejected
  std::size_t max_message_bytes = 256u << 20;  ///< larger messages are rejected
  /// Another reader of this process already checked this file's record layout (its
  /// constructor returned): skip the whole-file check. For a second reader of the same
  /// unchanged file (one per stream of a DatasetSource), which would otherwise read and
  /// decompress the whole bag once more before reading it.
  bool layout_checked = false;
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

/// How RosbagWriter stores its chunks.
enum class RosbagCompression { None, Lz4 };

/// Writes a ROS1 bag (format 2.0, uncompressed or LZ4 chunks) of the types RosbagReader decodes, with
/// the ROS message definitions in the connection headers so that ROS's own tools read it too.
/// Written to PATH.partial and renamed to PATH by close(); a writer destroyed before close()
/// removes the partial file. Stamps are int64 ns >= 0 (ROS time is unsigned); a message's
/// record time is its stamp (at least 1 ns, the bag's smallest time).
class RosbagWriter {
 public:
  /// Throws std::runtime_error naming `path` when it exists and !overwrite, or cannot be opened.
  explicit RosbagWriter(const std::string& path, bool overwrite = false,
                        RosbagCompression compression = RosbagCompression::None);
  ~RosbagWriter();
  RosbagWriter(const RosbagWriter&) = delete;
  RosbagWriter& operator=(const RosbagWriter&) = delete;

  /// dvs_msgs/EventArray stamped `stamp`, each event with its own ts.
  void writeEvents(const std::string& topic, Timestamp stamp, int width, int height,
                   const std::vector<Event>& events);
  /// sensor_msgs/Imu without orientation (orientation_covariance[0] = -1, REP 145).
  void writeImu(const std::string& topic, const ImuSample& s);
  /// sensor_msgs/Image, mono8, rows of `width` bytes.
  void writeImage(const std::string& topic, Timestamp stamp, int width, int height,
                  const std::vector<std::uint8_t>& mono8);
  /// sensor_msgs/CameraInfo of a pinhole camera: plumb_bob (radtan: k1 k2 p1 p2 k3),
  /// equidistant (k1..k4) or no distortion; R identity, P = [K | 0].
  void writeCameraInfo(const std::string& topic, Timestamp stamp, const CameraModel& cam);
  /// geometry_msgs/PoseStamped of T_w_b (frame "world").
  void writePose(const std::string& topic, const StampedPose& p);
  /// Finishes the bag and renames it to the path; throws naming the file on a failed write.
  void close();

 private:
  struct Impl;
  std::string path_, partial_;
  bool overwrite_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gpeio::io

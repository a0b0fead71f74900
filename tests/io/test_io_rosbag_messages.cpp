// ROS1 bag reader on bags written here with librosbag: the message types the fixture lacks
// (CameraInfo, PoseStamped, Odometry, rgb8 images with row padding), topic choice among
// several candidates, foreign definitions (md5sum) and malformed message bodies.
#include <gtest/gtest.h>
#include <rosbag/bag.h>

#include <cstring>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/rosbag.h"
#include "test_support.h"

namespace gpeio::test {

/// A message given as its datatype, md5sum and serialized bytes.
struct RawMessage {
  std::string datatype, md5;
  std::vector<std::uint8_t> bytes;
};

}  // namespace gpeio::test

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<gpeio::test::RawMessage> {
  static const char* value(const gpeio::test::RawMessage& m) { return m.md5.c_str(); }
  static const char* value() { return "*"; }
};
template <>
struct DataType<gpeio::test::RawMessage> {
  static const char* value(const gpeio::test::RawMessage& m) { return m.datatype.c_str(); }
  static const char* value() { return "*"; }
};
template <>
struct Definition<gpeio::test::RawMessage> {
  static const char* value(const gpeio::test::RawMessage&) { return ""; }
  static const char* value() { return ""; }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<gpeio::test::RawMessage> {
  template <typename Stream>
  static void write(Stream& s, const gpeio::test::RawMessage& m) {
    std::memcpy(s.advance(static_cast<std::uint32_t>(m.bytes.size())), m.bytes.data(), m.bytes.size());
  }
  template <typename Stream>
  static void read(Stream&, gpeio::test::RawMessage&) {}
  static std::uint32_t serializedLength(const gpeio::test::RawMessage& m) {
    return static_cast<std::uint32_t>(m.bytes.size());
  }
};
}  // namespace serialization
}  // namespace ros

namespace gpeio::io {
namespace {

using test::RawMessage;

// ROS1 serialization: little-endian scalars, uint32-prefixed strings and variable arrays.
class Ser {
 public:
  template <class T>
  Ser& put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b_.insert(b_.end(), p, p + sizeof(T));
    return *this;
  }
  Ser& str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    b_.insert(b_.end(), s.begin(), s.end());
    return *this;
  }
  Ser& header(std::uint32_t sec, std::uint32_t nsec) { return put<std::uint32_t>(0).put(sec).put(nsec).str("frame"); }
  Ser& doubles(std::initializer_list<double> v) {
    for (double d : v) put(d);
    return *this;
  }
  RawMessage as(const char* datatype, const char* md5) const { return {datatype, md5, b_}; }

 private:
  std::vector<std::uint8_t> b_;
};

constexpr const char* kEventsMd5 = "5e8beee5a6c107e504c2e78903c224b8";
constexpr const char* kPoseMd5 = "d3812c3cbc69362b77dc0b19b345f8f5";
constexpr const char* kOdomMd5 = "cd5e73d190d741a2f92e81eda573aca7";
constexpr const char* kInfoMd5 = "c9a58c1b0b154e0e6da7578cb991d214";
constexpr const char* kImageMd5 = "060021388200f6f0f447d0fcd9c64743";

RawMessage eventArray(std::uint32_t sec, std::uint16_t x) {
  Ser s;
  s.header(sec, 0).put<std::uint32_t>(260).put<std::uint32_t>(346).put<std::uint32_t>(2);
  s.put<std::uint16_t>(x).put<std::uint16_t>(7).put<std::uint32_t>(sec).put<std::uint32_t>(10).put<std::uint8_t>(1);
  s.put<std::uint16_t>(x).put<std::uint16_t>(8).put<std::uint32_t>(sec).put<std::uint32_t>(20).put<std::uint8_t>(0);
  return s.as("dvs_msgs/EventArray", kEventsMd5);
}

RawMessage pose(std::uint32_t sec, double px, bool odometry) {
  Ser s;
  s.header(sec, 5);
  if (odometry) s.str("base");
  s.doubles({px, 2, 3, 0, 0, 0, 1});
  if (odometry) {
    for (int i = 0; i < 36 + 6 + 36; ++i) s.put(0.0);  // pose covariance, twist, its covariance
    return s.as("nav_msgs/Odometry", kOdomMd5);
  }
  return s.as("geometry_msgs/PoseStamped", kPoseMd5);
}

std::string writeBag(const std::string& dir) {
  const std::string path = dir + "/synthetic.bag";
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (std::uint32_t k = 1; k <= 3; ++k) {
    const ros::Time t(100 + k, 0);
    bag.write("/left/events", t, eventArray(100 + k, 10));
    bag.write("/right/events", t, eventArray(100 + k, 20));
    bag.write("/vicon/pose", t, pose(100 + k, k, false));
    bag.write("/odom", t, pose(100 + k, 10.0 * k, true));
  }
  Ser info;
  info.header(101, 0).put<std::uint32_t>(260).put<std::uint32_t>(346).str("plumb_bob");
  info.put<std::uint32_t>(5).doubles({-0.1, 0.01, 0, 0, 0});
  info.doubles({300, 0, 173, 0, 301, 130, 0, 0, 1}).doubles({1, 0, 0, 0, 1, 0, 0, 0, 1});
  info.doubles({300, 0, 173, 0, 0, 301, 130, 0, 0, 0, 1, 0});
  info.put<std::uint32_t>(0).put<std::uint32_t>(0).put<std::uint32_t>(0).put<std::uint32_t>(0).put<std::uint32_t>(0).put<std::uint32_t>(0).put<std::uint8_t>(0);
  bag.write("/cam/info", ros::Time(101, 0), info.as("sensor_msgs/CameraInfo", kInfoMd5));
  // A 2x2 rgb8 image with rows padded to 8 bytes.
  Ser img;
  img.header(101, 0).put<std::uint32_t>(2).put<std::uint32_t>(2).str("rgb8").put<std::uint8_t>(0).put<std::uint32_t>(8);
  img.put<std::uint32_t>(16);
  for (int i = 0; i < 16; ++i) img.put<std::uint8_t>(static_cast<std::uint8_t>(i));
  bag.write("/cam/image", ros::Time(101, 0), img.as("sensor_msgs/Image", kImageMd5));
  // An Imu of another definition, and an EventArray claiming more events than it holds.
  bag.write("/old/imu", ros::Time(101, 0), Ser().header(101, 0).as("sensor_msgs/Imu", "0123456789abcdef0123456789abcdef"));
  Ser liar;
  liar.header(101, 0).put<std::uint32_t>(260).put<std::uint32_t>(346).put<std::uint32_t>(1000000000);
  bag.write("/broken/events", ros::Time(101, 0), liar.as("dvs_msgs/EventArray", kEventsMd5));
  bag.close();
  return path;
}

class IoRosbagMessages : public ::testing::Test {
 protected:
  // Per test: the temporary folder is named after the test, so parallel test processes
  // never share it.
  void SetUp() override { path_ = writeBag(test::makeTempDir("rosbag_messages")); }
  RosbagReader reader(const std::string& topic) const {
    RosbagReaderConfig cfg;
    cfg.topic = topic;
    return RosbagReader(path_, cfg);
  }
  std::string path_;
};

TEST_F(IoRosbagMessages, SeveralEventTopicsNeedAChoiceThatIsThenHonoured) {
  RosbagReader any(path_);
  std::vector<Event> b;
  try {
    any.nextEvents(b, 100);
    ADD_FAILURE() << "several candidates were not refused";
  } catch (const RecordError& e) {
    EXPECT_NE(e.message().find("/left/events"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("/right/events"), std::string::npos) << e.what();
  }
  RosbagReaderConfig cfg;
  cfg.topic = "/right/events";
  RosbagReader right(path_, cfg);
  std::vector<Event> all;
  while (right.nextEvents(b, 4)) all.insert(all.end(), b.begin(), b.end());
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(all[0].x, 20);
  EXPECT_EQ(all[0].t_ns, 101 * kSToNs + 10);
  EXPECT_EQ(all[1].polarity, -1);
  EXPECT_EQ(all[5].t_ns, 103 * kSToNs + 20);
}

TEST_F(IoRosbagMessages, PosesComeFromPoseStampedFirstOrANamedOdometryTopic) {
  RosbagReader any(path_);
  std::vector<StampedPose> p;
  ASSERT_TRUE(any.nextPoses(p, 10));
  EXPECT_EQ(any.topic()->topic, "/vicon/pose");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[1].t_ns, 102 * kSToNs + 5);
  EXPECT_DOUBLE_EQ(p[1].T_w_b.translation().x(), 2.0);
  EXPECT_DOUBLE_EQ(p[1].T_w_b.translation().z(), 3.0);
  RosbagReaderConfig cfg;
  cfg.topic = "/odom";
  RosbagReader odom(path_, cfg);
  ASSERT_TRUE(odom.nextPoses(p, 10));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[2].T_w_b.translation().x(), 30.0);
}

TEST_F(IoRosbagMessages, CameraInfoGivesSizeModelAndIntrinsics) {
  RosbagReader r(path_);
  RosCameraInfo ci;
  ASSERT_TRUE(r.nextCameraInfo(ci));
  EXPECT_EQ(ci.width, 346);
  EXPECT_EQ(ci.height, 260);
  EXPECT_EQ(ci.distortion_model, "plumb_bob");
  ASSERT_EQ(ci.D.size(), 5u);
  EXPECT_DOUBLE_EQ(ci.D[0], -0.1);
  EXPECT_DOUBLE_EQ(ci.K[0], 300);
  EXPECT_DOUBLE_EQ(ci.K[5], 130);
  EXPECT_DOUBLE_EQ(ci.P[5], 301);
  EXPECT_FALSE(r.nextCameraInfo(ci));
}

TEST_F(IoRosbagMessages, ImageRowPaddingIsDropped) {
  RosbagReader r(path_);
  RecordedFrame f;
  ASSERT_TRUE(r.nextFrame(f));
  EXPECT_EQ(f.encoding, "rgb8");
  EXPECT_EQ(f.channels, 3);
  const std::vector<std::uint8_t> want = {0, 1, 2, 3, 4, 5, 8, 9, 10, 11, 12, 13};
  EXPECT_EQ(f.pixels, want);
}

TEST_F(IoRosbagMessages, AForeignDefinitionOrALyingLengthIsAnErrorNamingTheTopic) {
  std::vector<ImuSample> imu;
  try {
    reader("/old/imu").nextImu(imu, 10);
    ADD_FAILURE() << "a foreign Imu definition was read";
  } catch (const RecordError& e) {
    EXPECT_NE(e.message().find("md5sum 0123456789abcdef"), std::string::npos) << e.what();
  }
  std::vector<Event> ev;
  try {
    reader("/broken/events").nextEvents(ev, 10);
    ADD_FAILURE() << "an EventArray claiming 1e9 events was read";
  } catch (const RecordError& e) {
    EXPECT_NE(e.record().find("message 1 on /broken/events"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("declares 1000000000 elements"), std::string::npos) << e.what();
  }
}

// The bag as a DatasetSource (dataset_source.h): camera from CameraInfo, ground truth from
// PoseStamped, and an events stream that needs a choice among several topics.
TEST_F(IoRosbagMessages, TheBagSourceTakesItsCameraFromCameraInfoAndPosesFromPoseStamped) {
  const auto s = openDataset(path_);
  const DatasetCalibration c = s->calibration();
  ASSERT_TRUE(c.has_camera);
  EXPECT_FALSE(c.extrinsics_known);
  EXPECT_EQ(c.camera_imu.camera.width, 346);
  EXPECT_DOUBLE_EQ(c.camera_imu.camera.fy, 301);
  EXPECT_DOUBLE_EQ(c.camera_imu.camera.cx, 173);
  EXPECT_EQ(c.camera_imu.camera.distortion, Distortion::RadTan);
  EXPECT_DOUBLE_EQ(c.camera_imu.camera.dist[0], -0.1);
  ASSERT_TRUE(s->has(DatasetStream::GroundTruth));
  EXPECT_EQ(s->where(DatasetStream::GroundTruth), path_ + " topic /vicon/pose");
  const auto poses = s->groundTruthPoses();
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_DOUBLE_EQ(poses[2].T_w_b.translation().x(), 3.0);
  DatasetOpenOptions odom;
  odom.topics["groundtruth"] = "/odom";
  EXPECT_DOUBLE_EQ(openDataset(path_, odom)->groundTruthPoses()[2].T_w_b.translation().x(), 30.0);
}

TEST_F(IoRosbagMessages, TheBagSourceAsksForATopicChoiceWhenSeveralEventTopicsExist) {
  const auto s = openDataset(path_);
  EXPECT_TRUE(s->has(DatasetStream::Events));
  try {
    s->openEvents({});
    ADD_FAILURE() << "several event topics were not refused";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/left/events"), std::string::npos) << m;
    EXPECT_NE(m.find("/right/events"), std::string::npos) << m;
    EXPECT_NE(m.find("--topic events=NAME"), std::string::npos) << m;
  }
  DatasetOpenOptions o;
  addTopicChoice(o, "events=/right/events");
  const auto es = openDataset(path_, o)->openEvents({});
  std::vector<Event> b, all;
  while (es->next(b)) all.insert(all.end(), b.begin(), b.end());
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(all[0].x, 20);
}

}  // namespace
}  // namespace gpeio::io

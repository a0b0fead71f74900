// ROS1 bag reader on bags written here with librosbag: the message types the fixture lacks
// (CameraInfo, PoseStamped, Odometry, rgb8 images with row padding), topic choice among
// several candidates, foreign definitions (md5sum) and malformed message bodies; and
// event_camera_msgs/EventPacket in its mono and evt3 encodings.
#include <gtest/gtest.h>
#include <rosbag/bag.h>

#include <cstring>
#include <filesystem>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/rosbag.h"
#include "test_support.h"
#if GPEIO_TEST_HAVE_EVAL
#include "gpeio/eval/trajectory_io.h"
#endif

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

#if GPEIO_TEST_HAVE_EVAL
TEST_F(IoRosbagMessages, EvalReadsTheBagsPoseTopicAsGroundTruth) {
  EXPECT_EQ(eval::detectPoseFileFormat(path_), eval::PoseFileFormat::Bag);
  const auto stamped = eval::readGroundTruthFile(path_);  // PoseStamped preferred
  ASSERT_EQ(stamped.poses.size(), 3u);
  EXPECT_DOUBLE_EQ(stamped.poses[1].T_w_b.translation().x(), 2.0);
  const auto odom = eval::readGroundTruthFile(path_ + ":/odom");
  ASSERT_EQ(odom.poses.size(), 3u);
  EXPECT_DOUBLE_EQ(odom.poses[2].T_w_b.translation().x(), 30.0);
  EXPECT_EQ(odom.poses[0].t_ns, 101 * kSToNs + 5);
}
#endif

// ---- event_camera_msgs/EventPacket --------------------------------------------------------

constexpr const char* kPacketMd5 = "8a6101b351a64529ac77bd8b71074e52";

RawMessage eventPacket(std::uint32_t sec, std::uint32_t nsec, const std::string& encoding,
                       const std::vector<std::uint8_t>& events, bool big_endian = false,
                       const char* md5 = kPacketMd5) {
  Ser s;
  s.header(sec, nsec).put<std::uint32_t>(480).put<std::uint32_t>(640);
  s.put<std::uint64_t>(1).put<std::uint64_t>(123456789).str(encoding).put<std::uint8_t>(big_endian);
  s.put<std::uint32_t>(static_cast<std::uint32_t>(events.size()));
  for (std::uint8_t b : events) s.put(b);
  return s.as("event_camera_msgs/EventPacket", md5);
}

/// "mono" words: bit 63 polarity, 48-62 y, 32-47 x, 0-31 dt [ns], little-endian.
std::vector<std::uint8_t> mono(std::initializer_list<std::array<std::uint64_t, 4>> events) {
  std::vector<std::uint8_t> out;
  for (const auto& [x, y, p, dt] : events) {
    const std::uint64_t w = (p << 63) | (y << 48) | (x << 32) | dt;
    for (int b = 0; b < 8; ++b) out.push_back(static_cast<std::uint8_t>(w >> (8 * b)));
  }
  return out;
}

/// evt3 16-bit words, little-endian.
std::vector<std::uint8_t> evt3(std::initializer_list<std::uint16_t> words) {
  std::vector<std::uint8_t> out;
  for (std::uint16_t w : words) {
    out.push_back(static_cast<std::uint8_t>(w & 0xFF));
    out.push_back(static_cast<std::uint8_t>(w >> 8));
  }
  return out;
}

constexpr std::uint16_t kAddrY = 0x0000, kAddrX = 0x2000, kVectBaseX = 0x3000, kVect12 = 0x4000,
                        kVect8 = 0x5000, kTimeLow = 0x6000, kTimeHigh = 0x8000, kTrigger = 0xA000,
                        kOn = 0x0800;

std::string writePacketBag(const std::string& dir) {
  const std::string path = dir + "/packets.bag";
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.write("/mono", ros::Time(100, 0),
            eventPacket(100, 0, "mono", mono({{5, 7, 1, 10}, {639, 479, 0, 500}})));
  bag.write("/mono", ros::Time(100, 1000000),
            eventPacket(100, 1000000, "mono", mono({{1, 2, 1, 0}})));
  // evt3: a word before any time and y (skipped), then time 100 * 4096 + 5 us, y 7, ...
  bag.write("/evt3", ros::Time(200, 0),
            eventPacket(200, 0, "evt3",
                        evt3({kAddrX | 5, kTimeHigh | 100, kTimeLow | 5, kAddrY | 7,
                              kAddrX | kOn | 9,                 // ON at x 9
                              kVectBaseX | 20,                  // OFF from x 20
                              kVect12 | 0b101,                  // x 20, 22; base -> 32
                              kVect8 | 0x80,                    // x 39; base -> 40
                              kTimeLow | 10, kTrigger | 1,      // 5 us later; a trigger (ignored)
                              kAddrX | 3})));                   // OFF at x 3
  // The state carries over: the next packet's stamp is not used; the 24-bit time rolls over.
  bag.write("/evt3", ros::Time(201, 0),
            eventPacket(201, 0, "evt3",
                        evt3({kTimeHigh | 4095, kAddrX | kOn | 1,
                              kTimeHigh | 3, kTimeLow | 1, kAddrX | 2})));
  bag.write("/bad/encoding", ros::Time(100, 0), eventPacket(100, 0, "evt2", evt3({kAddrY})));
  bag.write("/bad/mono", ros::Time(100, 0), eventPacket(100, 0, "mono", std::vector<std::uint8_t>(12, 0)));
  bag.write("/bad/word", ros::Time(100, 0),
            eventPacket(100, 0, "evt3", evt3({kTimeHigh | 1, kAddrY | 1, 0xB123})));
  bag.write("/bad/pixel", ros::Time(100, 0), eventPacket(100, 0, "mono", mono({{640, 0, 1, 0}})));
  bag.write("/bad/endian", ros::Time(100, 0), eventPacket(100, 0, "mono", mono({{1, 1, 1, 0}}), true));
  bag.write("/bad/order", ros::Time(100, 0),
            eventPacket(100, 0, "evt3", evt3({kTimeHigh | 9, kAddrY | 1, kAddrX | 1, kTimeHigh | 8, kAddrX | 2})));
  bag.write("/bad/md5", ros::Time(100, 0),
            eventPacket(100, 0, "mono", {}, false, "0123456789abcdef0123456789abcdef"));
  bag.close();
  return path;
}

class IoRosbagEventPackets : public ::testing::Test {
 protected:
  void SetUp() override { path_ = writePacketBag(test::makeTempDir("rosbag_packets")); }
  std::vector<Event> read(const std::string& topic) const {
    RosbagReaderConfig cfg;
    cfg.topic = topic;
    RosbagReader r(path_, cfg);
    std::vector<Event> all, b;
    while (r.nextEvents(b, 3)) all.insert(all.end(), b.begin(), b.end());
    return all;
  }
  /// Reading `topic` must fail naming its first message and saying `needle`.
  void expectRefused(const std::string& topic, const std::string& needle) const {
    try {
      read(topic);
      ADD_FAILURE() << topic << " was read";
    } catch (const RecordError& e) {
      EXPECT_EQ(e.file(), path_);
      EXPECT_NE(std::string(e.what()).find(topic), std::string::npos) << e.what();
      EXPECT_NE(e.message().find(needle), std::string::npos) << e.what();
    }
  }
  std::string path_;
};

TEST_F(IoRosbagEventPackets, MonoPacketsGiveTheHeaderStampPlusEachEventsDt) {
  const auto ev = read("/mono");
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[0].x, 5);
  EXPECT_EQ(ev[0].y, 7);
  EXPECT_EQ(ev[0].polarity, 1);
  EXPECT_EQ(ev[0].t_ns, 100 * kSToNs + 10);
  EXPECT_EQ(ev[1].x, 639);
  EXPECT_EQ(ev[1].y, 479);
  EXPECT_EQ(ev[1].polarity, -1);
  EXPECT_EQ(ev[1].t_ns, 100 * kSToNs + 500);
  EXPECT_EQ(ev[2].x, 1);
  EXPECT_EQ(ev[2].t_ns, 100 * kSToNs + 1000000);
}

TEST_F(IoRosbagEventPackets, Evt3PacketsDecodeSingleAndVectorEventsAcrossPacketsAndRollover) {
  const auto ev = read("/evt3");
  const Timestamp t0 = 200 * kSToNs;  // the stamp of the packet holding the first event
  const std::int64_t us0 = 100 * 4096 + 5;
  struct Want {
    std::uint16_t x;
    std::int8_t p;
    Timestamp t;
  };
  const std::vector<Want> want = {
      {9, 1, t0},
      {20, -1, t0},
      {22, -1, t0},
      {39, -1, t0},
      {3, -1, t0 + 5000},
      {1, 1, t0 + (4095 * 4096 - us0) * 1000},
      {2, -1, t0 + ((std::int64_t{1} << 24) + 3 * 4096 + 1 - us0) * 1000},
  };
  ASSERT_EQ(ev.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(ev[i].x, want[i].x) << i;
    EXPECT_EQ(ev[i].y, 7) << i;
    EXPECT_EQ(ev[i].polarity, want[i].p) << i;
    EXPECT_EQ(ev[i].t_ns, want[i].t) << i;
  }
}

TEST_F(IoRosbagEventPackets, MalformedPacketsAreErrorsNamingTheMessage) {
  expectRefused("/bad/encoding", "encoding 'evt2' not supported (allowed: mono, evt3)");
  expectRefused("/bad/mono", "mono events of 12 bytes, not a multiple of 8");
  expectRefused("/bad/word", "evt3 word 2 (0xb123): unknown EVT 3.0 word type 11");
  expectRefused("/bad/pixel", "pixel (640, 0) outside the 640x480 sensor");
  expectRefused("/bad/endian", "is_bigendian is set");
  expectRefused("/bad/order", "is before the previous");
  expectRefused("/bad/md5", "md5sum 0123456789abcdef");
}

TEST_F(IoRosbagEventPackets, AnUnnamedTopicAmongSeveralPacketTopicsIsRefused) {
  RosbagReader r(path_);
  std::vector<Event> b;
  try {
    r.nextEvents(b, 10);
    ADD_FAILURE() << "several EventPacket topics were not refused";
  } catch (const RecordError& e) {
    EXPECT_NE(e.message().find("/mono"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("/evt3"), std::string::npos) << e.what();
  }
}

// ---- RosbagWriter ----------------------------------------------------------------------

TEST(RosbagWriter, EveryTypeItWritesReadsBackUnchanged) {
  const std::string d = test::makeTempDir("rosbag_writer");
  const std::string path = d + "/w.bag";
  CameraModel cam = test::ecdDavis240();
  cam.distortion = Distortion::Equidistant;
  cam.dist = {0.1, -0.01, 0.001, -0.0001, 0};
  {
    RosbagWriter w(path);
    w.writeEvents("/dvs/events", 5, 4, 2, {{5, 3, 1, 1}, {7, 0, 0, -1}});
    ImuSample s;
    s.t_ns = 1'000'000'123;
    s.gyro = Vec3(0.1, -0.2, 0.3);
    s.accel = Vec3(0.01, 9.81, -0.5);
    w.writeImu("/dvs/imu", s);
    w.writeImage("/dvs/image_raw", 2'000'000'000, 4, 2, {0, 1, 2, 3, 250, 251, 252, 255});
    w.writeCameraInfo("/dvs/camera_info", 0, cam);
    w.writePose("/optitrack/davis", {3, SE3d(SO3d::exp(Vec3(0.1, 0.2, 0.3)), Vec3(1, 2, 3))});
    EXPECT_FALSE(std::filesystem::exists(path));  // only PATH.partial until close()
    w.close();
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  std::vector<Event> ev;
  RosbagReader(path).nextEvents(ev, 10);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].t_ns, 5);
  EXPECT_EQ(ev[0].x, 3);
  EXPECT_EQ(ev[0].y, 1);
  EXPECT_EQ(ev[0].polarity, 1);
  EXPECT_EQ(ev[1].t_ns, 7);
  EXPECT_EQ(ev[1].polarity, -1);
  std::vector<ImuSample> imu;
  RosbagReader(path).nextImu(imu, 10);
  ASSERT_EQ(imu.size(), 1u);
  EXPECT_EQ(imu[0].t_ns, 1'000'000'123);
  EXPECT_EQ(imu[0].accel, Vec3(0.01, 9.81, -0.5));
  EXPECT_EQ(imu[0].gyro, Vec3(0.1, -0.2, 0.3));
  RecordedFrame f;
  ASSERT_TRUE(RosbagReader(path).nextFrame(f));
  EXPECT_EQ(f.t_ns, 2'000'000'000);
  EXPECT_EQ(f.pixels, (std::vector<std::uint8_t>{0, 1, 2, 3, 250, 251, 252, 255}));
  RosCameraInfo ci;
  ASSERT_TRUE(RosbagReader(path).nextCameraInfo(ci));
  EXPECT_EQ(ci.distortion_model, "equidistant");
  EXPECT_EQ(ci.D, (std::vector<double>{0.1, -0.01, 0.001, -0.0001}));
  EXPECT_EQ(ci.width, 240);
  EXPECT_EQ(ci.K[0], cam.fx);
  EXPECT_EQ(ci.K[5], cam.cy);
  std::vector<StampedPose> poses;
  RosbagReader(path).nextPoses(poses, 10);
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_LT((poses[0].T_w_b.matrix() - SE3d(SO3d::exp(Vec3(0.1, 0.2, 0.3)), Vec3(1, 2, 3)).matrix()).norm(), 1e-15);
}

TEST(RosbagWriter, RefusesAnExistingFileAndLeavesNothingWhenNotClosed) {
  const std::string d = test::makeTempDir("rosbag_writer");
  const std::string path = d + "/w.bag";
  {
    RosbagWriter w(path);
    w.writePose("/p", {1, SE3d()});
    EXPECT_THROW(w.writeEvents("/e", -5, 4, 2, {}), std::invalid_argument);  // before ROS time 0
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  {
    RosbagWriter w(path);
    w.close();
  }
  EXPECT_THROW(RosbagWriter{path}, std::runtime_error);
  RosbagWriter replace(path, true);
  replace.close();
}

}  // namespace
}  // namespace gpeio::io

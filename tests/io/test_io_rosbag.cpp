// ROS1 bag reader on the real DAVIS346 fixture (the same recording as the AEDAT4 fixture)
// and on damaged copies of it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "gpeio/core/io/aedat4.h"
#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/rosbag.h"
#include "recording_test_util.h"
#include "test_support.h"

namespace gpeio::io {
namespace {

const char* kBag = "real/davis346_lab.bag";
const char* kAedat4 = "real/davis346_lab.aedat4";

test::RecordingContents readBag(const std::string& path) {
  return test::readRecording<RosbagReader>(path, 5000);
}

// The bag's stamps are the AEDAT4 microsecond stamps (already absolute: the DV software
// adds tsOffset when recording) carried through a float64 of seconds, so each is within half
// a float64 step at 1.6e9 s (2^-23 s / 2 = 119.2 ns) plus the nanosecond truncated when the
// seconds are split, and rounding it to the nearest microsecond gives the AEDAT4 stamp back.
void expectSameStamp(Timestamp bag_ns, Timestamp aedat4_ns, std::size_t i) {
  EXPECT_LE(std::abs(bag_ns - aedat4_ns), 121) << i;
  EXPECT_EQ((bag_ns + 500) / 1000 * 1000, aedat4_ns) << i;
}

TEST(IoRosbag, ListsTheTopicsOfTheDavis346BagByType) {
  GPEIO_REQUIRE_SHARED_DATA();
  RosbagReader r(test::sharedDataPath(kBag));
  ASSERT_EQ(r.topics().size(), 3u);
  EXPECT_EQ(r.topics()[0].topic, "/dvs/events");
  EXPECT_EQ(r.topics()[0].datatype, "dvs_msgs/EventArray");
  EXPECT_EQ(r.topics()[0].messages, 130u);
  EXPECT_EQ(r.topics()[1].topic, "/dvs/imu");
  EXPECT_EQ(r.topics()[1].messages, 130u);
  EXPECT_EQ(r.topics()[2].topic, "/dvs/image_raw");
  EXPECT_EQ(r.topics()[2].datatype, "sensor_msgs/Image");
  EXPECT_EQ(r.topics()[2].messages, 3u);
  std::vector<StampedPose> poses;
  EXPECT_FALSE(r.nextPoses(poses, 10));  // no pose topic: an empty sequence
  EXPECT_EQ(r.topic(), nullptr);
}

TEST(IoRosbag, GivesTheSameEventsImuAndFramesAsTheAedat4Recording) {
  GPEIO_REQUIRE_SHARED_DATA();
  const auto bag = readBag(test::sharedDataPath(kBag));
  const auto ref = test::readRecording<Aedat4Reader>(test::sharedDataPath(kAedat4), 5000);
  ASSERT_EQ(bag.events.size(), 117667u);
  ASSERT_EQ(bag.events.size(), ref.events.size());
  std::size_t on = 0;
  Timestamp worst = 0;
  for (std::size_t i = 0; i < bag.events.size(); ++i) {
    const Event &a = bag.events[i], &b = ref.events[i];
    ASSERT_EQ(a.x, b.x) << i;
    ASSERT_EQ(a.y, b.y) << i;
    ASSERT_EQ(a.polarity, b.polarity) << i;
    expectSameStamp(a.t_ns, b.t_ns, i);
    worst = std::max<Timestamp>(worst, std::abs(a.t_ns - b.t_ns));
    on += a.polarity > 0;
  }
  EXPECT_EQ(on, 72363u);
  EXPECT_GT(worst, 0);  // the bag's stamps are not exact microseconds

  ASSERT_EQ(bag.imu.size(), 130u);
  ASSERT_EQ(bag.imu.size(), ref.imu.size());
  for (std::size_t i = 0; i < bag.imu.size(); ++i) {
    expectSameStamp(bag.imu[i].t_ns, ref.imu[i].t_ns, i);
    // The bag holds the converted values rounded to 1e-6 (9.81 m/s^2 per g would be 2e-4 off).
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(bag.imu[i].accel[k], ref.imu[i].accel[k], 6e-7) << i;
      EXPECT_NEAR(bag.imu[i].gyro[k], ref.imu[i].gyro[k], 6e-7) << i;
    }
  }

  ASSERT_EQ(bag.frames.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    expectSameStamp(bag.frames[i].t_ns, ref.frames[i].t_ns, i);
    EXPECT_EQ(bag.frames[i].encoding, "mono8");
    EXPECT_EQ(bag.frames[i].width, 346);
    EXPECT_EQ(bag.frames[i].height, 260);
    EXPECT_TRUE(bag.frames[i].pixels == ref.frames[i].pixels) << "frame " << i;
  }
}

TEST(IoRosbag, ATopicOfTheWrongTypeOrAbsentIsRejectedByName) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string path = test::sharedDataPath(kBag);
  RosbagReaderConfig cfg;
  cfg.topic = "/dvs/imu";
  RosbagReader r(path, cfg);
  std::vector<Event> b;
  try {
    r.nextEvents(b, 10);
    ADD_FAILURE() << "an IMU topic was read as events";
  } catch (const RecordError& e) {
    EXPECT_NE(e.message().find("sensor_msgs/Imu"), std::string::npos) << e.what();
    EXPECT_NE(e.record().find("/dvs/imu"), std::string::npos) << e.what();
  }
  cfg.topic = "/cam0/events";
  RosbagReader r2(path, cfg);
  EXPECT_THROW(r2.nextEvents(b, 10), RecordError);
  cfg.topic = "/dvs/events";
  RosbagReader r3(path, cfg);
  EXPECT_TRUE(r3.nextEvents(b, 10));
  EXPECT_EQ(b.size(), 10u);
}

TEST(IoRosbag, NamesTheFileWhenItIsMissingOrNotABag) {
  const std::string dir = test::makeTempDir("rosbag_missing");
  EXPECT_FALSE(test::returnsOrRecordError([&] { RosbagReader r(dir + "/none.bag"); }, dir + "/none.bag", "file"));
  const std::string p = test::writeBytes(dir + "/text.bag", "#ROSBAG V1.2\n");
  EXPECT_FALSE(test::returnsOrRecordError([&] { RosbagReader r(p); }, p, "header"));
}

bool readsOrNamesTheFile(const std::string& path, const std::string& record = "") {
  return test::returnsOrRecordError([&] { readBag(path); }, path, record);
}

// Size of the bag's first two records (magic line, then the bag header record padded to 4096).
std::size_t headerRegion(const std::string& b) {
  const std::size_t h = static_cast<std::size_t>(test::int32At(b, 13));
  return 13 + 4 + h + 4 + static_cast<std::size_t>(test::int32At(b, 13 + 4 + h));
}

TEST(IoRosbag, EveryCutOfTheHeaderRegionIsATruncationError) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string bytes = test::readBytes(test::sharedDataPath(kBag));
  const std::size_t region = headerRegion(bytes);
  ASSERT_GT(region, 4096u);
  const std::string dir = test::makeTempDir("rosbag_cut_header");
  const std::string p = dir + "/cut.bag";
  for (std::size_t n = 0; n <= region + 16; ++n) {
    SCOPED_TRACE(n);
    test::writeBytes(p, bytes.substr(0, n));
    EXPECT_FALSE(readsOrNamesTheFile(p));
  }
}

TEST(IoRosbag, CutsInsideTheChunksNameARecordAndItsOffset) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string bytes = test::readBytes(test::sharedDataPath(kBag));
  const std::string dir = test::makeTempDir("rosbag_cut_chunks");
  const std::string p = dir + "/cut.bag";
  for (std::size_t n : {5000u, 100000u, 600000u, 1000000u, 1267000u, 1267509u}) {
    SCOPED_TRACE(n);
    test::writeBytes(p, bytes.substr(0, n));
    try {
      readBag(p);
      ADD_FAILURE() << "a cut at " << n << " passed as complete";
    } catch (const RecordError& e) {
      EXPECT_EQ(e.file(), p);
      EXPECT_GT(e.offset(), 0) << e.what();
    }
  }
}

TEST(IoRosbag, AbsurdLengthsAreRejectedBeforeTheLibraryAllocates) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string bytes = test::readBytes(test::sharedDataPath(kBag));
  const std::string dir = test::makeTempDir("rosbag_sizes");
  const std::size_t region = headerRegion(bytes);
  for (std::int32_t v : {INT32_MAX, -1}) {
    SCOPED_TRACE(v);
    std::string b = bytes;
    test::putInt32(b, 13, v);  // bag header record's header length
    const std::string p = test::writeBytes(dir + "/h.bag", b);
    EXPECT_FALSE(readsOrNamesTheFile(p, "bag header record"));
    b = bytes;
    test::putInt32(b, region, v);  // first chunk's header length
    test::writeBytes(p, b);
    EXPECT_FALSE(readsOrNamesTheFile(p, "record 1"));
    b = bytes;
    const std::size_t chunk_h = static_cast<std::size_t>(test::int32At(bytes, region));
    test::putInt32(b, region + 4 + chunk_h, v);  // first chunk's data length
    test::writeBytes(p, b);
    EXPECT_FALSE(readsOrNamesTheFile(p, "record 1"));
  }
}

TEST(IoRosbag, FlippedBytesGiveAnErrorOrValidRecordsNeverACrash) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string bytes = test::readBytes(test::sharedDataPath(kBag));
  const std::string dir = test::makeTempDir("rosbag_flip");
  const std::string p = dir + "/f.bag";
  const std::size_t region = headerRegion(bytes);
  std::vector<std::size_t> at;
  for (std::size_t i = 13; i < 13 + 120; ++i) at.push_back(i);           // bag header record
  for (std::size_t i = region; i < region + 120; ++i) at.push_back(i);   // first chunk header
  for (std::size_t i = region + 200; i < bytes.size(); i += 9973) at.push_back(i);
  const std::size_t errors = test::flippedByteErrors<RosbagReader>(bytes, at, p);
  std::printf("flipped bytes: %zu of %zu gave an error\n", errors, at.size());
  EXPECT_GT(errors, at.size() / 2);
}

TEST(IoRosbag, DetectFormatKnowsTheRecordingByItsMagicWhateverItsName) {
  GPEIO_REQUIRE_SHARED_DATA();
  EXPECT_EQ(detectFormat(test::sharedDataPath(kBag)), FileFormat::Rosbag);
  // The magic line alone looks like a two-column images.txt line to the text rules.
  const std::string dir = test::makeTempDir("rosbag_detect");
  const std::string bytes = test::readBytes(test::sharedDataPath(kBag)).substr(0, 64);
  EXPECT_EQ(detectFormat(test::writeBytes(dir + "/images.txt", bytes)), FileFormat::Rosbag);
  EXPECT_EQ(detectFormat(test::writeBytes(dir + "/recording", bytes)), FileFormat::Rosbag);
}

}  // namespace
}  // namespace gpeio::io

// The AEDAT4 and ROS1 bag recordings behind io::DatasetSource (openDataset), on the real
// DAVIS346 fixture pair: both sources give the same events, IMU samples (after units) and
// frames, the streams are where the readers say, and the calibration override and topic
// choices behave as dataset_source.h states.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/core/io/text.h"
#include "test_support.h"

namespace gpeio::io {
namespace {

const char* kBag = "real/davis346_lab.bag";
const char* kAedat4 = "real/davis346_lab.aedat4";

std::vector<Event> allEvents(const DatasetSource& s, std::size_t batch) {
  EventStreamOptions o;
  o.batch_size = batch;
  o.width = 346;
  o.height = 260;
  const auto es = s.openEvents(o);
  std::vector<Event> all, b;
  while (es->next(b)) {
    EXPECT_LE(b.size(), batch);
    all.insert(all.end(), b.begin(), b.end());
  }
  return all;
}

// See test_io_rosbag.cpp: a bag stamp is the AEDAT4 microsecond stamp through a float64 of
// seconds, within 121 ns of it and equal to it once rounded to the microsecond.
void expectSameStamp(Timestamp bag_ns, Timestamp aedat4_ns, std::size_t i) {
  EXPECT_LE(std::abs(bag_ns - aedat4_ns), 121) << i;
  EXPECT_EQ((bag_ns + 500) / 1000 * 1000, aedat4_ns) << i;
}

TEST(IoDatasetSources, OpenDatasetDetectsBothContainersByMagic) {
  GPEIO_REQUIRE_SHARED_DATA();
  const auto bag = openDataset(test::sharedDataPath(kBag));
  const auto aedat4 = openDataset(test::sharedDataPath(kAedat4));
  EXPECT_EQ(bag->format(), "ROS1 bag");
  EXPECT_EQ(aedat4->format(), "AEDAT4 recording");
  for (const DatasetSource* s : {bag.get(), aedat4.get()}) {
    EXPECT_TRUE(s->has(DatasetStream::Events)) << s->format();
    EXPECT_TRUE(s->has(DatasetStream::Imu)) << s->format();
    EXPECT_TRUE(s->has(DatasetStream::Frames)) << s->format();
    EXPECT_FALSE(s->has(DatasetStream::GroundTruth)) << s->format();
    EXPECT_FALSE(s->has(DatasetStream::Landmarks)) << s->format();
    EXPECT_TRUE(s->groundTruthPoses().empty()) << s->format();
    const DatasetCalibration c = s->calibration();
    EXPECT_FALSE(c.has_camera) << s->format();  // no CameraInfo, and AEDAT4 has none
    EXPECT_FALSE(c.extrinsics_known) << s->format();
  }
  EXPECT_EQ(bag->where(DatasetStream::Events), test::sharedDataPath(kBag) + " topic /dvs/events");
  EXPECT_EQ(aedat4->where(DatasetStream::Imu), test::sharedDataPath(kAedat4) + " stream 2 (imu, IMUS)");
}

TEST(IoDatasetSources, BagAndAedat4SourcesGiveTheSameEventsImuAndFrames) {
  GPEIO_REQUIRE_SHARED_DATA();
  const auto bag = openDataset(test::sharedDataPath(kBag));
  const auto ref = openDataset(test::sharedDataPath(kAedat4));
  const std::vector<Event> eb = allEvents(*bag, 4096), ea = allEvents(*ref, 10000);
  ASSERT_EQ(eb.size(), 117667u);
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t i = 0; i < eb.size(); ++i) {
    ASSERT_EQ(eb[i].x, ea[i].x) << i;
    ASSERT_EQ(eb[i].y, ea[i].y) << i;
    ASSERT_EQ(eb[i].polarity, ea[i].polarity) << i;
    expectSameStamp(eb[i].t_ns, ea[i].t_ns, i);
  }
  const auto ib = bag->imu(), ia = ref->imu();
  ASSERT_EQ(ib.size(), 130u);
  ASSERT_EQ(ia.size(), ib.size());
  for (std::size_t i = 0; i < ib.size(); ++i) {
    expectSameStamp(ib[i].t_ns, ia[i].t_ns, i);
    for (int k = 0; k < 3; ++k) {  // the bag holds the SI values rounded to 1e-6
      EXPECT_NEAR(ib[i].accel[k], ia[i].accel[k], 6e-7) << i;
      EXPECT_NEAR(ib[i].gyro[k], ia[i].gyro[k], 6e-7) << i;
    }
  }
  const auto fb = bag->frames(), fa = ref->frames();
  ASSERT_EQ(fb.size(), 3u);
  ASSERT_EQ(fa.size(), 3u);
  // Last frame first: an earlier frame afterwards reopens the stream.
  for (std::size_t i : {2u, 0u, 1u}) {
    expectSameStamp(fb[i].t_ns, fa[i].t_ns, i);
    const ImageF a = bag->loadFrame(fb[i]), b = ref->loadFrame(fa[i]);
    ASSERT_EQ(a.width, 346);
    ASSERT_EQ(a.height, 260);
    EXPECT_TRUE(a.data == b.data) << "frame " << i;
    for (float v : a.data) ASSERT_TRUE(v >= 0.f && v <= 1.f);
  }
}

TEST(IoDatasetSources, ASmallerSensorThanTheEventsIsAnErrorNamingTheStream) {
  GPEIO_REQUIRE_SHARED_DATA();
  const auto bag = openDataset(test::sharedDataPath(kBag));
  EventStreamOptions o;
  o.width = 100;
  o.height = 100;
  const auto es = bag->openEvents(o);
  std::vector<Event> b;
  try {
    while (es->next(b)) {
    }
    ADD_FAILURE() << "events outside a 100x100 sensor were accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("topic /dvs/events"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("100x100 sensor"), std::string::npos) << e.what();
  }
}

TEST(IoDatasetSources, ACalibrationFileReplacesTheRecordingsCamera) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string dir = test::makeTempDir("dataset_sources_calib");
  const std::string yaml = dir + "/davis346_nominal.yaml";
  // A nominal DAVIS346 pinhole (f = 300 px at the centre): the fixture has no calibration.
  std::ofstream(yaml) << "cam0:\n  camera_model: pinhole\n  intrinsics: [300, 300, 172.5, 129.5]\n"
                         "  distortion_model: none\n  distortion_coeffs: []\n  resolution: [346, 260]\n";
  DatasetOpenOptions o;
  o.calibration.camchain = yaml;
  const auto s = openDataset(test::sharedDataPath(kAedat4), o);
  const DatasetCalibration c = s->calibration();
  ASSERT_TRUE(c.has_camera);
  EXPECT_FALSE(c.extrinsics_known);
  EXPECT_EQ(c.camera_imu.camera.fx, 300);
  EXPECT_EQ(c.camera_imu.camera.width, 346);
  EXPECT_EQ(s->imu().size(), 130u);  // the streams are still the recording's
  o.calibration.camchain = dir + "/missing.yaml";
  EXPECT_THROW(openDataset(test::sharedDataPath(kAedat4), o), std::runtime_error);
}

TEST(IoDatasetSources, OpenDatasetKeepsTheRecordingsTbcUnlessTheCalibrationFileGivesOne) {
  const std::string dir = test::makeTempDir("dataset_sources_tbc");
  std::ofstream(dir + "/events.txt") << "0.001 1 2 1\n";
  CameraImuCalib rec;
  rec.camera.fx = rec.camera.fy = 200;
  rec.camera.cx = 120;
  rec.camera.cy = 90;
  rec.camera.width = 240;
  rec.camera.height = 180;
  rec.T_b_c = SE3d(SO3d(), Vec3(0.1, 0.2, 0.3));
  writeKalibrCamchain(dir + "/camera.yaml", rec);
  const std::string other = test::makeTempDir("dataset_sources_tbc_files");
  std::ofstream(other + "/calib.txt") << "210 211 121 91\n";
  CameraImuCalib file = rec;
  file.T_b_c = SE3d(SO3d(), Vec3(-0.5, 0, 0));
  writeKalibrCamchain(other + "/camchain.yaml", file);

  DatasetOpenOptions o;
  std::string sources;
  o.calibration_sources = &sources;
  o.calibration.camchain = other + "/calib.txt";
  const DatasetCalibration txt = openDataset(dir, o)->calibration();
  EXPECT_EQ(txt.camera_imu.camera.fx, 210);
  EXPECT_TRUE(txt.extrinsics_known);
  EXPECT_NEAR(txt.camera_imu.T_b_c.translation().y(), 0.2, 1e-12);
  EXPECT_NE(sources.find("T_b_c: the dataset (" + dir + ")"), std::string::npos) << sources;
  o.calibration.camchain = other + "/camchain.yaml";
  const DatasetCalibration yaml = openDataset(dir, o)->calibration();
  EXPECT_NEAR(yaml.camera_imu.T_b_c.translation().x(), -0.5, 1e-12);
  EXPECT_NE(sources.find("T_b_c: " + other + "/camchain.yaml (--calib)"), std::string::npos) << sources;
  o.calibration.camchain.clear();  // no file: the recording's, and still where it comes from
  EXPECT_NEAR(openDataset(dir, o)->calibration().camera_imu.T_b_c.translation().z(), 0.3, 1e-12);
  EXPECT_NE(sources.find("camera: the dataset (" + dir + ")"), std::string::npos) << sources;
}

TEST(IoDatasetSources, TopicChoicesNameAnExistingTopicOrStream) {
  GPEIO_REQUIRE_SHARED_DATA();
  DatasetOpenOptions o;
  addTopicChoice(o, "events=/dvs/events");
  EXPECT_EQ(openDataset(test::sharedDataPath(kBag), o)->where(DatasetStream::Events),
            test::sharedDataPath(kBag) + " topic /dvs/events");
  o.topics["events"] = "/davis/left/events";
  try {
    openDataset(test::sharedDataPath(kBag), o);
    ADD_FAILURE() << "a topic the bag lacks was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("events=/davis/left/events"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/dvs/imu"), std::string::npos) << e.what();  // lists them
  }
  DatasetOpenOptions a;
  addTopicChoice(a, "imu=imu");  // an AEDAT4 stream by its output name
  EXPECT_EQ(openDataset(test::sharedDataPath(kAedat4), a)->where(DatasetStream::Imu),
            test::sharedDataPath(kAedat4) + " stream 2 (imu, IMUS)");
  EXPECT_THROW(addTopicChoice(a, "pose=/x"), std::invalid_argument);
  EXPECT_THROW(addTopicChoice(a, "events"), std::invalid_argument);
  a.topics["velocity"] = "/x";
  EXPECT_THROW(openDataset(test::sharedDataPath(kAedat4), a), std::invalid_argument);
}

TEST(IoDatasetSources, CalibrationFilesAreAKalibrYamlOrAnEcdCalibTxt) {
  const std::string dir = test::makeTempDir("dataset_sources_calib_files");
  std::ofstream(dir + "/calib.txt") << "300 301 172.5 129.5 -0.1 0.01 0 0 0\n";
  DatasetCalibration base;
  base.imu_noise_known = true;  // kept: a camera file does not give the IMU noise
  const DatasetCalibration c = calibrationFromFile(dir + "/calib.txt", base);
  EXPECT_TRUE(c.has_camera);
  EXPECT_FALSE(c.extrinsics_known);
  EXPECT_TRUE(c.imu_noise_known);
  EXPECT_EQ(c.camera_imu.camera.fy, 301);
  EXPECT_EQ(c.camera_imu.camera.distortion, Distortion::RadTan);
  std::ofstream(dir + "/imu.txt") << "1.0 0 0 9.81 0 0 0\n";
  try {
    calibrationFromFile(dir + "/imu.txt");
    ADD_FAILURE() << "an IMU file was taken for a calibration";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), dir + "/imu.txt") << e.what();
    EXPECT_EQ(e.line(), 1) << e.what();
    EXPECT_NE(e.message().find("expected 4, 8 or 9 columns"), std::string::npos) << e.what();
  }
  EXPECT_THROW(calibrationFromFile(dir + "/missing.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace gpeio::io

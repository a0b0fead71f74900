// io::openDataset and the ECD folder's DatasetSource: the streams are what the existing
// readers read (events batch by batch, IMU, frames and their pixels, ground truth,
// calibration); absent streams are empty and named; unknown containers are refused by name.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/ecd.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/frontend/image_io.h"
#include "pipeline_fixture.h"
#include "test_support.h"

namespace gpeio::io {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<DatasetSource> openWithDecoder(const std::string& dir) {
  DatasetOpenOptions o;
  o.decode_image = frontend::readIntensityImage;
  return openDataset(dir, o);
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(EcdSource, StreamsEventsBatchByBatchAsTheEventReader) {
  const std::string dir = test::simulatedBoxes();
  ASSERT_FALSE(dir.empty());
  const auto src = openWithDecoder(dir);
  EXPECT_EQ(src->format(), "ECD folder");
  EXPECT_EQ(src->path(), dir);
  EventStreamOptions o;
  o.batch_size = 7000;
  o.width = 240;
  o.height = 180;
  auto stream = src->openEvents(o);
  EventReaderConfig rc;
  rc.batch_size = o.batch_size;
  EventReader reader(dir + "/events.txt", rc);
  std::vector<Event> a, b;
  std::uint64_t n = 0, batches = 0;
  for (;;) {
    const bool more_a = stream->next(a), more_b = reader.next(b);
    ASSERT_EQ(more_a, more_b) << "after " << n << " events";
    if (!more_a) break;
    ASSERT_LE(a.size(), o.batch_size);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].t_ns, b[i].t_ns);
      ASSERT_EQ(a[i].x, b[i].x);
      ASSERT_EQ(a[i].y, b[i].y);
      ASSERT_EQ(a[i].polarity, b[i].polarity);
    }
    n += a.size();
    ++batches;
  }
  EXPECT_GT(batches, 10u);  // streamed: many batches, never the whole file at once
  EXPECT_EQ(n, reader.stats().events);
}

TEST(EcdSource, ImuFramesGroundTruthAndCalibrationAreWhatTheReadersRead) {
  const std::string dir = test::simulatedBoxes();
  ASSERT_FALSE(dir.empty());
  const auto src = openWithDecoder(dir);
  for (DatasetStream s : {DatasetStream::Events, DatasetStream::Imu, DatasetStream::Frames,
                          DatasetStream::GroundTruth, DatasetStream::GroundTruthStates,
                          DatasetStream::Landmarks})
    EXPECT_TRUE(src->has(s)) << datasetStreamName(s);

  const auto imu = src->imu(), imu_ref = readEcdImu(dir + "/imu.txt");
  ASSERT_EQ(imu.size(), imu_ref.size());
  ASSERT_GT(imu.size(), 2000u);
  for (std::size_t i = 0; i < imu.size(); ++i) {
    ASSERT_EQ(imu[i].t_ns, imu_ref[i].t_ns);
    ASSERT_EQ(imu[i].accel, imu_ref[i].accel);
    ASSERT_EQ(imu[i].gyro, imu_ref[i].gyro);
  }

  const auto frames = src->frames();
  const auto stamps = readEcdImages(dir + "/images.txt", true);
  ASSERT_EQ(frames.size(), stamps.size());
  ASSERT_GT(frames.size(), 10u);
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].t_ns, stamps[i].t_ns);
  for (std::size_t i : {std::size_t(0), frames.size() / 2, frames.size() - 1}) {
    const ImageF img = src->loadFrame(frames[i]);
    const ImageF ref = frontend::readIntensityImage(dir + "/" + stamps[i].path);
    EXPECT_EQ(img.width, ref.width);
    EXPECT_EQ(img.height, ref.height);
    EXPECT_EQ(img.data, ref.data) << "frame " << i;
  }

  const auto gt = src->groundTruthPoses(), gt_ref = readEcdGroundTruth(dir + "/groundtruth.txt");
  ASSERT_EQ(gt.size(), gt_ref.size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    EXPECT_EQ(gt[i].t_ns, gt_ref[i].t_ns);
    EXPECT_EQ(gt[i].T_w_b.translation(), gt_ref[i].T_w_b.translation());
  }
  const auto full = src->groundTruthStates();
  const auto full_ref = readGroundTruthFull(dir + "/groundtruth_full.txt");
  ASSERT_EQ(full.size(), full_ref.size());
  for (std::size_t i = 0; i < full.size(); ++i) {
    EXPECT_EQ(full[i].state.t_ns, full_ref[i].state.t_ns);
    EXPECT_EQ(full[i].state.v_w, full_ref[i].state.v_w);
  }
  EXPECT_EQ(src->landmarks().size(), readLandmarks(dir + "/landmarks.txt").size());

  const DatasetCalibration c = src->calibration();
  const CameraImuCalib cam = readKalibrCamchain(dir + "/camera.yaml");
  EXPECT_TRUE(c.has_camera);
  EXPECT_TRUE(c.extrinsics_known);
  EXPECT_EQ(c.camera_imu.camera.width, cam.camera.width);
  EXPECT_EQ(c.camera_imu.camera.fx, cam.camera.fx);
  EXPECT_EQ(c.camera_imu.camera.dist, cam.camera.dist);
  EXPECT_EQ(c.camera_imu.T_b_c.translation(), cam.T_b_c.translation());
  const ImuNoise noise = readKalibrImu(dir + "/imu.yaml");
  EXPECT_TRUE(c.imu_noise_known);
  EXPECT_EQ(c.imu_noise.accel_noise_density, noise.accel_noise_density);
  EXPECT_EQ(c.imu_noise.gyro_random_walk, noise.gyro_random_walk);
}

TEST(EcdSource, AbsentStreamsAreEmptyAndNamedWhereTheyWouldBe) {
  const std::string dir = test::makeTempDir("ecd_source_events_only");
  std::ofstream(dir + "/events.txt") << "0.001 1 2 1\n0.002 3 4 0\n";
  std::ofstream(dir + "/calib.txt") << "200 200 120 90\n";
  const auto src = openDataset(dir);
  EXPECT_TRUE(src->has(DatasetStream::Events));
  for (DatasetStream s : {DatasetStream::Imu, DatasetStream::Frames, DatasetStream::GroundTruth,
                          DatasetStream::GroundTruthStates, DatasetStream::Landmarks})
    EXPECT_FALSE(src->has(s)) << datasetStreamName(s);
  EXPECT_EQ(src->where(DatasetStream::Imu), (fs::path(dir) / "imu.txt").string());
  EXPECT_EQ(src->where(DatasetStream::Frames), (fs::path(dir) / "images.txt").string());
  EXPECT_TRUE(src->imu().empty());
  EXPECT_TRUE(src->frames().empty());
  EXPECT_TRUE(src->groundTruthPoses().empty());
  EXPECT_TRUE(src->groundTruthStates().empty());
  EXPECT_TRUE(src->landmarks().empty());
  const DatasetCalibration c = src->calibration();
  EXPECT_TRUE(c.has_camera);  // calib.txt: intrinsics only
  EXPECT_FALSE(c.extrinsics_known);
  EXPECT_FALSE(c.imu_noise_known);
  EXPECT_EQ(c.camera_imu.camera.fx, 200);
  std::vector<Event> batch;
  auto events = src->openEvents({});
  ASSERT_TRUE(events->next(batch));
  EXPECT_EQ(batch.size(), 2u);
  EXPECT_FALSE(events->next(batch));
}

TEST(EcdSource, BadEventLineThrowsNamingFileAndLineAfterTheValidEvents) {
  const std::string dir = test::makeTempDir("ecd_source_bad_events");
  std::ofstream(dir + "/events.txt") << "0.001 1 2 1\n0.002 3 4 0\n0.003 nan 4 0\n";
  auto events = openDataset(dir)->openEvents({});
  std::vector<Event> batch;
  ASSERT_TRUE(events->next(batch));
  EXPECT_EQ(batch.size(), 2u);
  const std::string msg = messageOf([&] { events->next(batch); });
  EXPECT_NE(msg.find("events.txt:3"), std::string::npos) << msg;
}

TEST(EcdSource, LoadFrameWithoutADecoderThrowsNamingTheFile) {
  const std::string dir = test::makeTempDir("ecd_source_no_decoder");
  std::ofstream(dir + "/events.txt") << "0.001 1 2 1\n";
  const auto src = openDataset(dir);
  const std::string msg = messageOf([&] { src->loadFrame({0, dir + "/images/frame.png"}); });
  EXPECT_NE(msg.find(dir + "/images/frame.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("decoder"), std::string::npos) << msg;
}

TEST(OpenDataset, RefusesAnUnknownContainerNamingThePathAndTheKnownFormats) {
  const std::string dir = test::makeTempDir("open_dataset_unknown");
  std::ofstream(dir + "/imu.txt") << "0.001 0 0 9.81 0 0 0\n";  // no events.txt
  const std::string msg = messageOf([&] { openDataset(dir); });
  EXPECT_NE(msg.find(dir), std::string::npos) << msg;
  EXPECT_NE(msg.find("known: ECD folder"), std::string::npos) << msg;
  const std::string file = dir + "/imu.txt";
  const std::string msg_file = messageOf([&] { openDataset(file); });
  EXPECT_NE(msg_file.find(file), std::string::npos) << msg_file;
  EXPECT_NE(msg_file.find("(detected: ECD imu.txt)"), std::string::npos) << msg_file;  // what it is
}

TEST(OpenDataset, RefusesAMissingPathNamingIt) {
  const std::string path = test::makeTempDir("open_dataset_missing") + "/no_such_recording";
  const std::string msg = messageOf([&] { openDataset(path); });
  EXPECT_NE(msg.find(path + ": no such dataset file or folder"), std::string::npos) << msg;
}

}  // namespace
}  // namespace gpeio::io

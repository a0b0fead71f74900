// MVSEC HDF5 reader and its DatasetSource on files of MVSEC's layout written here with the
// HDF5 C API (there is no MVSEC fixture): the streams read back exactly, in hyperslab
// batches, and malformed files (a missing dataset, a wrong rank or shape, unsorted or NaN
// times, bad polarities or rotations) give errors naming the dataset and row.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>

#include <Eigen/Geometry>

#include "gpeio/core/io/dataset_source.h"
#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/mvsec.h"
#include "mvsec_test_util.h"
#include "test_support.h"

namespace gpeio::io {
namespace {

using test::H5Array;

constexpr double kT0 = 1504645177.0;

Timestamp ns(double t_s) { return fromSeconds(t_s); }

H5Array& find(std::vector<H5Array>& a, const std::string& name) {
  for (H5Array& x : a)
    if (x.name == name) return x;
  throw std::logic_error("no " + name);
}

std::vector<H5Array> without(std::vector<H5Array> a, const std::string& name) {
  a.erase(std::remove_if(a.begin(), a.end(), [&](const H5Array& x) { return x.name == name; }), a.end());
  return a;
}

/// Runs fn, requires a RecordError whose record starts with `record` and whose message has `needle`.
void expectRecordError(const std::function<void()>& fn, const std::string& record, const std::string& needle) {
  try {
    fn();
    ADD_FAILURE() << "no error (expected " << record << ": " << needle << ")";
  } catch (const RecordError& e) {
    EXPECT_EQ(e.record().rfind(record, 0), 0u) << e.what();
    EXPECT_NE(e.message().find(needle), std::string::npos) << e.what();
  }
}

/// Reads every event of the file (the valid ones before a bad row come first).
std::size_t readAllEvents(const std::string& path) {
  MvsecReader r(path);
  std::vector<Event> b;
  std::size_t n = 0;
  while (r.nextEvents(b, 100)) n += b.size();
  return n;
}

class IoMvsec : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::makeTempDir("mvsec"); }
  std::string write(const std::string& name, const std::vector<H5Array>& a) {
    const std::string p = dir_ + "/" + name;
    test::writeH5(p, a);
    return p;
  }
  std::string dir_;
};

TEST_F(IoMvsec, ReadsTheDataFileAndTheGroundTruthFileBesideIt) {
  const std::string data = write("flight_data.hdf5", test::mvsecData());
  write("flight_gt.hdf5", test::mvsecGroundTruth());
  EXPECT_EQ(detectFormat(data), FileFormat::MvsecHdf5);
  const auto s = openDataset(data);
  EXPECT_EQ(s->format(), "MVSEC HDF5");
  EXPECT_EQ(s->where(DatasetStream::Events), data + " davis/left/events");
  EXPECT_FALSE(s->calibration().has_camera);

  EventStreamOptions o;
  o.batch_size = 3;  // 10 events: hyperslabs of 3, 3, 3, 1
  o.width = 4;
  o.height = 3;
  const auto es = s->openEvents(o);
  std::vector<Event> b, all;
  std::vector<std::size_t> sizes;
  while (es->next(b)) {
    sizes.push_back(b.size());
    all.insert(all.end(), b.begin(), b.end());
  }
  EXPECT_EQ(sizes, (std::vector<std::size_t>{3, 3, 3, 1}));
  ASSERT_EQ(all.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(all[i].x, i % 4);
    EXPECT_EQ(all[i].y, i % 3);
    EXPECT_EQ(all[i].t_ns, ns(kT0 + 1e-3 * i));
    EXPECT_EQ(all[i].polarity, i % 2 ? 1 : -1);
  }

  const auto imu = s->imu();
  ASSERT_EQ(imu.size(), 5u);
  EXPECT_EQ(imu[3].t_ns, ns(kT0 + 6e-3));
  EXPECT_DOUBLE_EQ(imu[3].accel.x(), 0.3);  // columns 0-2 accelerometer, 3-5 gyroscope
  EXPECT_DOUBLE_EQ(imu[3].accel.z(), 9.81);
  EXPECT_DOUBLE_EQ(imu[3].gyro.x(), 0.03);
  EXPECT_DOUBLE_EQ(imu[3].gyro.y(), -0.02);

  const auto frames = s->frames();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].t_ns, ns(kT0 + 6e-3));
  const ImageF f1 = s->loadFrame(frames[1]), f0 = s->loadFrame(frames[0]);
  ASSERT_EQ(f1.width, 4);
  ASSERT_EQ(f1.height, 3);
  EXPECT_FLOAT_EQ(f1.at(1, 2), (12 + 2 * 4 + 1) * 10 / 255.f);  // frame 1 starts at pixel 12
  EXPECT_FLOAT_EQ(f0.at(3, 0), 30 / 255.f);

  ASSERT_TRUE(s->has(DatasetStream::GroundTruth));
  const auto poses = s->groundTruthPoses();
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_EQ(poses[1].t_ns, ns(kT0 + 0.01));
  EXPECT_NEAR((poses[1].T_w_b.rotationMatrix() - Eigen::Matrix3d(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ())))
                  .norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(poses[2].T_w_b.translation().x(), 2.0);
  EXPECT_DOUBLE_EQ(poses[2].T_w_b.translation().z(), 3.0);
}

TEST_F(IoMvsec, AGroundTruthFileAloneGivesOnlyPoses) {
  const std::string gt = write("flight_gt.hdf5", test::mvsecGroundTruth());
  const auto s = openDataset(gt);
  EXPECT_FALSE(s->has(DatasetStream::Events));
  EXPECT_FALSE(s->has(DatasetStream::Imu));
  EXPECT_TRUE(s->imu().empty());
  EXPECT_EQ(s->groundTruthPoses().size(), 3u);
  EXPECT_EQ(s->where(DatasetStream::GroundTruth), gt + " davis/left/pose");
  DatasetOpenOptions o;  // the ground truth of a data file named explicitly
  o.groundtruth_file = gt;
  EXPECT_EQ(openDataset(write("other.hdf5", test::mvsecData()), o)->groundTruthPoses().size(), 3u);
}

TEST_F(IoMvsec, AMissingDatasetIsNamed) {
  const std::string p = write("no_ts_data.hdf5", without(test::mvsecData(), "davis/left/imu_ts"));
  expectRecordError([&] { MvsecReader(p).readImu(); }, "davis/left/imu_ts", "missing");
  const std::string q = write("nothing.hdf5", {{"velodyne/scans", {1}, {0.0}, {}}});
  try {
    openDataset(q);
    ADD_FAILURE() << "an HDF5 file without MVSEC datasets was opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not an MVSEC data or ground-truth file"), std::string::npos) << e.what();
  }
}

TEST_F(IoMvsec, AWrongRankOrShapeIsNamedWithTheShape) {
  auto a = test::mvsecData();
  H5Array& ev = find(a, "davis/left/events");
  ev.dims = {8, 5};  // 40 values as 8 rows of 5
  const std::string p = write("shape_data.hdf5", a);
  std::vector<Event> b;
  expectRecordError([&] { MvsecReader(p).nextEvents(b, 100); }, "davis/left/events", "has shape 8 x 5, expected N x 4");
  auto c = test::mvsecData();
  find(c, "davis/left/imu_ts").dims = {5, 1};
  const std::string q = write("rank_data.hdf5", c);
  expectRecordError([&] { MvsecReader(q).readImu(); }, "davis/left/imu_ts", "has shape 5 x 1");
  auto d = test::mvsecData();
  find(d, "davis/left/image_raw_ts").values = {kT0};
  find(d, "davis/left/image_raw_ts").dims = {1};
  const std::string r = write("count_data.hdf5", d);
  expectRecordError([&] { MvsecReader(r).frameStamps(); }, "davis/left/image_raw_ts", "has 1 stamps for 2 rows");
  auto g = test::mvsecGroundTruth();
  find(g, "davis/left/pose").dims = {4, 4, 3};
  const std::string t = write("pose_gt.hdf5", g);
  expectRecordError([&] { MvsecReader(t).readPoses(); }, "davis/left/pose", "expected N x 4 x 4");
}

TEST_F(IoMvsec, UnsortedOrNonFiniteTimesNameTheRowAfterTheValidEvents) {
  auto a = test::mvsecData();
  find(a, "davis/left/events").values[4 * 6 + 2] = kT0;  // event 6 before event 5
  const std::string p = write("unsorted_data.hdf5", a);
  MvsecReader r(p);
  std::vector<Event> b;
  ASSERT_TRUE(r.nextEvents(b, 4));
  EXPECT_EQ(b.size(), 4u);
  ASSERT_TRUE(r.nextEvents(b, 4));
  EXPECT_EQ(b.size(), 2u);  // events 4 and 5 are valid and delivered before the error
  try {
    r.nextEvents(b, 4);
    ADD_FAILURE() << "a decreasing event time was accepted";
  } catch (const RecordError& e) {
    EXPECT_EQ(e.record(), "davis/left/events row 6") << e.what();
    EXPECT_NE(e.message().find("before the previous event"), std::string::npos) << e.what();
  }
  auto c = test::mvsecData();
  find(c, "davis/left/imu_ts").values[2] = std::numeric_limits<double>::quiet_NaN();
  const std::string q = write("nan_data.hdf5", c);
  expectRecordError([&] { MvsecReader(q).readImu(); }, "davis/left/imu_ts row 2", "not a finite time");
  auto d = test::mvsecData();
  find(d, "davis/left/imu_ts").values[3] = find(d, "davis/left/imu_ts").values[2];
  const std::string s = write("repeat_data.hdf5", d);
  expectRecordError([&] { MvsecReader(s).readImu(); }, "davis/left/imu_ts row 3", "not after the previous row");
  auto e = test::mvsecData();
  find(e, "davis/left/imu").values[6 * 1 + 4] = std::numeric_limits<double>::infinity();
  const std::string u = write("inf_data.hdf5", e);
  expectRecordError([&] { MvsecReader(u).readImu(); }, "davis/left/imu row 1", "column 4 is inf");
}

TEST_F(IoMvsec, BadPolaritiesPixelsAndRotationsAreRefused) {
  auto a = test::mvsecData();
  find(a, "davis/left/events").values[4 * 2 + 3] = 0;  // MVSEC polarities are -1 / +1
  const std::string p = write("polarity_data.hdf5", a);
  expectRecordError([&] { readAllEvents(p); }, "davis/left/events row 2", "polarity 0 is not -1 or +1");
  auto c = test::mvsecData();
  find(c, "davis/left/events").values[4 * 3 + 0] = 4;  // outside the 4x3 frames
  const std::string q = write("pixel_data.hdf5", c);
  expectRecordError([&] { readAllEvents(q); }, "davis/left/events row 3", "4x3 sensor");
  auto g = test::mvsecGroundTruth();
  find(g, "davis/left/pose").values[16 * 1 + 0] = 2;  // a scaled rotation
  const std::string r = write("rot_gt.hdf5", g);
  expectRecordError([&] { MvsecReader(r).readPoses(); }, "davis/left/pose row 1", "not orthonormal");
}

TEST_F(IoMvsec, ANonHdf5FileIsRefusedNamingIt) {
  const std::string p = dir_ + "/cut.hdf5";
  test::writeH5(p, test::mvsecData());
  std::filesystem::resize_file(p, 200);  // cut inside the superblock's metadata
  try {
    MvsecReader r(p);
    std::vector<Event> b;
    r.nextEvents(b, 10);
    ADD_FAILURE() << "a cut HDF5 file was read";
  } catch (const RecordError& e) {
    EXPECT_EQ(e.file(), p) << e.what();
  }
  EXPECT_THROW(MvsecReader(dir_ + "/missing.hdf5"), RecordError);
}

}  // namespace
}  // namespace gpeio::io

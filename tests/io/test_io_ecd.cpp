// ECD readers/writers: exact behaviour on good and bad input (every error names file:line).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "gpeio/core/io/ecd.h"
#include "io_test_util.h"
#include "test_support.h"

namespace gpeio::io {
namespace {

using test::expectParseError;
using test::writeRaw;

std::vector<Event> readAll(const std::string& p, EventReaderConfig cfg = {}) { return readEvents(p, cfg); }

TEST(IoEvents, ParsesCrlfCommentsBlanksTabsAndScientific) {
  const std::string d = test::makeTempDir("io_ev");
  const std::string p = writeRaw(d, "events.txt",
                                 "# header comment\r\n"
                                 "1.000000001 3 4 1\r\n"
                                 "\r\n"
                                 "   \n"
                                 "1.5e0\t10  20 0\n"
                                 "  # indented comment\n"
                                 "1.500000000 10 20 1   \n"
                                 "2 0 0 0");  // no final newline but complete: accepted
  EventReader r(p);
  std::vector<Event> b;
  ASSERT_TRUE(r.next(b));
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[0].t_ns, 1000000001LL);
  EXPECT_EQ(b[0].x, 3);
  EXPECT_EQ(b[0].y, 4);
  EXPECT_EQ(b[0].polarity, 1);
  EXPECT_EQ(b[1].t_ns, 1500000000LL);
  EXPECT_EQ(b[1].polarity, -1);
  EXPECT_EQ(b[2].t_ns, 1500000000LL);  // equal timestamps are allowed
  EXPECT_EQ(b[3].t_ns, 2000000000LL);
  EXPECT_FALSE(r.next(b));
  EXPECT_EQ(r.stats().events, 4u);
  EXPECT_EQ(r.stats().lines, 8u);
  EXPECT_EQ(r.stats().comment_or_blank_lines, 4u);
  EXPECT_EQ(r.stats().slow_path_lines, 2u);  // "1.5e0\t..." and the integer-seconds line
}

TEST(IoEvents, BatchesAndSmallChunksAreSeamless) {
  const std::string d = test::makeTempDir("io_ev");
  std::vector<Event> ev;
  for (int i = 0; i < 1000; ++i)
    ev.push_back(Event{1000000000LL + 1000LL * (i / 3), std::uint16_t(i % 240), std::uint16_t(i % 180),
                       std::int8_t(i % 2 ? 1 : -1)});
  const std::string p = d + "/events.txt";
  writeEvents(p, ev);
  EventReaderConfig cfg;
  cfg.batch_size = 7;
  cfg.chunk_bytes = 64;
  cfg.width = 240;
  cfg.height = 180;
  EventReader r(p, cfg);
  std::vector<Event> b, all;
  while (r.next(b)) {
    EXPECT_LE(b.size(), 7u);
    all.insert(all.end(), b.begin(), b.end());
  }
  ASSERT_EQ(all.size(), ev.size());
  for (std::size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(all[i].t_ns, ev[i].t_ns);
    EXPECT_EQ(all[i].x, ev[i].x);
    EXPECT_EQ(all[i].y, ev[i].y);
    EXPECT_EQ(all[i].polarity, ev[i].polarity);
  }
  EXPECT_EQ(r.stats().slow_path_lines, 0u);
  EXPECT_EQ(r.stats().bytes, std::filesystem::file_size(p));
}

TEST(IoEvents, TruncatedLastLineIsAnErrorByDefault) {
  const std::string d = test::makeTempDir("io_ev");
  const std::string p = writeRaw(d, "events.txt", "1.0 1 2 1\n1.1 3 4 0\n1.2 5");
  expectParseError([&] { readAll(p); }, p, 3, "truncated last line (no newline at end of file)");
  // A short line that IS terminated is an ordinary column-count error.
  const std::string q = writeRaw(d, "e2.txt", "1.0 1 2 1\n1.2 5\n");
  expectParseError([&] { readAll(q); }, q, 2, "expected 4 columns (t x y p), got 2");
}

TEST(IoEvents, TruncatedLastLineCanBeSkippedWithAWarning) {
  const std::string d = test::makeTempDir("io_ev");
  const std::string p = writeRaw(d, "events.txt", "1.0 1 2 1\n1.1 3 4 0\n1.2 5");
  EventReaderConfig cfg;
  cfg.skip_truncated_last_line = true;
  EventReader r(p, cfg);
  std::vector<Event> b;
  ASSERT_TRUE(r.next(b));
  EXPECT_EQ(b.size(), 2u);
  EXPECT_FALSE(r.next(b));
  EXPECT_EQ(r.stats().truncated_lines_skipped, 1u);
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_EQ(r.warnings()[0].rfind(p + ":3: skipped truncated last line", 0), 0u) << r.warnings()[0];
}

TEST(IoEvents, ValidEventsBeforeAnErrorAreDeliveredThenItThrows) {
  const std::string d = test::makeTempDir("io_ev");
  const std::string p = writeRaw(d, "events.txt", "1.0 1 2 1\n1.1 3 4 0\n1.05 5 6 1\n1.2 7 8 1\n");
  EventReader r(p);
  std::vector<Event> b;
  ASSERT_TRUE(r.next(b));
  EXPECT_EQ(b.size(), 2u);
  expectParseError([&] { r.next(b); }, p, 3,
                   "timestamp 1.050000000 s is smaller than the previous 1.100000000 s");
  EXPECT_FALSE(r.next(b));  // the reader stays finished after the error
}

TEST(IoEvents, RejectsBadValuesNamingFileAndLine) {
  const std::string d = test::makeTempDir("io_ev");
  struct Case {
    const char* bad_line;
    const char* needle;
  };
  const Case cases[] = {
      {"1.2 240 10 1", "pixel (240, 10) outside the 240x180 sensor"},
      {"1.2 10 180 1", "pixel (10, 180) outside the 240x180 sensor"},
      {"1.2 10 -1 1", "pixel (10, -1) out of range"},
      {"1.2 10 10 2", "polarity '2' is not 0 or 1"},
      {"1.2 10 10 -1", "polarity '-1' is not 0 or 1"},
      {"1.2 10 10 1x", "polarity '1x' is not 0 or 1"},
      {"nan 10 10 1", "non-finite timestamp 'nan' in column t"},
      {"inf 10 10 1", "non-finite timestamp 'inf' in column t"},
      {"1.2.3 10 10 1", "invalid timestamp '1.2.3' in column t"},
      {"1.2 1.5 10 1", "invalid integer '1.5' in column x"},
      {"1.2 10 10 1 junk", "expected 4 columns (t x y p), got 5"},
      {"1.2 10 10", "expected 4 columns (t x y p), got 3"},
      {"1.2,10,10,1", "expected 4 columns (t x y p), got 1"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string p =
        writeRaw(d, "e" + std::to_string(k++) + ".txt", std::string("# c\n1.0 1 1 0\n") + c.bad_line + "\r\n1.3 1 1 1\n");
    EventReaderConfig cfg;
    cfg.width = 240;
    cfg.height = 180;
    expectParseError([&] { readAll(p, cfg); }, p, 3, c.needle);
  }
  expectParseError([&] { readAll(d + "/nope.txt"); }, d + "/nope.txt", 0, "cannot open file");
}

TEST(IoEvents, WriterRoundTripAndOverwriteGuard) {
  const std::string d = test::makeTempDir("io_ev");
  const std::vector<Event> ev = {{49006624000LL, 192, 13, -1}, {49006624000LL, 207, 13, 1},
                                 {49012157999LL, 151, 95, -1}};
  const std::string p = d + "/events.txt";
  writeEvents(p, ev);
  const auto back = readEvents(p);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].t_ns, 49012157999LL);
  EXPECT_EQ(back[0].polarity, -1);
  try {
    writeEvents(p, ev);
    FAIL() << "overwrote an existing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p + ": exists"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(writeEvents(p, {ev[0]}, true));
  EXPECT_EQ(readEvents(p).size(), 1u);
  EXPECT_THROW(writeEvents(d + "/bad.txt", {{2, 0, 0, 1}, {1, 0, 0, 1}}), std::invalid_argument);
  EXPECT_THROW(writeEvents(d + "/bad2.txt", {{2, 0, 0, 0}}), std::invalid_argument);
}

// ------------------------------------------------------------------------- imu / gt / images / calib

TEST(IoEcdImu, ReadsAndRoundTrips) {
  const std::string d = test::makeTempDir("io_imu");
  const std::string p = writeRaw(d, "imu.txt",
                                 "# t ax ay az gx gy gz\r\n1.0 0.1 0.2 9.81 1e-3 -2E-3 0\r\n\r\n"
                                 "1.001 0 0 9.8 0 0 0.5\r\n");
  const auto imu = readEcdImu(p);
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_EQ(imu[0].t_ns, 1000000000LL);
  EXPECT_EQ(imu[0].accel, Vec3(0.1, 0.2, 9.81));
  EXPECT_EQ(imu[0].gyro, Vec3(1e-3, -2e-3, 0));
  EXPECT_EQ(imu[1].t_ns, 1001000000LL);
  writeEcdImu(d + "/imu2.txt", imu);
  const auto back = readEcdImu(d + "/imu2.txt");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].gyro, imu[1].gyro);
  EXPECT_EQ(back[1].t_ns, imu[1].t_ns);
  EXPECT_THROW(writeEcdImu(d + "/imu2.txt", imu), std::runtime_error);
}

// check(name, text, line, needle): imu.txt `text` written as d/name is refused at `line` with a
// message containing `needle` (read with `repairs` when given).
auto imuErrorCheck(const std::string& d, io::ImuRepairs* repairs = nullptr) {
  return [d, repairs](const std::string& name, const std::string& text, long line, const char* needle) {
    const std::string p = writeRaw(d, name, text);
    expectParseError([&] { readEcdImu(p, repairs); }, p, line, needle);
  };
}

TEST(IoEcdImu, RejectsBadInput) {
  const std::string d = test::makeTempDir("io_imu");
  const std::string ok = "1.0 0 0 9.8 0 0 0\n";
  const auto check = imuErrorCheck(d);
  check("a.txt", ok + "1.0 0 0 9.8 0 0 0\n", 2, "is repeated");
  check("b.txt", ok + "0.9 0 0 9.8 0 0 0\n", 2, "smaller than the previous 1.000000000 s");
  check("c.txt", ok + "1.1 0 nan 9.8 0 0 0\n", 2, "non-finite value 'nan' in column ay");
  check("d.txt", ok + "1.1 0 0 9.8 0 0 -inf\n", 2, "non-finite value '-inf' in column gz");
  check("e.txt", ok + "1.1 0 0 9.8 0 0\n", 2, "expected 7 columns (t ax ay az gx gy gz), got 6");
  check("f.txt", ok + "1.1 0 0 9.8 0 0 0 x\n", 2, "got 8");
  check("g.txt", ok + "1.1 0 0 9.8 0", 2, "truncated last line");
  check("h.txt", ok + "1.1 0 0 9.8 0 0 0abc\n", 2, "invalid number '0abc' in column gz");
  expectParseError([&] { readEcdImu(d + "/none.txt"); }, d + "/none.txt", 0, "cannot open file");
}

TEST(IoEcdImu, WithRepairsDropsExactRepeatsAndReordersSwappedNeighboursCountingThem) {
  const std::string d = test::makeTempDir("io_imu_repair");
  const std::string p = writeRaw(d, "imu.txt",
                                 "# t ax ay az gx gy gz\n1.000 0 0 9.8 0 0 0\n1.001 0 0 9.8 0 0 1\n"
                                 "1.001 0 0 9.8 0 0 1\n1.003 0 0 9.8 0 0 3\n1.002 0 0 9.8 0 0 2\n"
                                 "1.004 0 0 9.8 0 0 4\n");
  io::ImuRepairs r;
  const auto imu = readEcdImu(p, &r);
  ASSERT_EQ(imu.size(), 5u);
  for (std::size_t i = 0; i < imu.size(); ++i) {
    EXPECT_EQ(imu[i].t_ns, 1000000000LL + 1000000LL * static_cast<long long>(i)) << i;
    EXPECT_EQ(imu[i].gyro.z(), static_cast<double>(i)) << i;
  }
  EXPECT_EQ(r.duplicates_dropped, 1u);
  EXPECT_EQ(r.pairs_reordered, 1u);
  EXPECT_EQ(r.first_line, 4);
  // Without a place to count them, the same file is refused at the repeat.
  expectParseError([&] { readEcdImu(p); }, p, 4, "is repeated");
  io::ImuRepairs none;
  EXPECT_EQ(readEcdImu(writeRaw(d, "clean.txt", "1.0 0 0 9.8 0 0 0\n1.1 0 0 9.8 0 0 0\n"), &none).size(), 2u);
  EXPECT_EQ(none.first_line, 0);
}

TEST(IoEcdImu, WithRepairsStillRefusesWhatIsNotALosslessRepair) {
  const std::string d = test::makeTempDir("io_imu_repair");
  const std::string a = "1.000 0 0 9.8 0 0 0\n1.001 0 0 9.8 0 0 1\n";
  io::ImuRepairs r;
  const auto check = imuErrorCheck(d, &r);
  // The same stamp with other values: which sample is true is unknown.
  check("a.txt", a + "1.001 0 0 9.8 0 0 7\n", 3, "is repeated");
  // Older than the sample before the previous one: not a swapped pair.
  check("b.txt", a + "1.002 0 0 9.8 0 0 2\n0.999 0 0 9.8 0 0 9\n", 4, "smaller than the previous");
  // Globally unsorted (two files concatenated).
  check("c.txt", a + "1.002 0 0 9.8 0 0 2\n" + a, 4, "smaller than the previous");
}

TEST(IoEcdGroundTruth, ReadsRenormalisesAndRejects) {
  const std::string d = test::makeTempDir("io_gt");
  const std::string p = writeRaw(d, "groundtruth.txt",
                                 "# t px py pz qx qy qz qw\r\n"
                                 "1.0 1 2 3 0 0 0 1.0001\r\n"
                                 "1.5 1 2 3 0 0 0.70710678 0.70710678\r\n");
  const auto gt = readEcdGroundTruth(p);
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_EQ(gt[0].T_w_b.translation(), Vec3(1, 2, 3));
  EXPECT_NEAR(gt[0].T_w_b.quat().norm(), 1.0, 1e-15);
  EXPECT_NEAR(gt[1].T_w_b.quat().z(), std::sqrt(0.5), 1e-8);
  writeEcdGroundTruth(d + "/gt2.txt", gt);
  const auto back = readEcdGroundTruth(d + "/gt2.txt");
  EXPECT_EQ(back[1].T_w_b.quat().coeffs(), gt[1].T_w_b.quat().coeffs());
  const std::string q = writeRaw(d, "bad.txt", "1.0 1 2 3 0 0 0 1\n2.0 1 2 3 0 0 0 2\n");
  expectParseError([&] { readEcdGroundTruth(q); }, q, 2, "quaternion norm 2 is not 1");
  const std::string r = writeRaw(d, "bad2.txt", "1.0 1 2 3 0 0 0 1\n2.0 1 2 3 0 0 0\n");
  expectParseError([&] { readEcdGroundTruth(r); }, r, 2, "expected 8 columns");
}

TEST(IoEcdImages, ChecksFilesExist) {
  const std::string d = test::makeTempDir("io_img");
  std::filesystem::create_directories(d + "/images");
  writeRaw(d, "images/frame_00000000.png", "x");
  const std::string p = writeRaw(d, "images.txt",
                                 "# t path\r\n1.0 images/frame_00000000.png\r\n"
                                 "1.05 images/frame_00000001.png\r\n");
  expectParseError([&] { readEcdImages(p); }, p, 3, "image 'images/frame_00000001.png' does not exist");
  const auto im = readEcdImages(p, false);
  ASSERT_EQ(im.size(), 2u);
  EXPECT_EQ(im[1].t_ns, 1050000000LL);
  EXPECT_EQ(im[1].path, "images/frame_00000001.png");
  writeEcdImages(d + "/images2.txt", {im[0]});
  EXPECT_EQ(readEcdImages(d + "/images2.txt").size(), 1u);
  EXPECT_THROW(writeEcdImages(d + "/images3.txt", {{0, "a b.png"}}), std::invalid_argument);
}

TEST(IoEcdCalib, ReadsFourEightNineValuesAndRejectsOthers) {
  const std::string d = test::makeTempDir("io_calib");
  const CameraModel c9 = readEcdCalib(writeRaw(d, "c9.txt", "200 199 132 110 -0.3 0.1 0.001 0.002 0.01\r\n"), 240, 180);
  EXPECT_EQ(c9.distortion, Distortion::RadTan);
  EXPECT_EQ(c9.dist[4], 0.01);
  EXPECT_EQ(c9.width, 240);
  const CameraModel c4 = readEcdCalib(writeRaw(d, "c4.txt", "# pinhole\n200 199 132 110\n"));
  EXPECT_EQ(c4.distortion, Distortion::None);
  EXPECT_EQ(c4.cy, 110);
  const CameraModel c8 = readEcdCalib(writeRaw(d, "c8.txt", "200 199 132 110 -0.3 0.1 0.001 0.002\n"));
  EXPECT_EQ(c8.dist[3], 0.002);
  EXPECT_EQ(c8.dist[4], 0.0);
  const std::string p5 = writeRaw(d, "c5.txt", "200 199 132 110 -0.3\n");
  expectParseError([&] { readEcdCalib(p5); }, p5, 1, "expected 4, 8 or 9 columns");
  const std::string p2 = writeRaw(d, "c2.txt", "200 199 132 110\n200 199 132 110\n");
  expectParseError([&] { readEcdCalib(p2); }, p2, 2, "single line");
  const std::string pn = writeRaw(d, "cn.txt", "200 nan 132 110\n");
  expectParseError([&] { readEcdCalib(pn); }, pn, 1, "non-finite value 'nan' in column fy");
  const std::string pe = writeRaw(d, "ce.txt", "# nothing\n");
  expectParseError([&] { readEcdCalib(pe); }, pe, 1, "no calibration values");
  writeEcdCalib(d + "/w.txt", c9);
  const CameraModel back = readEcdCalib(d + "/w.txt");
  EXPECT_EQ(back.dist, c9.dist);
  EXPECT_EQ(back.fx, c9.fx);
  CameraModel eq = c9;
  eq.distortion = Distortion::Equidistant;
  EXPECT_THROW(writeEcdCalib(d + "/w2.txt", eq), std::invalid_argument);
}

TEST(IoEcdCalib, RefusesAFileCutInsideItsLastNumber) {
  const std::string d = test::makeTempDir("io_calib");
  // "132.192071378" cut to "132.19": four valid-looking values, but no newline after them.
  const std::string p4 = writeRaw(d, "c4.txt", "199.09 198.83 132.19");
  expectParseError([&] { readEcdCalib(p4); }, p4, 1, "expected 4, 8 or 9 columns");
  const std::string cut = writeRaw(d, "cut.txt", "199.09 198.83 132.19 110.7");
  expectParseError([&] { readEcdCalib(cut, 240, 180); }, cut, 1,
                   "truncated last line (no newline at end of file): the calibration line must "
                   "end with a newline, else its last value '110.7' may be cut");
  // Nine values cut after the eighth still give a valid column count.
  const std::string p8 = writeRaw(d, "c8.txt", "200 199 132 110 -0.3 0.1 0.001 0.002");
  expectParseError([&] { readEcdCalib(p8); }, p8, 1, "truncated last line");
  const std::string half = writeRaw(d, "half.txt", "200 199 132 110.\n");
  EXPECT_EQ(readEcdCalib(half).cy, 110.0);  // "110." is a complete number
  const std::string junk = writeRaw(d, "junk.txt", "200 199 132 1.1e\n");
  expectParseError([&] { readEcdCalib(junk); }, junk, 1, "invalid number '1.1e' in column cy");
}

TEST(IoEvents, AnEmptyFileIsAnErrorNamingIt) {
  const std::string d = test::makeTempDir("io_ev");
  const std::string empty = writeRaw(d, "events.txt", "");
  expectParseError([&] { readAll(empty); }, empty, 0, "empty file (no events; expected lines 't x y p')");
  const std::string comments = writeRaw(d, "c.txt", "# t x y p\n\n");
  expectParseError([&] { readAll(comments); }, comments, 0, "no events in 2 lines of comments and blanks");
  EventReaderConfig cfg;
  cfg.allow_empty = true;
  EXPECT_TRUE(readAll(empty, cfg).empty());
}

TEST(IoEvents, ATimestampWithTwentyIntegerDigitsIsRefusedWithoutOverflow) {
  // The fast path once accumulated all the digits before checking their count (signed
  // overflow, reported by UBSan); now it stops after nine and the slow path refuses it.
  const std::string d = test::makeTempDir("io_ev");
  const std::string p = writeRaw(d, "events.txt", "33333333333333333333.5 1 1 1\n");
  expectParseError([&] { readAll(p); }, p, 1, "invalid timestamp '33333333333333333333.5' in column t");
  const std::string ok = writeRaw(d, "ok.txt", "999999999.999999999 65535 65535 1\n");
  const auto ev = readAll(ok);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].t_ns, 999999999999999999);
  EXPECT_EQ(ev[0].x, 65535);
}

TEST(IoEcdWriters, RefuseANonFiniteSampleNamingItsTime) {
  const std::string d = test::makeTempDir("io_w");
  std::vector<ImuSample> imu(2);
  imu[0].t_ns = 1'000'000'000;
  imu[1].t_ns = 1'001'000'000;
  imu[1].accel.x() = std::nan("");
  try {
    writeEcdImu(d + "/imu.txt", imu);
    ADD_FAILURE() << "NaN written";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("IMU sample at t = 1.001000000 s is not finite"),
              std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(d + "/imu.txt"));
  std::vector<StampedPose> gt(1);
  gt[0].t_ns = 2'000'000'000;
  gt[0].T_w_b = SE3d(Eigen::Quaterniond::Identity(), Vec3(0, std::numeric_limits<double>::infinity(), 0));
  EXPECT_THROW(writeEcdGroundTruth(d + "/gt.txt", gt), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(d + "/gt.txt"));
}

TEST(IoEcdExtras, GroundTruthFullAndLandmarksRoundTrip) {
  const std::string d = test::makeTempDir("io_extra");
  GroundTruthState g;
  g.state.t_ns = 123456789012LL;
  g.state.T_w_b = SE3d(SO3d::exp(Vec3(0.1, -0.2, 0.3)), Vec3(1, 2, 3));
  g.state.v_w = Vec3(0.5, 0.25, -1);
  g.omega_b = Vec3(0.01, 0.02, 0.03);
  g.state.b_a = Vec3(0.1, 0.2, 0.3);
  g.state.b_g = Vec3(-1e-3, 2e-3, 3e-4);
  GroundTruthState g2 = g;
  g2.state.t_ns += 5000000;
  writeGroundTruthFull(d + "/groundtruth_full.txt", {g, g2});
  const auto back = readGroundTruthFull(d + "/groundtruth_full.txt");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].state.t_ns, g2.state.t_ns);
  EXPECT_EQ(back[0].state.v_w, g.state.v_w);
  EXPECT_EQ(back[0].omega_b, g.omega_b);
  EXPECT_EQ(back[0].state.b_g, g.state.b_g);
  EXPECT_LT((back[0].state.T_w_b.quat().coeffs() - g.state.T_w_b.quat().coeffs()).norm(), 1e-15);
  writeLandmarks(d + "/landmarks.txt", {{0, Vec3(1, 2, 3)}, {7, Vec3(-1, 0.5, 2)}});
  const auto lm = readLandmarks(d + "/landmarks.txt");
  ASSERT_EQ(lm.size(), 2u);
  EXPECT_EQ(lm[1].id, 7);
  EXPECT_EQ(lm[1].p_w, Vec3(-1, 0.5, 2));
  const std::string bad = writeRaw(d, "lm.txt", "# id x y z\n-3 1 2 3\n");
  expectParseError([&] { readLandmarks(bad); }, bad, 2, "landmark id must be >= 0");
}

TEST(IoEcdFolder, FindsFilesAndCamera) {
  const std::string d = test::makeTempDir("io_folder");
  EXPECT_THROW(findEcdFolder(d), std::runtime_error);
  writeRaw(d, "events.txt", "1.0 1 1 1\n");
  writeRaw(d, "calib.txt", "200 199 132 110 -0.3 0.1 0.001 0.002 0\n");
  const EcdFolder f = findEcdFolder(d);
  EXPECT_FALSE(f.events.empty());
  EXPECT_FALSE(f.calib.empty());
  EXPECT_TRUE(f.imu.empty());
  const auto cam = loadEcdCamera(f, 240, 180);
  ASSERT_TRUE(cam.has_value());
  EXPECT_EQ(cam->camera.width, 240);
  EXPECT_EQ(cam->camera.fx, 200);
}

TEST(IoEcdFolder, ListingAFolderNeedsNoEventsTxt) {
  const std::string d = test::makeTempDir("io_folder_list");
  writeRaw(d, "imu.txt", "1.0 0 0 9.81 0 0 0\n");
  writeRaw(d, "camera.yaml", "cam0: {}\n");
  const EcdFolder f = listEcdFolder(d);
  EXPECT_EQ(f.root, d);
  EXPECT_TRUE(f.events.empty());
  EXPECT_EQ(f.imu, d + "/imu.txt");
  EXPECT_EQ(f.camera_yaml, d + "/camera.yaml");
  EXPECT_THROW(findEcdFolder(d), std::runtime_error);  // the check is findEcdFolder's
  EXPECT_THROW(listEcdFolder(d + "/imu.txt"), std::runtime_error);
}

}  // namespace
}  // namespace gpeio::io

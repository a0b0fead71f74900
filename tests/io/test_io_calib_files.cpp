// The committed calibration files (estimator/core/calib/) and --calib's override of a
// dataset's calibration (applyCalibrationFiles).
#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <sstream>

#include "gpeio/core/io/kalibr.h"
#include "io_test_util.h"
#include "test_support.h"

namespace gpeio {
namespace {

using test::expectParseError;
using test::writeRaw;
using namespace io;

std::string calibPath(const std::string& name) {
  return test::sourceDir() + "/estimator/core/calib/" + name;
}

std::string fileText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The file's values exactly: accel noise, accel walk, gyro noise, gyro walk, rate.
void expectNoise(const ImuNoise& n, const std::array<double, 5>& v) {
  EXPECT_EQ(n.accel_noise_density, v[0]);
  EXPECT_EQ(n.accel_random_walk, v[1]);
  EXPECT_EQ(n.gyro_noise_density, v[2]);
  EXPECT_EQ(n.gyro_random_walk, v[3]);
  EXPECT_EQ(n.rate_hz, v[4]);
}

TEST(CalibFiles, EcdDavis240cLoadsWithTheUltimateSlamCameraAndExtrinsics) {
  const CameraImuCalib c = readKalibrCamchain(calibPath("ecd_davis240c.yaml"));
  EXPECT_EQ(c.camera.width, 240);
  EXPECT_EQ(c.camera.height, 180);
  EXPECT_EQ(c.camera.distortion, Distortion::RadTan);
  EXPECT_EQ(c.camera.fx, 199.37143467278824);
  EXPECT_EQ(c.camera.cy, 113.99216995027632);
  EXPECT_EQ(c.camera.dist[0], -0.38289915571515265);
  EXPECT_EQ(c.camera.dist[4], 0.0);
  // T_cam_imu inverted back gives the source's T_B_C (camera -> body), 3.4 cm along z.
  EXPECT_LT((c.T_b_c.translation() - Vec3(0.00674696422488, 0.0007279224709, 0.0342573613538)).norm(),
            1e-9);
  EXPECT_NEAR(c.T_b_c.rotationMatrix()(0, 1), -0.0122374970355, 1e-9);
}

TEST(CalibFiles, EcdDavis240cEqualsTheSharedDavisIjrr17File) {
  GPEIO_REQUIRE_SHARED_DATA();
  const CameraImuCalib a = readKalibrCamchain(calibPath("ecd_davis240c.yaml"));
  const CameraImuCalib b =
      readKalibrCamchain(test::sharedDataPath("ecd/calibration/DAVIS-IJRR17.yaml"));
  EXPECT_EQ(a.camera.fx, b.camera.fx);
  EXPECT_EQ(a.camera.fy, b.camera.fy);
  EXPECT_EQ(a.camera.cx, b.camera.cx);
  EXPECT_EQ(a.camera.cy, b.camera.cy);
  EXPECT_EQ(a.camera.dist, b.camera.dist);
  EXPECT_EQ(a.camera.width, b.camera.width);
  EXPECT_LT((a.T_b_c.matrix() - b.T_b_c.matrix()).norm(), 1e-9);
  const ImuNoise n = readKalibrImu(calibPath("ecd_davis240c_imu.yaml"));
  const ImuNoise m = readKalibrImu(test::sharedDataPath("ecd/calibration/davis_mpu6150.yaml"));
  EXPECT_EQ(n.accel_noise_density, m.accel_noise_density);
  EXPECT_EQ(n.accel_random_walk, m.accel_random_walk);
  EXPECT_EQ(n.gyro_noise_density, m.gyro_noise_density);
  EXPECT_EQ(n.gyro_random_walk, m.gyro_random_walk);
  EXPECT_EQ(n.rate_hz, m.rate_hz);
}

TEST(CalibFiles, EcdDavis240cImuNoiseLoads) {
  expectNoise(readKalibrImu(calibPath("ecd_davis240c_imu.yaml")), {0.1, 0.002, 0.05, 4e-6, 1000.0});
}

TEST(CalibFiles, EcdDavis240cEkltVioLoadsWithTheEcdIntrinsicsAndUltimateSlamsExtrinsics) {
  const CameraImuCalib c = readKalibrCamchain(calibPath("ecd_davis240c_eklt_vio.yaml"));
  const CameraImuCalib us = readKalibrCamchain(calibPath("ecd_davis240c.yaml"));
  EXPECT_EQ(c.camera.width, 240);
  EXPECT_NEAR(c.camera.fx, 199.092366542, 1e-6);  // the ECD calib.txt's (its header)
  EXPECT_NEAR(c.camera.cy, 110.712660011, 1e-6);
  EXPECT_EQ(c.camera.dist[0], -0.3684363117977873);
  EXPECT_EQ(c.time_shift_s, 0.0027626144716691903);
  // EKLT-VIO's own rotation is Ultimate SLAM's inverted; the file carries Ultimate SLAM's
  // transform (the file's header).
  EXPECT_LT((c.T_b_c.matrix() - us.T_b_c.matrix()).norm(), 1e-12);
  expectNoise(readKalibrImu(calibPath("ecd_davis240c_eklt_vio_imu.yaml")),
              {0.004316, 0.0004316, 0.0002, 2e-5, 1000.0});
}

// The chosen convention: T_b_c (Ultimate SLAM's T_B_C, ze's reading) takes camera points to the
// body and its rotation is the matrix as DAVIS-IJRR17.yaml gives it, row-major; EKLT-VIO's
// cam1_q_ic ([w x y z], Hamilton) is the conjugate of that rotation's quaternion, which is why
// its copy was corrected.
TEST(CalibFiles, EcdDavis240cTbcIsUltimateSlamsCameraToBodyAndEkltVioHasItsConjugate) {
  const CameraImuCalib us = readKalibrCamchain(calibPath("ecd_davis240c.yaml"));
  const Mat3 R_source = (Mat3() << 0.999905117246, -0.0122374970355, 0.00632456886338,
                         0.0121780171243, 0.999882045134, 0.00935904469797,
                         -0.00643835413146, -0.00928113597812, 0.99993620202).finished();
  EXPECT_LT((us.T_b_c.rotationMatrix() - R_source).norm(), 1e-9);
  // The camera's origin in the body frame: 3.4 cm along the body's z axis.
  EXPECT_LT((us.T_b_c * Vec3::Zero() - Vec3(0.00674696422488, 0.0007279224709, 0.0342573613538)).norm(),
            1e-9);
  const Eigen::Quaterniond q_b_c(us.T_b_c.rotationMatrix());
  const Eigen::Quaterniond q_ic_eklt(0.999965419952174, 0.004660206319180, -0.003190841088148,
                                     -0.006104089619662);
  EXPECT_LT(q_b_c.angularDistance(q_ic_eklt.conjugate()), 1e-9);
  EXPECT_NEAR(q_b_c.angularDistance(q_ic_eklt) * 180 / M_PI, 1.91, 0.01);
}

TEST(CalibFiles, MvsecIndoorFlyingLeftLoadsAsEquidistantWithoutExtrinsics) {
  const std::string p = calibPath("mvsec_indoor_flying_left.yaml");
  const CameraImuCalib c = readKalibrCamchain(p, 0, false);
  EXPECT_EQ(c.camera.width, 346);
  EXPECT_EQ(c.camera.height, 260);
  EXPECT_EQ(c.camera.distortion, Distortion::Equidistant);
  EXPECT_EQ(c.camera.fx, 226.38018519795807);
  EXPECT_EQ(c.camera.dist[3], 0.021500973881459395);
  // The file does not claim a T_cam_imu it does not have.
  EXPECT_THROW(readKalibrCamchain(p), ParseError);
}

TEST(CalibFiles, ACutFileNamesTheLineWhereItBreaks) {
  const std::string d = test::makeTempDir("calib_files");
  const std::string text = fileText(calibPath("ecd_davis240c.yaml"));
  // Cut inside the second row of T_cam_imu: an unclosed flow sequence.
  const auto row2 = text.find("  - [-0.0122374970355");
  ASSERT_NE(row2, std::string::npos);
  const std::string cut = writeRaw(d, "cut.yaml", text.substr(0, row2 + 20));
  long line = 1;
  for (std::size_t i = 0; i < row2; ++i) line += text[i] == '\n';
  try {
    readKalibrCamchain(cut);
    ADD_FAILURE() << "a cut file was read";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), cut);
    EXPECT_GE(e.line(), line) << e.what();
    EXPECT_NE(e.message().find("YAML syntax error"), std::string::npos) << e.what();
  }
}

TEST(CalibFiles, AMalformedKeyIsNamedWithItsLine) {
  const std::string d = test::makeTempDir("calib_files");
  std::string text = fileText(calibPath("ecd_davis240c.yaml"));
  const std::string key = "  intrinsics: [199.37143467278824, ";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  long line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  text.insert(at + key.size(), "fast, ");
  const std::string bad = writeRaw(d, "bad.yaml", text);
  try {
    readKalibrCamchain(bad);
    ADD_FAILURE() << "a malformed intrinsics list was read";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), bad);
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.message().find("intrinsics"), std::string::npos) << e.what();
  }
}

DatasetCalibration calibTxtOnly() {
  DatasetCalibration c;
  c.has_camera = true;
  c.camera_imu.camera.fx = c.camera_imu.camera.fy = 300;
  c.camera_imu.camera.cx = 120;
  c.camera_imu.camera.cy = 90;
  return c;
}

TEST(CalibOverride, CalibGivesCameraAndTbcAndSaysSo) {
  DatasetCalibration c = calibTxtOnly();
  const std::string cam = calibPath("ecd_davis240c.yaml"), imu = calibPath("ecd_davis240c_imu.yaml");
  const std::string msg = applyCalibrationFiles(c, "DS", {cam, imu});
  EXPECT_TRUE(c.extrinsics_known);
  EXPECT_TRUE(c.imu_noise_known);
  EXPECT_EQ(c.camera_imu.camera.fx, 199.37143467278824);
  EXPECT_NEAR(c.camera_imu.T_b_c.translation().z(), 0.0342573613538, 1e-9);
  EXPECT_EQ(c.imu_noise.gyro_noise_density, 0.05);
  EXPECT_NE(msg.find("camera: " + cam + " (--calib, cam0)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("T_b_c: " + cam + " (--calib)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("IMU noise: " + imu + " (--imu-calib)"), std::string::npos) << msg;
}

TEST(CalibOverride, ACamchainWithoutTCamImuKeepsTheDatasetsTbc) {
  DatasetCalibration c = calibTxtOnly();
  const std::string msg = applyCalibrationFiles(c, "DS", {calibPath("mvsec_indoor_flying_left.yaml"), ""});
  EXPECT_EQ(c.camera_imu.camera.distortion, Distortion::Equidistant);
  EXPECT_FALSE(c.extrinsics_known);
  EXPECT_FALSE(c.imu_noise_known);
  EXPECT_NE(msg.find("T_b_c: identity (neither --calib nor the dataset gives it)"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("IMU noise: the default DAVIS densities"), std::string::npos) << msg;
  DatasetCalibration known = calibTxtOnly();
  known.extrinsics_known = true;
  known.camera_imu.T_b_c = SE3d(SO3d(), Vec3(0, 0, 0.5));
  EXPECT_NE(applyCalibrationFiles(known, "DS", {calibPath("mvsec_indoor_flying_left.yaml"), ""})
                .find("T_b_c: the dataset (DS)"),
            std::string::npos);
  EXPECT_EQ(known.camera_imu.T_b_c.translation().z(), 0.5);
}

TEST(CalibOverride, NoiseKeysInsideTheCamchainAreUsed) {
  const std::string d = test::makeTempDir("calib_files");
  const std::string p =
      writeRaw(d, "both.yaml", fileText(calibPath("ecd_davis240c.yaml")) +
                                   "imu0:\n  accelerometer_noise_density: 0.2\n"
                                   "  accelerometer_random_walk: 0.003\n  gyroscope_noise_density: 0.06\n"
                                   "  gyroscope_random_walk: 5.0e-06\n  update_rate: 800.0\n");
  DatasetCalibration c = calibTxtOnly();
  const std::string msg = applyCalibrationFiles(c, "DS", {p, ""});
  EXPECT_TRUE(c.imu_noise_known);
  EXPECT_EQ(c.imu_noise.rate_hz, 800.0);
  EXPECT_NE(msg.find("IMU noise: " + p + " (--calib)"), std::string::npos) << msg;
}

DatasetCalibration withExtrinsics() {
  DatasetCalibration c = calibTxtOnly();
  c.camera_imu.camera.width = 346;
  c.camera_imu.camera.height = 260;
  c.extrinsics_known = true;
  c.camera_imu.T_b_c = SE3d(SO3d::exp(Vec3(0, 0, 0.1)), Vec3(0.01, 0.02, 0.5));
  c.camera_imu.time_shift_s = 0.003;
  return c;
}

TEST(CalibOverride, ACalibTxtGivenToARecordingWithTbcKeepsTheRecordingsTbc) {
  const std::string d = test::makeTempDir("calib_files_txt");
  const std::string txt = writeRaw(d, "calib.txt", "310 311 170.5 130.5 -0.1 0.01 0 0 0\n");
  DatasetCalibration c = withExtrinsics();
  const std::string msg = applyCalibrationFiles(c, "DS", {txt, ""});
  EXPECT_EQ(c.camera_imu.camera.fx, 310);
  EXPECT_EQ(c.camera_imu.camera.distortion, Distortion::RadTan);
  EXPECT_EQ(c.camera_imu.camera.width, 346);  // the recording's size: calib.txt has none
  EXPECT_TRUE(c.extrinsics_known);
  EXPECT_EQ(c.camera_imu.T_b_c.translation().z(), 0.5);
  EXPECT_NEAR(c.camera_imu.T_b_c.so3().log().z(), 0.1, 1e-12);
  EXPECT_EQ(c.camera_imu.time_shift_s, 0.003);
  EXPECT_NE(msg.find("camera: " + txt + " (--calib, ECD calib.txt)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("T_b_c: the dataset (DS)"), std::string::npos) << msg;
}

TEST(CalibOverride, CalibrationFromFileFollowsTheSameRuleForACalibTxt) {
  const std::string d = test::makeTempDir("calib_files_txt_base");
  const std::string txt = writeRaw(d, "calib.txt", "310 311 170.5 130.5\n");
  const DatasetCalibration c = calibrationFromFile(txt, withExtrinsics());
  EXPECT_EQ(c.camera_imu.camera.fy, 311);
  EXPECT_TRUE(c.extrinsics_known);
  EXPECT_EQ(c.camera_imu.T_b_c.translation().y(), 0.02);
}

TEST(CalibOverride, AYamlWithTCamImuReplacesTheRecordingsTbc) {
  DatasetCalibration c = withExtrinsics();
  const DatasetCalibration f = calibrationFromFile(calibPath("ecd_davis240c.yaml"), c);
  EXPECT_TRUE(f.extrinsics_known);
  EXPECT_NEAR(f.camera_imu.T_b_c.translation().z(), 0.0342573613538, 1e-9);
  EXPECT_EQ(f.camera_imu.camera.width, 240);
}

TEST(CalibOverride, KalibrYamlIsTheYamlExtensionInAnyCase) {
  EXPECT_TRUE(isKalibrYaml("a/camchain.yaml"));
  EXPECT_TRUE(isKalibrYaml("B.YML"));
  EXPECT_FALSE(isKalibrYaml("calib.txt"));
  EXPECT_FALSE(isKalibrYaml("yaml"));
}

TEST(CalibOverride, AMissingCalibFileIsNamed) {
  DatasetCalibration c = calibTxtOnly();
  expectParseError([&] { applyCalibrationFiles(c, "DS", {"/nonexistent/calib.yaml", ""}); },
                   "/nonexistent/calib.yaml", 0, "cannot open");
}

}  // namespace
}  // namespace gpeio

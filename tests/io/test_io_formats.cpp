// EuRoC, Kalibr, TUM/CSV trajectories, feature tracks and format detection.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "gpeio/core/io/detect.h"
#include "gpeio/core/io/euroc.h"
#include "gpeio/core/io/kalibr.h"
#include "gpeio/core/io/tracks.h"
#include "gpeio/core/io/tum.h"
#include "io_test_util.h"
#include "test_support.h"

namespace gpeio::io {
namespace {

using test::expectParseError;
using test::writeRaw;

TEST(IoEuroc, ImuAndGroundTruthCsv) {
  const std::string d = test::makeTempDir("io_euroc");
  const std::string imu_p = writeRaw(d, "imu.csv",
                                     "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\r\n"
                                     "1403715523912140000,-0.0006981317,0.0195476876,0.0767944871,9.218251,0.3023717083,-3.1544724167\r\n"
                                     "1403715523917140000, 0, 0, 0, 1e1, 0, 0\r\n");
  const auto imu = readEurocImu(imu_p);
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_EQ(imu[0].t_ns, 1403715523912140000LL);
  EXPECT_EQ(imu[0].gyro, Vec3(-0.0006981317, 0.0195476876, 0.0767944871));
  EXPECT_EQ(imu[0].accel, Vec3(9.218251, 0.3023717083, -3.1544724167));
  EXPECT_EQ(imu[1].accel.x(), 10.0);
  writeEurocImu(d + "/imu2.csv", imu);
  EXPECT_EQ(readEurocImu(d + "/imu2.csv")[0].accel, imu[0].accel);

  const std::string gt_p = writeRaw(
      d, "gt.csv",
      "#timestamp, p_x, p_y, p_z, q_w, q_x, q_y, q_z, v_x, v_y, v_z, bw_x, bw_y, bw_z, ba_x, ba_y, ba_z\n"
      "1403715524907143168,0.515356,1.996773,0.971104,0.161996,0.789985,-0.205376,0.554528,-0.002276,"
      "-0.009616,-0.005214,-0.002153,0.020744,0.075806,-0.013337,0.103464,0.093086\n");
  const auto gt = readEurocGroundTruth(gt_p);
  ASSERT_EQ(gt.size(), 1u);
  EXPECT_EQ(gt[0].T_w_b.translation(), Vec3(0.515356, 1.996773, 0.971104));
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.161996, 0.789985, -0.205376, 0.554528).normalized();
  EXPECT_LT((gt[0].T_w_b.quat().coeffs() - q.coeffs()).norm(), 1e-15);  // w first in the file
  EXPECT_EQ(gt[0].v_w, Vec3(-0.002276, -0.009616, -0.005214));
  EXPECT_EQ(gt[0].b_g, Vec3(-0.002153, 0.020744, 0.075806));
  EXPECT_EQ(gt[0].b_a, Vec3(-0.013337, 0.103464, 0.093086));
  writeEurocGroundTruth(d + "/gt2.csv", gt);
  EXPECT_EQ(readEurocGroundTruth(d + "/gt2.csv")[0].b_a, gt[0].b_a);
}

TEST(IoEuroc, RejectsBadCsv) {
  const std::string d = test::makeTempDir("io_euroc");
  const std::string row = "1000,0,0,0,0,0,9.8\n";
  auto check = [&](const std::string& n, const std::string& text, long line, const char* needle) {
    const std::string p = writeRaw(d, n, "#h\n" + row + text);
    expectParseError([&] { readEurocImu(p); }, p, line, needle);
  };
  check("a.csv", "999,0,0,0,0,0,9.8\n", 3, "smaller than the previous");
  check("b.csv", "2000,0,0,0,0,0\n", 3, "expected 7 columns");
  check("c.csv", "2000,0,0,0,0,0,9.8,\n", 3, "got 8");
  check("d.csv", "2000.5,0,0,0,0,0,9.8\n", 3, "invalid integer '2000.5' in column timestamp");
  check("e.csv", "2000,0,NaN,0,0,0,9.8\n", 3, "non-finite value 'NaN' in column w_y");
  check("f.csv", "2000,0,0,0,0,0,9.8 junk\n", 3, "invalid number '9.8 junk' in column a_z");
  check("g.csv", "2000,0,0,0", 3, "truncated last line");
  expectParseError([&] { readEurocGroundTruth(d + "/x.csv"); }, d + "/x.csv", 0, "cannot open");
}

TEST(IoEuroc, SensorYamlAndFolder) {
  const std::string d = test::makeTempDir("io_euroc");
  std::filesystem::create_directories(d + "/mav0/imu0");
  std::filesystem::create_directories(d + "/mav0/cam0");
  writeRaw(d, "mav0/imu0/data.csv", "#h\n1,0,0,0,0,0,9.8\n");
  const std::string cam_yaml = writeRaw(d, "mav0/cam0/sensor.yaml",
                                        "%YAML:1.0\nsensor_type: camera\ncomment: VI-Sensor cam0\n"
                                        "T_BS:\n  cols: 4\n  rows: 4\n  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,\n"
                                        "         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,\n"
                                        "        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,\n"
                                        "         0.0, 0.0, 0.0, 1.0]\n"
                                        "rate_hz: 20\nresolution: [752, 480]\ncamera_model: pinhole\n"
                                        "intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
                                        "distortion_model: radial-tangential\n"
                                        "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n");
  const EurocSensor s = readEurocSensorYaml(cam_yaml);
  EXPECT_TRUE(s.is_camera);
  EXPECT_EQ(s.rate_hz, 20);
  EXPECT_EQ(s.camera.width, 752);
  EXPECT_EQ(s.camera.fx, 458.654);
  EXPECT_EQ(s.camera.distortion, Distortion::RadTan);
  EXPECT_EQ(s.camera.dist[3], 1.76187114e-05);
  EXPECT_NEAR(s.T_b_s.translation().y(), -0.064676986768, 1e-15);
  const EurocFolder f = findEurocFolder(d);
  EXPECT_EQ(f.mav0, d + "/mav0");
  EXPECT_FALSE(f.imu_csv.empty());
  ASSERT_EQ(f.camera_dirs.size(), 1u);
  EXPECT_EQ(findEurocFolder(d + "/mav0").imu_csv, f.imu_csv);
  EXPECT_THROW(findEurocFolder(d + "/mav0/cam0"), std::runtime_error);
  const std::string bad = writeRaw(d, "bad.yaml", "sensor_type: camera\nresolution: [752, 480]\nintrinsics: [1, 2, 3]\n");
  expectParseError([&] { readEurocSensorYaml(bad); }, bad, 3, "'intrinsics' must hold 4 values, has 3");
}

CameraImuCalib sampleCalib(Distortion d) {
  CameraImuCalib c;
  c.camera.width = 240;
  c.camera.height = 180;
  c.camera.fx = 199.092366542;
  c.camera.fy = 198.82882047;
  c.camera.cx = 132.192071378;
  c.camera.cy = 110.712660011;
  c.camera.distortion = d;
  if (d == Distortion::RadTan) c.camera.dist = {-0.368436311798, 0.150947243557, -0.000296130534385, -0.000759431726241, 0};
  if (d == Distortion::Equidistant) c.camera.dist = {-0.0136, 0.0123, -0.0142, 0.0043, 0};
  c.T_b_c = SE3d(SO3d::exp(Vec3(0.01, -0.02, 1.5)), Vec3(0.0067, 0.0007, 0.034));
  c.time_shift_s = -0.00123;
  return c;
}

TEST(IoKalibr, CamchainRoundTripBothModels) {
  const std::string d = test::makeTempDir("io_kalibr");
  for (Distortion dm : {Distortion::RadTan, Distortion::Equidistant, Distortion::None}) {
    const CameraImuCalib c = sampleCalib(dm);
    const std::string p = d + "/camchain_" + distortionName(dm) + ".yaml";
    writeKalibrCamchain(p, c);
    const CameraImuCalib b = readKalibrCamchain(p);
    EXPECT_EQ(b.camera.distortion, dm);
    EXPECT_EQ(b.camera.width, 240);
    EXPECT_EQ(b.camera.height, 180);
    EXPECT_EQ(b.camera.fx, c.camera.fx);
    EXPECT_EQ(b.camera.cy, c.camera.cy);
    EXPECT_EQ(b.camera.dist, c.camera.dist);
    EXPECT_EQ(b.time_shift_s, c.time_shift_s);
    EXPECT_LT((b.T_b_c.matrix() - c.T_b_c.matrix()).norm(), 1e-12);  // T_cam_imu inverted back
    EXPECT_EQ(countKalibrCameras(p), 1);
    EXPECT_THROW(writeKalibrCamchain(p, c), std::runtime_error);
  }
}

TEST(IoKalibr, CamchainErrorsNameTheLine) {
  const std::string d = test::makeTempDir("io_kalibr");
  const std::string base =
      "cam0:\n  camera_model: pinhole\n  intrinsics: [200, 199, 132, 110]\n"
      "  distortion_model: radtan\n  distortion_coeffs: [-0.3, 0.1, 0, 0]\n  resolution: [240, 180]\n";
  const std::string p1 = writeRaw(d, "a.yaml", base);
  expectParseError([&] { readKalibrCamchain(p1); }, p1, 2, "missing key 'T_cam_imu'");
  EXPECT_EQ(readKalibrCamchain(p1, 0, false).T_b_c.translation(), Vec3::Zero());
  const std::string p2 = writeRaw(d, "b.yaml", "cam0:\n  camera_model: pinhole\n  intrinsics: [200, 199, 132, 110]\n"
                                               "  distortion_model: fov\n  resolution: [240, 180]\n");
  expectParseError([&] { readKalibrCamchain(p2, 0, false); }, p2, 4, "unknown distortion model 'fov'");
  const std::string p3 = writeRaw(d, "c.yaml", base + "  T_cam_imu:\n  - [1, 0, 0, 0]\n  - [0, 2, 0, 0]\n  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n");
  expectParseError([&] { readKalibrCamchain(p3); }, p3, 8, "'T_cam_imu' rotation is not orthonormal");
  const std::string p4 = writeRaw(d, "d.yaml", "cam0:\n  intrinsics: [200, 199, 132, nan]\n  resolution: [240, 180]\n");
  expectParseError([&] { readKalibrCamchain(p4, 0, false); }, p4, 2, "non-finite number 'nan'");
  const std::string p5 = writeRaw(d, "e.yaml", "cam0: [unclosed\n");
  EXPECT_THROW(readKalibrCamchain(p5), ParseError);
  expectParseError([&] { readKalibrCamchain(p1, 1); }, p1, 1, "missing key 'cam1'");
  expectParseError([&] { readKalibrCamchain(d + "/none.yaml"); }, d + "/none.yaml", 0, "cannot open");
}

TEST(IoKalibr, NCameraLayout) {
  const std::string d = test::makeTempDir("io_kalibr");
  const std::string p = writeRaw(d, "ncam.yaml",
                                 "label: x\ncameras:\n- camera:\n    image_height: 180\n    image_width: 240\n"
                                 "    type: pinhole\n    intrinsics:\n      cols: 1\n      rows: 4\n      data: [199.3, 199.7, 133.7, 113.9]\n"
                                 "    distortion:\n      type: equidistant\n      parameters:\n        cols: 1\n        rows: 4\n"
                                 "        data: [0.1, 0.01, 0.001, 0.0001]\n"
                                 "  T_B_C:\n    cols: 4\n    rows: 4\n    data: [1, 0, 0, 0.1, 0, 1, 0, 0.2, 0, 0, 1, 0.3, 0, 0, 0, 1]\n");
  const CameraImuCalib c = readKalibrCamchain(p);
  EXPECT_EQ(c.camera.distortion, Distortion::Equidistant);
  EXPECT_EQ(c.camera.dist[3], 0.0001);
  EXPECT_EQ(c.camera.cx, 133.7);
  EXPECT_EQ(c.T_b_c.translation(), Vec3(0.1, 0.2, 0.3));  // T_B_C is camera -> body: no inverse
  expectParseError([&] { readKalibrCamchain(p, 1); }, p, 3, "camera index 1 not present (1 cameras)");
}

TEST(IoKalibr, ImuYaml) {
  const std::string d = test::makeTempDir("io_kalibr");
  ImuNoise n;
  n.accel_noise_density = 2e-3;
  n.accel_random_walk = 3e-3;
  n.gyro_noise_density = 1.6968e-4;
  n.gyro_random_walk = 1.9393e-5;
  n.rate_hz = 200;
  writeKalibrImu(d + "/imu.yaml", n);
  const ImuNoise b = readKalibrImu(d + "/imu.yaml");
  EXPECT_EQ(b.accel_noise_density, n.accel_noise_density);
  EXPECT_EQ(b.gyro_random_walk, n.gyro_random_walk);
  EXPECT_EQ(b.rate_hz, 200);
  const std::string nested = writeRaw(d, "chain.yaml",
                                      "%YAML:1.0\n\nimu0:\n  accelerometer_noise_density: 2.0e-3\n"
                                      "  accelerometer_random_walk: 3.0e-3\n  gyroscope_noise_density: 1.6968e-04\n"
                                      "  gyroscope_random_walk: 1.9393e-05\n  update_rate: 200.0\n");
  EXPECT_EQ(readKalibrImu(nested).gyro_noise_density, 1.6968e-4);
  const std::string missing = writeRaw(d, "m.yaml", "accelerometer_noise_density: 0.1\naccelerometer_random_walk: 0.002\n"
                                                    "gyroscope_noise_density: 0.05\nupdate_rate: 1000\n");
  expectParseError([&] { readKalibrImu(missing); }, missing, 1, "missing key 'gyroscope_random_walk'");
  const std::string neg = writeRaw(d, "n.yaml", "accelerometer_noise_density: -0.1\n");
  expectParseError([&] { readKalibrImu(neg); }, neg, 1, "'accelerometer_noise_density' must be positive");
}

TEST(IoTum, RoundTripKeepsNanoseconds) {
  const std::string d = test::makeTempDir("io_tum");
  std::vector<StampedPose> poses;
  for (int i = 0; i < 5; ++i) {
    StampedPose s;
    s.t_ns = 1403715523912140001LL + 4999999LL * i;
    s.T_w_b = SE3d(SO3d::exp(Vec3(0.1 * i, 0.2, -0.3)), Vec3(i, 0.5 * i, 1.0 / 3.0));
    poses.push_back(s);
  }
  writeTum(d + "/traj.txt", poses);
  const auto back = readTum(d + "/traj.txt");
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(back[i].t_ns, poses[i].t_ns);
    EXPECT_EQ(back[i].T_w_b.translation(), poses[i].T_w_b.translation());
    EXPECT_LT((back[i].T_w_b.quat().coeffs() - poses[i].T_w_b.quat().coeffs()).norm(), 1e-15);
  }
  writeCsvTrajectory(d + "/traj.csv", poses);
  const auto csv = readTrajectory(d + "/traj.csv");
  ASSERT_EQ(csv.size(), poses.size());
  EXPECT_EQ(csv[4].t_ns, poses[4].t_ns);
  EXPECT_EQ(readTrajectory(d + "/traj.txt")[3].t_ns, poses[3].t_ns);
  EXPECT_THROW(writeTum(d + "/traj.txt", poses), std::runtime_error);
  const std::string bad = writeRaw(d, "b.csv", "# timestamp, x, y, z, qx, qy, qz, qw\n0,1,2,3,0,0,0,1\n0,1,2,3,0,0,0,1\n");
  expectParseError([&] { readCsvTrajectory(bad); }, bad, 3, "is repeated");
  const std::string sec = writeRaw(d, "s.csv", "0.5,1,2,3,0,0,0,1\n");
  expectParseError([&] { readCsvTrajectory(sec); }, sec, 1, "invalid integer '0.5' in column timestamp");
}

TEST(IoTracks, RoundTripSortsAndUndistorts) {
  const std::string d = test::makeTempDir("io_tracks");
  const CameraModel cam = test::ecdDavis240();
  std::vector<FeatureObservation> obs(3);
  obs[0].t_ns = 2000; obs[0].feature_id = 1; obs[0].pixel = {10.25, 20.125};
  obs[1].t_ns = 1000; obs[1].feature_id = 2; obs[1].pixel = {100.1, 1.0 / 3.0};
  obs[2].t_ns = 2000; obs[2].feature_id = 0; obs[2].pixel = {239.4, 179.4};
  writeTracks(d + "/tracks.txt", obs);
  const auto back = readTracks(d + "/tracks.txt", &cam);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[0].feature_id, 2);  // sorted by time, stable for equal times
  EXPECT_EQ(back[1].feature_id, 1);
  EXPECT_EQ(back[2].feature_id, 0);
  EXPECT_EQ(back[0].pixel, obs[1].pixel);  // exact doubles
  EXPECT_LT((back[0].normalized - cam.undistortToNormalized(obs[1].pixel)).norm(), 1e-15);
  const auto raw = readTracks(d + "/tracks.txt");
  EXPECT_TRUE(std::isnan(raw[0].normalized.x()));
  obs[0].feature_id = -1;
  EXPECT_THROW(writeTracks(d + "/t2.txt", obs), std::invalid_argument);
}

TEST(IoTracks, RejectsBadFiles) {
  const std::string d = test::makeTempDir("io_tracks");
  const std::string h = "# gpeio tracks v1\r\n# comment\r\n";
  auto check = [&](const std::string& n, const std::string& text, long line, const char* needle) {
    const std::string p = writeRaw(d, n, text);
    expectParseError([&] { readTracks(p); }, p, line, needle);
  };
  check("a.txt", "# gpeio tracks v2\n1 0 1 1\n", 1, "first line must be '# gpeio tracks v1'");
  check("b.txt", "1 0 1 1\n", 1, "first line must be");
  check("c.txt", "", 1, "empty file");
  check("d.txt", h + "2 0 1 1\n1 0 1 1\n", 4, "smaller than the previous");
  check("e.txt", h + "2 -1 1 1\n", 3, "feature_id must be >= 0");
  check("f.txt", h + "2 0 1 nan\n", 3, "non-finite value 'nan' in column v");
  check("g.txt", h + "2 0 1\n", 3, "expected 4 columns (t_ns feature_id u v), got 3");
  check("h.txt", h + "2.5 0 1 1\n", 3, "invalid integer '2.5' in column t_ns");
  check("i.txt", h + "2 0 1 1\n3 0 1", 4, "truncated last line");
  const auto ok = readTracks(writeRaw(d, "ok.txt", h + "\r\n5 3 1.5e1 2\r\n5 4 1 2"));
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_EQ(ok[0].pixel.x(), 15.0);
}

TEST(IoTracks, TheDeclaredErrorModelRoundTripsAndIsAbsentFromOlderFiles) {
  const std::string d = test::makeTempDir("io_tracks_model");
  std::vector<FeatureObservation> obs(1);
  obs[0].t_ns = 5;
  obs[0].pixel = {1, 2};
  TrackErrorModel m;
  m.sigma_px = 0.27;
  m.corr_share = 0.6;
  m.corr_time_s = 0.125;
  writeTracks(d + "/with.txt", obs, false, &m);
  const auto back = readTrackErrorModel(d + "/with.txt");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->sigma_px, 0.27);
  EXPECT_EQ(back->corr_share, 0.6);
  EXPECT_EQ(back->corr_time_s, 0.125);
  TrackReader r(d + "/with.txt");
  FeatureObservation o;
  ASSERT_TRUE(r.next(o));
  ASSERT_TRUE(r.errorModel().has_value());
  EXPECT_EQ(r.errorModel()->corr_share, 0.6);
  writeTracks(d + "/without.txt", obs);
  EXPECT_FALSE(readTrackErrorModel(d + "/without.txt").has_value());
  m.corr_share = 1;  // a fully correlated error carries no information: refused
  EXPECT_THROW(writeTracks(d + "/bad.txt", obs, false, &m), std::invalid_argument);
}

TEST(IoTracks, AMalformedErrorModelIsRefusedNamingFileAndLine) {
  const std::string d = test::makeTempDir("io_tracks_model");
  const std::string h = "# gpeio tracks v1\n# t_ns feature_id u v\n";
  const std::string a = writeRaw(d, "a.txt", h + "# error model: sigma_px 0.3 corr_share 0.5\n1 0 1 1\n");
  expectParseError([&] { readTrackErrorModel(a); }, a, 3, "expected 6 columns");
  const std::string b = writeRaw(d, "b.txt", h + "# error model: sigma_px 0.3 corr_share 1.5 corr_time_s 0.2\n");
  expectParseError([&] { readTracks(b); }, b, 3, "error model out of range");
  const std::string c = writeRaw(d, "c.txt", h + "# error model: sigma 0.3 corr_share 0.5 corr_time_s 0.2\n");
  expectParseError([&] { readTrackErrorModel(c); }, c, 3, "error model must read");
}

TEST(IoTracks, RefusesAPixelOutsideTheImageNamingFileLineAndSize) {
  const std::string d = test::makeTempDir("io_tracks");
  const CameraModel cam = test::ecdDavis240();  // 240x180
  const std::string h = "# gpeio tracks v1\n";
  const std::string p = writeRaw(d, "far.txt", h + "1 0 10 20\n2 0 5000 20\n");
  expectParseError([&] { readTracks(p, &cam); }, p, 3,
                   "pixel (5000, 20) outside the 240x180 image (u must be in [-0.5, 239.5)");
  // Without a camera, the size given to requireInImage bounds the pixels (gpeio run --tracks).
  TrackReader r(p);
  r.requireInImage(240, 180);
  FeatureObservation o;
  ASSERT_TRUE(r.next(o));
  expectParseError([&] { r.next(o); }, p, 3, "outside the 240x180 image");
  const std::string q = writeRaw(d, "edge.txt", h + "1 0 -0.5 -0.5\n2 0 239.49 179.49\n3 0 10 179.5\n");
  expectParseError([&] { readTracks(q, &cam); }, q, 4, "pixel (10, 179.5) outside");
  EXPECT_EQ(readTracks(q).size(), 3u);  // no size known: not checked
}

TEST(IoTrajectories, RefuseAbsurdPositionsNamingFileAndLine) {
  const std::string d = test::makeTempDir("io_traj");
  const std::string tum = writeRaw(d, "t.txt", "1.0 0 0 0 0 0 0 1\n2.0 1e308 0 0 0 0 0 1\n");
  expectParseError([&] { readTum(tum); }, tum, 2,
                   "position (1e+308, 0, 0) m is out of range (each component must be within +-1e+09 m)");
  const std::string csv = writeRaw(d, "t.csv", "1,0,0,-2e9,0,0,0,1\n");
  expectParseError([&] { readCsvTrajectory(csv); }, csv, 1, "position (0, 0, -2e+09) m is out of range");
  const std::string eu = writeRaw(
      d, "gt.csv", "#h\n1403715524907143168,0.5,2,0.9,1,0,0,0,1e300,0,0,0,0,0,0,0,0\n");
  expectParseError([&] { readEurocGroundTruth(eu); }, eu, 2, "velocity (1e+300, 0, 0) m/s is out of range");
  const std::string imu = writeRaw(d, "imu.csv", "#h\n1403715523912140000,0,0,0,9.8,1e7,0\n");
  expectParseError([&] { readEurocImu(imu); }, imu, 2, "accel (9.8, 1e+07, 0) m/s^2 is out of range");
}

TEST(IoDetect, RecognisesFormats) {
  const std::string d = test::makeTempDir("io_detect");
  EXPECT_THROW(detectFormat(d + "/missing"), std::runtime_error);
  EXPECT_EQ(detectFormat(d), FileFormat::Unknown);
  writeRaw(d, "events.txt", "1.0 1 1 1\n");
  EXPECT_EQ(detectFormat(d), FileFormat::EcdFolder);
  EXPECT_EQ(detectFormat(d + "/events.txt"), FileFormat::EcdEvents);
  EXPECT_EQ(detectFormat(writeRaw(d, "ev2.txt", "# c\n1.0 1 1 0\n")), FileFormat::EcdEvents);
  EXPECT_EQ(detectFormat(writeRaw(d, "t.txt", "# timestamp tx ty tz qx qy qz qw\n1 0 0 0 0 0 0 1\n")),
            FileFormat::TumTrajectory);
  EXPECT_EQ(detectFormat(writeRaw(d, "t.csv", "# timestamp, x, y, z, qx, qy, qz, qw\n1,0,0,0,0,0,0,1\n")),
            FileFormat::CsvTrajectory);
  EXPECT_EQ(detectFormat(writeRaw(d, "i.csv", "#h\n1,0,0,0,0,0,9.8\n")), FileFormat::EurocImuCsv);
  EXPECT_EQ(detectFormat(writeRaw(d, "i2.txt", "1 0 0 9.8 0 0 0\n")), FileFormat::EcdImu);
  EXPECT_EQ(detectFormat(writeRaw(d, "tr.txt", "# gpeio tracks v1\n")), FileFormat::Tracks);
  EXPECT_EQ(detectFormat(writeRaw(d, "c.yaml", "cam0:\n  intrinsics: [1,2,3,4]\n")), FileFormat::KalibrCamchain);
  EXPECT_EQ(detectFormat(writeRaw(d, "m.yaml", "accelerometer_noise_density: 1\n")), FileFormat::KalibrImu);
  EXPECT_EQ(detectFormat(writeRaw(d, "u.txt", "a b c\n")), FileFormat::Unknown);
  const std::string e = d + "/eu";
  std::filesystem::create_directories(e + "/mav0/state_groundtruth_estimate0");
  EXPECT_EQ(detectFormat(e), FileFormat::EurocFolder);
  EXPECT_EQ(detectFormat(e + "/mav0"), FileFormat::EurocFolder);
  EXPECT_STREQ(formatName(FileFormat::EurocFolder), "EuRoC folder");
}

}  // namespace
}  // namespace gpeio::io

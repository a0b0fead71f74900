// Ray casting, ground-truth sampling, landmarks and ideal tracks.
#include <gtest/gtest.h>

#include <map>

#include "gpeio/sim/ground_truth.h"
#include "test_support.h"

namespace gpeio::sim {
namespace {

/// Square [-s, s]^2 in the plane x = x0 (two triangles).
std::vector<Eigen::Matrix3d> wall(double x0, double s, double y_off = 0) {
  Eigen::Matrix3d a, b;
  a.col(0) = Vec3(x0, -s + y_off, -s);
  a.col(1) = Vec3(x0, s + y_off, -s);
  a.col(2) = Vec3(x0, s + y_off, s);
  b.col(0) = Vec3(x0, -s + y_off, -s);
  b.col(1) = Vec3(x0, s + y_off, s);
  b.col(2) = Vec3(x0, -s + y_off, s);
  return {a, b};
}

CameraImuCalib testCalib() {
  CameraImuCalib c;
  c.camera.width = 120;
  c.camera.height = 90;
  c.camera.fx = c.camera.fy = 100;
  c.camera.cx = 59.5;
  c.camera.cy = 44.5;
  c.T_b_c = SE3d(SO3d::exp(Vec3(0.01, -0.02, 0.03)), Vec3(0.01, 0.0, 0.02));
  return c;
}

/// Camera trajectory: looking along +x from near the origin, gentle shake; body = camera * T_c_b.
std::shared_ptr<const Trajectory> testTrajectory(const CameraImuCalib& calib) {
  ShakeConfig c;
  c.T_w_x0 = SE3d(lookAtRotation(Vec3::Zero(), Vec3(1, 0, 0)), Vec3::Zero());
  c.peak_rate = Vec3(0.5, 0.5, 0.5);
  c.peak_accel = Vec3(0.5, 0.5, 0.5);
  c.t1_ns = 2 * kSToNs;
  auto cam = std::make_shared<ShakeTrajectory>(c);
  return std::make_shared<AttachedTrajectory>(cam, calib.T_b_c.inverse());
}

TEST(RayCaster, HitsAndOcclusion) {
  std::vector<Eigen::Matrix3d> tris = wall(2.0, 1.0);
  for (const auto& t : wall(4.0, 3.0)) tris.push_back(t);
  // Many small triangles far away so that the BVH has inner nodes.
  for (int i = 0; i < 200; ++i) {
    for (const auto& t : wall(10.0 + i, 0.1, 50.0)) tris.push_back(t);
  }
  const RayCaster rc(tris);
  EXPECT_EQ(rc.numTriangles(), tris.size());
  double s;
  ASSERT_TRUE(rc.intersect(Vec3::Zero(), Vec3(1, 0, 0), 0, 100, &s));
  EXPECT_NEAR(s, 2.0, 1e-12);
  ASSERT_TRUE(rc.intersect(Vec3(0, 1.5, 0), Vec3(1, 0, 0), 0, 100, &s));  // misses the small wall
  EXPECT_NEAR(s, 4.0, 1e-12);
  EXPECT_FALSE(rc.intersect(Vec3::Zero(), Vec3(-1, 0, 0), 0, 100));
  ASSERT_TRUE(rc.intersect(Vec3(0, 50, 0), Vec3(1, 0, 0), 5, 100, &s));
  EXPECT_NEAR(s, 10.0, 1e-12);
  EXPECT_TRUE(rc.occluded(Vec3::Zero(), Vec3(4, 0, 0)));    // the small wall is in the way
  EXPECT_FALSE(rc.occluded(Vec3::Zero(), Vec3(2, 0.5, 0)));  // a point ON the small wall
  EXPECT_FALSE(rc.occluded(Vec3(0, 1.5, 0), Vec3(4, 1.5, 0)));
}

TEST(GroundTruth, RowsFollowTheTrajectoryAndBiases) {
  const CameraImuCalib calib = testCalib();
  const auto traj = testTrajectory(calib);
  ImuSimConfig imu;
  imu.noise.accel_random_walk = 0.1;
  std::vector<ImuGroundTruth> biases;
  simulateImu(*traj, imu, 0, kSToNs, &biases);
  const auto rows = sampleGroundTruth(*traj, 200, 0, kSToNs, biases);
  ASSERT_EQ(rows.size(), 201u);
  EXPECT_EQ(rows[1].t_ns, 5'000'000);
  const TrajectorySample s = traj->sample(rows[37].t_ns);
  EXPECT_LT((rows[37].T_w_b.translation() - s.T_w_b.translation()).norm(), 1e-15);
  EXPECT_LT((rows[37].v_w - s.v_w).norm(), 1e-15);
  EXPECT_EQ(rows[37].b_a, biases[37 * 5].b_a);  // IMU at 1 kHz, ground truth at 200 Hz
  EXPECT_NE(rows[37].b_a, rows[1].b_a);
}

TEST(IdealTracks, ObservationsAreNoisyProjectionsWhileVisible) {
  const CameraImuCalib calib = testCalib();
  const auto traj = testTrajectory(calib);
  const RayCaster geo(wall(3.0, 4.0));
  IdealTracksConfig cfg;
  cfg.num_landmarks = 40;
  cfg.pixel_sigma = 0.0;
  cfg.seed = 3;
  const auto lms = sampleLandmarks(*traj, calib, geo, cfg, 0, 2 * kSToNs);
  ASSERT_EQ(lms.size(), 40u);
  for (const auto& l : lms) EXPECT_NEAR(l.p_w.x(), 3.0, 1e-9);  // on the wall
  const auto obs = generateIdealTracks(*traj, calib, geo, lms, cfg, 0, 2 * kSToNs);
  ASSERT_GT(obs.size(), 200u);
  std::map<std::int64_t, int> per_feature;
  for (size_t i = 0; i < obs.size(); ++i) {
    const FeatureObservation& o = obs[i];
    if (i > 0) {
      EXPECT_GE(o.t_ns, obs[i - 1].t_ns);
    }
    const SE3d T_w_c = traj->sample(o.t_ns).T_w_b * calib.T_b_c;
    Eigen::Vector2d uv;
    ASSERT_TRUE(calib.camera.project(T_w_c.inverse() * lms[o.feature_id].p_w, &uv));
    EXPECT_LT((uv - o.pixel).norm(), 1e-9);  // pixel_sigma = 0: exact projection
    EXPECT_TRUE(calib.camera.inImage(o.pixel, cfg.border_px - 1e-9));
    const Vec3 p_c = T_w_c.inverse() * lms[o.feature_id].p_w;
    EXPECT_LT((o.normalized - p_c.head<2>() / p_c.z()).norm(), 1e-9);
    ++per_feature[o.feature_id];
  }
  EXPECT_GT(per_feature.size(), 30u);  // asynchronous: most features observed
  // Distinct features are observed at distinct times (not in lockstep).
  std::map<Timestamp, int> per_time;
  for (const auto& o : obs) ++per_time[o.t_ns];
  EXPECT_GT(per_time.size(), obs.size() * 9 / 10);

  // Noise: with pixel_sigma = 0.5 the pixel residuals have that standard deviation.
  cfg.pixel_sigma = 0.5;
  const auto noisy = generateIdealTracks(*traj, calib, geo, lms, cfg, 0, 2 * kSToNs);
  double s2 = 0;
  for (const auto& o : noisy) {
    const SE3d T_w_c = traj->sample(o.t_ns).T_w_b * calib.T_b_c;
    Eigen::Vector2d uv;
    calib.camera.project(T_w_c.inverse() * lms[o.feature_id].p_w, &uv);
    s2 += (o.pixel - uv).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(s2 / (2 * noisy.size())), 0.5, 0.05);
}

TEST(IdealTracks, NoisyPixelsNeverLeaveTheImage) {
  // The noise is added after the visibility check, so near the border a pixel can be pushed off
  // the sensor; such an observation is not written (a track reader rejects it).
  const CameraImuCalib calib = testCalib();
  const auto traj = testTrajectory(calib);
  const RayCaster geo(wall(3.0, 4.0));
  IdealTracksConfig cfg;
  cfg.num_landmarks = 200;
  cfg.pixel_sigma = 3.0;
  cfg.border_px = 0.0;
  cfg.seed = 5;
  const auto lms = sampleLandmarks(*traj, calib, geo, cfg, 0, 2 * kSToNs);
  const auto obs = generateIdealTracks(*traj, calib, geo, lms, cfg, 0, 2 * kSToNs);
  ASSERT_GT(obs.size(), 1000u);
  for (const auto& o : obs)
    ASSERT_TRUE(calib.camera.inImage(o.pixel)) << "feature " << o.feature_id << " at t " << o.t_ns
                                               << " ns: pixel (" << o.pixel.transpose() << ")";
}

TEST(IdealTracks, OccludedLandmarksAreNotObserved) {
  const CameraImuCalib calib = testCalib();
  const auto traj = testTrajectory(calib);
  std::vector<Eigen::Matrix3d> tris = wall(3.0, 4.0);
  const RayCaster open(tris);
  for (const auto& t : wall(1.5, 0.3)) tris.push_back(t);  // blocker in front of the centre
  const RayCaster blocked(tris);
  const std::vector<SimLandmark> lms = {{0, Vec3(3.0, 0.0, 0.0)}, {1, Vec3(3.0, 1.2, 0.0)}};
  IdealTracksConfig cfg;
  cfg.pixel_sigma = 0;
  const auto a = generateIdealTracks(*traj, calib, open, lms, cfg, 0, 2 * kSToNs);
  const auto b = generateIdealTracks(*traj, calib, blocked, lms, cfg, 0, 2 * kSToNs);
  int a0 = 0, a1 = 0, b0 = 0, b1 = 0;
  for (const auto& o : a) (o.feature_id == 0 ? a0 : a1)++;
  for (const auto& o : b) (o.feature_id == 0 ? b0 : b1)++;
  EXPECT_GT(a0, 5);
  EXPECT_GT(a1, 5);
  EXPECT_EQ(b0, 0);   // hidden behind the blocker the whole time
  EXPECT_EQ(b1, a1);  // the other one is unaffected (same stream)
}

TEST(IdealTracks, RateGrowsWithImageSpeed) {
  const CameraImuCalib calib = testCalib();
  const RayCaster geo(wall(3.0, 20.0));
  const std::vector<SimLandmark> lms = {{0, Vec3(3.0, 0.0, 0.0)}};
  IdealTracksConfig cfg;
  cfg.min_rate_hz = 0.5;
  auto count = [&](double rate) {
    ShakeConfig c;
    c.T_w_x0 = SE3d(lookAtRotation(Vec3::Zero(), Vec3(1, 0, 0)), Vec3::Zero());
    c.peak_rate = Vec3(0.0, rate, 0.0);  // pan left-right
    c.peak_accel = Vec3(1e-6, 1e-6, 1e-6);
    c.t1_ns = 4 * kSToNs;
    auto tr = std::make_shared<AttachedTrajectory>(std::make_shared<ShakeTrajectory>(c),
                                                   calib.T_b_c.inverse());
    return generateIdealTracks(*tr, calib, geo, lms, cfg, 0, 4 * kSToNs).size();
  };
  const size_t slow = count(0.1), fast = count(0.4);
  EXPECT_GT(fast, 3 * slow);
  EXPECT_LT(fast, 5 * slow);
}

}  // namespace
}  // namespace gpeio::sim

// The Initializer on its own: a static IMU start gives a gravity-aligned attitude with zero
// velocity and the mean gyro as its bias; too little data, or a warm restart before vision is
// back, gives no start yet; the ground-truth start applies until the first restart only.
#include <cmath>
#include <deque>

#include "initializer.h"
#include <gtest/gtest.h>

namespace gpeio::backend {
namespace {

/// `seconds` of 200 Hz IMU of a body at rest with attitude R_w_b and gyro bias b_g.
ImuBuffer staticImu(double seconds, const SO3d& R_w_b, const Vec3& b_g, const Vec3& g_w) {
  ImuBuffer imu;
  for (Timestamp t = 0; t <= fromSeconds(seconds); t += 5'000'000) {
    ImuSample s;
    s.t_ns = t;
    s.gyro = b_g;
    s.accel = R_w_b.inverse() * (-g_w);  // specific force at rest: against gravity
    imu.push_back(s);
  }
  return imu;
}

const std::deque<FeatureObservation> kNoObservations;

TEST(Initializer, AStaticStartIsGravityAlignedWithZeroVelocity) {
  const BackendConfig cfg;
  Initializer init(cfg);
  const SO3d R_w_b = SO3d::exp(Vec3(0.1, -0.05, 0.7));
  const Vec3 b_g(0.003, -0.002, 0.001);
  const auto start = init.tryStart(staticImu(2.0, R_w_b, b_g, cfg.inertial.gravity_w),
                                   kNoObservations, 0);
  ASSERT_TRUE(start.has_value());
  const NavState& s = start->state;
  // The measured specific force, rotated into the world, points straight up.
  const Vec3 f_w = s.T_w_b.so3() * (R_w_b.inverse() * (-cfg.inertial.gravity_w));
  EXPECT_LT((f_w.normalized() - Vec3::UnitZ()).norm(), 1e-12);
  // Yaw is the gauge: zero.
  const Mat3 R = s.T_w_b.rotationMatrix();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.0, 1e-12);
  EXPECT_EQ(s.v_w, Vec3::Zero());
  EXPECT_EQ(s.T_w_b.translation(), Vec3::Zero());
  EXPECT_LT((s.b_g - b_g).norm(), 1e-15);
  EXPECT_EQ(s.t_ns, 0);
  // The static start ties roll and pitch to the accelerometer bias through the mean force.
  ASSERT_TRUE(start->static_f_b.has_value());
  EXPECT_FALSE(start->position_cov_w.has_value());
}

TEST(Initializer, GivesNoStartWithLessDataThanItsWindow) {
  BackendConfig cfg;
  cfg.init_window_s = 1.0;
  Initializer init(cfg);
  const ImuBuffer imu = staticImu(0.9, SO3d(), Vec3::Zero(), cfg.inertial.gravity_w);
  EXPECT_FALSE(init.tryStart(imu, kNoObservations, 0).has_value());
  EXPECT_FALSE(init.tryStart({}, kNoObservations, 0).has_value());
  // The same data plus the fusion model's IMU margin is still too short for a 0.8 s window.
  cfg.init_window_s = 0.8;
  Initializer init2(cfg);
  EXPECT_FALSE(init2.tryStart(imu, kNoObservations, fromSeconds(0.2)).has_value());
  EXPECT_TRUE(init2.tryStart(imu, kNoObservations, 0).has_value());
}

TEST(Initializer, WaitsForVisionBeforeAWarmRestart) {
  const BackendConfig cfg;
  Initializer init(cfg);
  const ImuBuffer imu = staticImu(4.0, SO3d(), Vec3::Zero(), cfg.inertial.gravity_w);
  WarmStart warm;
  warm.state.t_ns = fromSeconds(1.0);
  warm.state.T_w_b = SE3d(SO3d(), Vec3(1, 2, 3));
  init.restartAt(fromSeconds(1.0), warm);
  // Plenty of IMU, no features: no start (not even a static one) while the warm state waits.
  EXPECT_FALSE(init.tryStart(imu, kNoObservations, 0).has_value());
  // 2 min_landmarks features seen again: the window continues from the saved state, with the
  // lost window's drift in its position prior instead of the gauge's.
  std::deque<FeatureObservation> obs;
  for (int id = 0; id < 2 * cfg.min_landmarks; ++id) {
    FeatureObservation o;
    o.feature_id = id;
    o.t_ns = fromSeconds(1.5) + id;
    obs.push_back(o);
  }
  const auto start = init.tryStart(imu, obs, 0);
  ASSERT_TRUE(start.has_value());
  EXPECT_EQ(start->state.t_ns, fromSeconds(1.5));
  EXPECT_LT((start->state.T_w_b.translation() - Vec3(1, 2, 3)).norm(), 1e-6);
  ASSERT_TRUE(start->position_cov_w.has_value());
  EXPECT_GT((*start->position_cov_w)(0, 0), cfg.init_sigma_position * cfg.init_sigma_position);
  EXPECT_TRUE(init.warmRestartedWithin(fromSeconds(2.0), cfg.warm_min_interval_s));
  EXPECT_FALSE(init.warmRestartedWithin(fromSeconds(1.5 + cfg.warm_min_interval_s), cfg.warm_min_interval_s));
}

TEST(Initializer, UsesTheGroundTruthStartUntilTheFirstRestart) {
  BackendConfig cfg;
  cfg.init_mode = InitMode::GroundTruth;
  Initializer init(cfg);
  const ImuBuffer imu = staticImu(3.0, SO3d(), Vec3::Zero(), cfg.inertial.gravity_w);
  NavState gt;
  gt.t_ns = fromSeconds(0.5);
  gt.v_w = Vec3(1, 0, 0);
  init.setGroundTruth(gt);
  const auto first = init.tryStart(imu, kNoObservations, 0);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->state.t_ns, gt.t_ns);
  EXPECT_EQ(first->state.v_w, gt.v_w);
  // After a failure the ground truth no longer describes the state: a static start follows.
  init.restartAt(fromSeconds(1.0));
  const auto again = init.tryStart(imu, kNoObservations, 0);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->state.t_ns, fromSeconds(1.0));
  EXPECT_EQ(again->state.v_w, Vec3::Zero());
}

TEST(Initializer, RefusesAGroundTruthStateBeforeTheImu) {
  BackendConfig cfg;
  cfg.init_mode = InitMode::GroundTruth;
  Initializer init(cfg);
  NavState gt;
  gt.t_ns = fromSeconds(0.01);
  init.setGroundTruth(gt);
  EXPECT_THROW(init.tryStart(staticImu(2.0, SO3d(), Vec3::Zero(), cfg.inertial.gravity_w),
                             kNoObservations, fromSeconds(0.05)),
               std::invalid_argument);
}

}  // namespace
}  // namespace gpeio::backend

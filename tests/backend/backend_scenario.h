// Synthetic back-end scenario made inside the tests: analytic 6-DoF motion (TestMotion),
// exact or noisy 1 kHz IMU, landmarks in front of the camera and asynchronous pixel
// observations (each landmark observed at its own Poisson times) with Gaussian pixel noise.
#pragma once

#include <limits>
#include <random>

#include "../inertial/test_motion.h"
#include "gpeio/backend/estimator.h"
#include "gpeio/pipeline/pipeline.h"

namespace gpeio::test {

struct Scenario {
  TestMotion motion{0.6};
  backend::BackendConfig cfg;
  std::vector<ImuSample> imu;
  std::vector<FeatureObservation> obs;
  std::vector<Vec3> landmarks;
};

inline Scenario makeScenario(backend::Method method, double duration_s, double pixel_sigma,
                             bool imu_noise, std::uint64_t seed, double aggressiveness = 0.6) {
  Scenario sc;
  sc.motion = TestMotion(aggressiveness);
  CameraModel cam;
  cam.width = 240;
  cam.height = 180;
  cam.fx = cam.fy = 200;
  cam.cx = 120;
  cam.cy = 90;
  sc.cfg.method = method;
  sc.cfg.calib.camera = cam;
  sc.cfg.calib.T_b_c = SE3d(SO3d(), Vec3(0.005, 0.0, 0.03));
  sc.cfg.pixel_sigma = std::max(pixel_sigma, 0.05);
  sc.cfg.window_knots = 20;
  // DAVIS IMU (MPU-6150 datasheet) noise, as in the shipped scenes.
  ImuNoise& n = sc.cfg.inertial.preintegration.noise;
  n.accel_noise_density = 3.9e-3;
  n.gyro_noise_density = 8.7e-5;
  const Timestamp t_end = fromSeconds(duration_s);
  sc.imu = sc.motion.imuSamples(0, t_end + fromSeconds(0.1), 1000.0);
  if (imu_noise) sc.imu = addImuNoise(sc.imu, sc.cfg.inertial.preintegration.noise, seed);

  std::mt19937_64 rng(seed * 7 + 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  // Landmarks: a shell 2.5-4.5 m in front of the mean camera pose.
  const SE3d T_w_c0 = sc.motion.pose(0.0) * sc.cfg.calib.T_b_c;
  for (int i = 0; i < 150; ++i) {
    const Vec3 dir = Vec3(1.3 * u(rng), 1.0 * u(rng), 1.0).normalized();
    const double depth = 3.5 + u(rng);
    sc.landmarks.push_back(T_w_c0 * (dir * depth));
  }
  // Asynchronous observations: every landmark at its own random times (about 150 Hz each).
  std::exponential_distribution<double> gap(150.0);
  struct Next {
    double t;
    int id;
  };
  std::vector<Next> next;
  for (int i = 0; i < static_cast<int>(sc.landmarks.size()); ++i) next.push_back({gap(rng), i});
  while (true) {
    auto it = std::min_element(next.begin(), next.end(),
                               [](const Next& a, const Next& b) { return a.t < b.t; });
    if (it->t > duration_s) break;
    const Timestamp t_ns = fromSeconds(it->t);
    const SE3d T_w_c = sc.motion.pose(toSeconds(t_ns)) * sc.cfg.calib.T_b_c;
    Eigen::Vector2d uv;
    if (cam.project(T_w_c.inverse() * sc.landmarks[it->id], &uv) && cam.inImage(uv, 2.0)) {
      FeatureObservation o;
      o.feature_id = it->id;
      o.t_ns = t_ns;
      o.pixel = uv + pixel_sigma * Eigen::Vector2d(n01(rng), n01(rng));
      sc.obs.push_back(o);
    }
    it->t += gap(rng);
  }
  return sc;
}

/// Runs the estimator over the scenario with the drive loop of `gpeio run`; returns the
/// per-knot estimates.
inline std::vector<backend::Estimate> runScenario(const Scenario& sc, backend::Estimator& est,
                                                  bool gt_init) {
  if (gt_init) est.setInitialState(sc.motion.state(fromSeconds(0.1)));
  std::vector<backend::Estimate> out;
  pipeline::VectorFeed feed(sc.obs);
  pipeline::driveEstimator(est, sc.imu, std::numeric_limits<Timestamp>::max(), feed, nullptr,
                           [&](std::vector<backend::Estimate>&& e) {
                             out.insert(out.end(), e.begin(), e.end());
                           });
  return out;
}

}  // namespace gpeio::test

// Feature manager: parallax/length gates, smoothness gate, epipolar RANSAC on synthetic tracks.
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "gpeio/frontend/feature_manager.h"

namespace gpeio::frontend {
namespace {

FeatureObservation obs(std::int64_t id, Timestamp t, double u, double v) {
  FeatureObservation o;
  o.feature_id = id;
  o.t_ns = t;
  o.pixel = Eigen::Vector2d(u, v);
  return o;
}

// A 240 x 180 pinhole camera, f = 200 px, no distortion.
CameraModel testCamera() {
  CameraModel cam;
  cam.width = 240;
  cam.height = 180;
  cam.fx = cam.fy = 200;
  cam.cx = 120;
  cam.cy = 90;
  return cam;
}

std::map<std::int64_t, int> countById(const std::vector<FeatureObservation>& v) {
  std::map<std::int64_t, int> m;
  for (const auto& o : v) ++m[o.feature_id];
  return m;
}

TEST(FeatureManager, GatesByParallaxAndLength) {
  FeatureManagerConfig cfg;
  cfg.ransac = false;
  cfg.smoothness_check = false;
  FeatureManager fm(cfg);
  // Track 1: 0.1 px per observation -> reaches 8 px at observation 81 (index 80).
  for (int i = 0; i < 80; ++i) fm.add(obs(1, 1000 + i * 1000, 50 + 0.1 * i, 40));
  // Track 2: big jumps but only 3 observations.
  for (int i = 0; i < 3; ++i) fm.add(obs(2, 5000 + i * 1000, 20 + 5.0 * i, 30));
  // Track 3: never moves.
  for (int i = 0; i < 200; ++i) fm.add(obs(3, 2000 + i * 1000, 70, 70 + 0.01 * (i % 3)));
  EXPECT_TRUE(fm.takeReady().empty());
  fm.add(obs(1, 1000 + 80 * 1000, 58.0, 40));  // moved 8.0 px, 81 observations
  auto r = countById(fm.takeReady());
  EXPECT_EQ(r[1], 81);  // the whole pending track is released
  EXPECT_EQ(r.count(2), 0u);
  fm.add(obs(2, 9000, 35, 30));  // 4th observation
  r = countById(fm.takeReady());
  EXPECT_EQ(r[2], 4);
  fm.add(obs(1, 200'000, 58.1, 40));  // after release: pushed one by one
  fm.add(obs(3, 300'000, 70, 70));
  r = countById(fm.takeReady());
  EXPECT_EQ(r[1], 1);
  EXPECT_EQ(r.count(3), 0u);
  EXPECT_EQ(fm.stats().tracks_released, 2u);
  // Out-of-order observation of one feature is an error.
  EXPECT_THROW(fm.add(obs(1, 100'000, 58, 40)), std::invalid_argument);
  // Lost features are freed.
  fm.featureLost(1);
  fm.featureLost(2);
  fm.featureLost(3);
  EXPECT_EQ(fm.numTracks(), 0u);
  EXPECT_EQ(fm.storedObservations(), 0u);
}

TEST(FeatureManager, ReleasesARevivedIdAgainAfterItsGates) {
  FeatureManagerConfig cfg;
  cfg.ransac = false;
  cfg.smoothness_check = false;
  FeatureManager fm(cfg);
  for (int i = 0; i < 10; ++i) fm.add(obs(7, 1000 + i * 1000, 50 + 1.0 * i, 40));
  EXPECT_EQ(countById(fm.takeReady())[7], 10);
  fm.featureLost(7);
  fm.add(obs(7, 20'000, 30, 40));  // a lost id: ignored
  EXPECT_TRUE(fm.takeReady().empty());
  fm.featureRevived(7);  // the tracker continues it: a new track under the same id
  for (int i = 0; i < 10; ++i) fm.add(obs(7, 30'000 + i * 1000, 30 + 1.0 * i, 40));
  EXPECT_EQ(countById(fm.takeReady())[7], 10);
}

TEST(FeatureManager, PendingObservationsAreBounded) {
  FeatureManagerConfig cfg;
  cfg.ransac = false;
  cfg.max_pending = 100;
  cfg.smoothness_check = false;  // the last observation jumps on purpose
  FeatureManager fm(cfg);
  // 5000 observations 10 ms apart, hardly moving.
  for (int i = 0; i < 5000; ++i) fm.add(obs(7, 1000 + Timestamp(i) * 10'000'000, 10 + 0.001 * i, 10));
  // pending capped at 100; the history keeps only the RANSAC window (310 ms -> 32 entries)
  EXPECT_LE(fm.storedObservations(), 100u + 35u);
  fm.add(obs(7, 1000 + Timestamp(5000) * 10'000'000, 18.5, 10));  // 8.5 px from the first obs
  EXPECT_EQ(fm.takeReady().size(), 100u);
}

TEST(FeatureManager, SmoothnessGateRejectsJumps) {
  FeatureManagerConfig cfg;
  cfg.ransac = false;
  FeatureManager fm(cfg);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0.0, 0.15);
  const double v = 60;  // px/s
  for (int i = 0; i < 300; ++i) {
    const Timestamp t = 1'000'000 + Timestamp(i) * 1'000'000;
    const double s = toSeconds(t);
    fm.add(obs(1, t, 20 + v * s + N(rng), 50 + N(rng)));  // smooth, noisy
    const double jump = (i >= 150) ? 4.0 : 0.0;           // track 2 jumps 4 px at i = 150
    fm.add(obs(2, t, 20 + v * s + jump, 80));
  }
  const auto rej = fm.takeRejected();
  ASSERT_EQ(rej.size(), 1u);
  EXPECT_EQ(rej[0].feature_id, 2);
  EXPECT_EQ(rej[0].reason, RejectReason::Smoothness);
  EXPECT_EQ(rej[0].t_ns, 1'000'000 + 150 * 1'000'000);
  const auto r = countById(fm.takeReady());
  EXPECT_GT(r.at(1), 150);
  EXPECT_EQ(fm.numTracks(), 1u);
  EXPECT_EQ(fm.stats().rejected_smoothness, 1u);
}

// The smoothness filter's prediction lags a smooth track by about a tau_pos tau_vel for an
// image acceleration a, and, starting at rest, by v (tau_pos + tau_vel) exp(-age / tau_vel) for
// a speed v. With the former 5 / 20 ms the fast tracks below were rejected at 20 ms of age or
// at their peak acceleration (the fast seconds of the whole poster from events lost most of
// their tracks that way); with the default 2 / 5 ms only the track that jumps is.
TEST(FeatureManager, SmoothnessGateKeepsFastAndAcceleratingTracksAndStillRejectsJumps) {
  const std::vector<double> speeds{200, 400, 700, 1000, 1500, 2000};  // px/s, from birth
  const double amp = 50, omega = 2 * M_PI * 3;  // a shake: up to 940 px/s and 17800 px/s^2
  auto feed = [&](const FeatureManagerConfig& cfg) {
    FeatureManager fm(cfg);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> N(0.0, 0.15);
    for (int i = 0; i < 400; ++i) {  // 0.5 ms apart, 200 ms: ten warm-ups
      const Timestamp t = 1'000'000 + Timestamp(i) * 500'000;
      const double s = toSeconds(t) - 0.001;
      if (s < 0.08)  // constant speed along (0.6, 0.8)
        for (size_t k = 0; k < speeds.size(); ++k)
          fm.add(obs(std::int64_t(k), t, 5 + speeds[k] * s * 0.6 + N(rng),
                     20 + 20 * double(k) + speeds[k] * s * 0.8 + N(rng)));
      // The shake, born at its largest acceleration.
      fm.add(obs(50, t, 120 + amp * std::cos(omega * s) + N(rng), 90 + N(rng)));
      // As fast as the fastest, but it jumps 3 px across its motion at 40 ms of age.
      const double jump = s >= 0.04 && s < 0.08 ? 3.0 : 0.0;
      if (s < 0.08) fm.add(obs(99, t, 5 + 2000 * s * 0.6 - 0.8 * jump, 150 + 2000 * s * 0.8 + 0.6 * jump));
    }
    std::set<std::int64_t> ids;
    for (const auto& r : fm.takeRejected()) {
      EXPECT_EQ(r.reason, RejectReason::Smoothness);
      ids.insert(r.feature_id);
    }
    return ids;
  };
  FeatureManagerConfig cfg;
  cfg.ransac = false;
  EXPECT_EQ(feed(cfg), (std::set<std::int64_t>{99}));
  cfg.tau_pos_s = 0.005;  // the former time constants
  cfg.tau_vel_s = 0.02;
  const auto old = feed(cfg);
  EXPECT_TRUE(old.count(3) && old.count(4) && old.count(5) && old.count(50)) << old.size();
}

TEST(FeatureManager, EightPointSatisfiesEpipolarConstraint) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.1, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.3, -0.1, 0.05);
  std::vector<Eigen::Vector2d> x1, x2;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector3d p(U(rng), U(rng), 3 + U(rng));
    const Eigen::Vector3d q = R * p + t;
    x1.push_back(p.hnormalized());
    x2.push_back(q.hnormalized());
  }
  Eigen::Matrix3d F;
  ASSERT_TRUE(fundamentalEightPoint(x1, x2, &F));
  for (size_t i = 0; i < x1.size(); ++i) EXPECT_LT(sampsonDistanceSq(F, x1[i], x2[i]), 1e-16);
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  Eigen::Matrix3d E = tx * R;
  E /= E.norm();
  EXPECT_LT(std::min((F - E).norm(), (F + E).norm()), 1e-6);
  EXPECT_FALSE(fundamentalEightPoint({x1.begin(), x1.begin() + 7}, {x2.begin(), x2.begin() + 7}, &F));
}

TEST(FeatureManager, MinimalSampleNullVectorIsTheSvdsToTheBit) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 400; ++trial) {
    Eigen::Matrix<double, 8, 9> A;
    for (int i = 0; i < 8; ++i) {
      // Rows of the epipolar design matrix b a^T, some exactly repeated (rank deficient),
      // every fourth trial a generic matrix of mixed scales.
      const Eigen::Vector3d a(U(rng), U(rng), 1), b(U(rng), U(rng), 1);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) A(i, 3 * r + c) = trial % 4 == 3 ? U(rng) * (1 + 100 * c) : b[r] * a[c];
      if (trial % 5 == 1 && i == 7) A.row(7) = A.row(2);
    }
    Eigen::Matrix<double, 9, 1> f;
    ASSERT_TRUE(minimalSampleNullVector(A, &f));
    const Eigen::JacobiSVD<Eigen::Matrix<double, 8, 9>> svd(A, Eigen::ComputeFullV);
    const Eigen::Matrix<double, 9, 1> ref = svd.matrixV().col(8);
    for (int k = 0; k < 9; ++k) ASSERT_EQ(f[k], ref[k]) << "trial " << trial << ", entry " << k;
  }
  Eigen::Matrix<double, 8, 9> Z = Eigen::Matrix<double, 8, 9>::Zero();
  Eigen::Matrix<double, 9, 1> f;
  ASSERT_TRUE(minimalSampleNullVector(Z, &f));
  EXPECT_EQ(f, (Eigen::JacobiSVD<Eigen::Matrix<double, 8, 9>>(Z, Eigen::ComputeFullV).matrixV().col(8).eval()));
  Z(3, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(minimalSampleNullVector(Z, &f));
}

TEST(FeatureManager, RansacRejectsInconsistentTracks) {
  const CameraModel cam = testCamera();
  FeatureManagerConfig cfg;
  FeatureManager fm(cfg, cam);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::normal_distribution<double> N(0.0, 0.1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 40; ++i) pts.emplace_back(1.2 * U(rng), 0.9 * U(rng), 3 + U(rng));
  const int n_out = 6;
  std::vector<Eigen::Vector2d> out_start, out_vel;
  for (int k = 0; k < n_out; ++k) {
    out_start.emplace_back(60 + 20 * k, 40 + 15 * k);
    // Smooth, but not a rigid-scene motion: the scene flow is mostly horizontal here (camera
    // translating along x), these move 30-55 px/s vertically, i.e. off their epipolar lines.
    // (A track sliding along its epipolar line cannot be detected by this gate.)
    const double vy = (U(rng) < 0 ? -1 : 1) * (30 + 12 * (U(rng) + 1));
    out_vel.emplace_back(25 * U(rng), vy);
  }
  std::vector<FeatureObservation> ready;
  std::set<std::int64_t> rejected_ids;
  for (int s = 0; s < 500; ++s) {
    const Timestamp t = 1'000'000 + Timestamp(s) * 1'000'000;
    const double ts = toSeconds(t);
    // Camera pose: translates along x at 0.6 m/s and yaws at 0.2 rad/s (T_c0_c(t)).
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.2 * ts, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d p_c0(0.6 * ts, 0.05 * ts, 0);
    for (size_t i = 0; i < pts.size(); ++i) {
      Eigen::Vector2d uv;
      if (!cam.project(R.transpose() * (pts[i] - p_c0), &uv)) continue;
      fm.add(obs(std::int64_t(i), t, uv.x() + N(rng), uv.y() + N(rng)));
    }
    for (int k = 0; k < n_out; ++k) {
      const Eigen::Vector2d uv = out_start[k] + out_vel[k] * ts;
      fm.add(obs(100 + k, t, uv.x() + N(rng), uv.y() + N(rng)));
    }
    auto r = fm.takeReady();
    ready.insert(ready.end(), r.begin(), r.end());
    for (const auto& rj : fm.takeRejected()) {
      EXPECT_EQ(rj.reason, RejectReason::Epipolar) << rj.feature_id;
      rejected_ids.insert(rj.feature_id);
    }
  }
  for (int k = 0; k < n_out; ++k) EXPECT_TRUE(rejected_ids.count(100 + k)) << "outlier " << k;
  int inliers_rejected = 0;
  for (auto id : rejected_ids) inliers_rejected += id < 100 ? 1 : 0;
  EXPECT_LE(inliers_rejected, 2);
  // No outlier observation ever reached the back-end; inliers did, with normalized coords.
  const auto counts = countById(ready);
  for (int k = 0; k < n_out; ++k) EXPECT_EQ(counts.count(100 + k), 0u) << "outlier " << k;
  EXPECT_GE(counts.size(), 30u);
  EXPECT_GT(fm.stats().ransac_rounds, 3u);
  for (const auto& o : ready) {
    ASSERT_NEAR(o.normalized.x(), (o.pixel.x() - cam.cx) / cam.fx, 1e-9);
    ASSERT_NEAR(o.normalized.y(), (o.pixel.y() - cam.cy) / cam.fy, 1e-9);
  }
}


// A rigid scene seen by a camera translating along x at 5 m/s (about 330 px/s at 3 m, a fast
// shake) where every track lives only `life_ns`: n_alive tracks at any time, born one after
// the other at random pixels. Every `outlier_every`-th track (0: none) moves vertically at
// 200 px/s instead, off its epipolar line. Returns the ids the manager released and rejected.
struct ShortLivedResult {
  std::set<std::int64_t> released, rejected, outliers;
  FeatureManagerStats stats;
};
ShortLivedResult runShortLivedTracks(Timestamp life_ns, int n_alive, int outlier_every,
                                     const FeatureManagerConfig& cfg) {
  const CameraModel cam = testCamera();
  FeatureManager fm(cfg, cam);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 0.1);
  struct Tr {
    std::int64_t id;
    Timestamp birth;
    Eigen::Vector3d p_w;  // world point (camera frame at t = 0)
    Eigen::Vector2d uv0;  // outliers: pixel at birth
  };
  std::vector<Tr> live;
  ShortLivedResult res;
  const Timestamp birth_every = life_ns / n_alive, dt = 1'000'000;
  std::int64_t next_id = 0;
  Timestamp next_birth = 0;
  for (Timestamp t = 0; t < 1'500'000'000; t += dt) {
    const Eigen::Vector3d p_c(5.0 * toSeconds(t), 0, 0);  // camera position
    while (next_birth <= t) {
      const double u = 30 + 180 * U(rng), v = 20 + 140 * U(rng), z = 2.5 + U(rng);
      Tr tr{next_id++, t, p_c + z * Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1),
            Eigen::Vector2d(u, v)};
      if (outlier_every > 0 && tr.id % outlier_every == 0) res.outliers.insert(tr.id);
      live.push_back(tr);
      next_birth += birth_every;
    }
    for (auto it = live.begin(); it != live.end();) {
      if (t - it->birth >= life_ns) {
        fm.featureLost(it->id);
        it = live.erase(it);
        continue;
      }
      Eigen::Vector2d uv;
      if (res.outliers.count(it->id))
        uv = it->uv0 + Eigen::Vector2d(0, 200 * toSeconds(t - it->birth));
      else
        EXPECT_TRUE(cam.project(it->p_w - p_c, &uv));
      fm.add(obs(it->id, t, uv.x() + N(rng), uv.y() + N(rng)));
      ++it;
    }
    for (const auto& o : fm.takeReady()) res.released.insert(o.feature_id);
    for (const auto& r : fm.takeRejected()) res.rejected.insert(r.feature_id);
  }
  res.stats = fm.stats();
  return res;
}

TEST(FeatureManager, VerifiesTracksThatLiveShorterThanTheRansacWindow) {
  // Tracks live 150 ms, less than the 200 ms window: the RANSAC check shortens its window until
  // enough tracks span it, so tracks are still verified and released, and the off-epipolar
  // ones are still caught.
  FeatureManagerConfig cfg;
  const ShortLivedResult r = runShortLivedTracks(150'000'000, 40, 6, cfg);
  EXPECT_GT(r.stats.ransac_rounds, 20u);
  EXPECT_GT(r.released.size(), 200u);
  size_t outliers_released = 0, outliers_rejected = 0, inliers_rejected = 0;
  for (const auto id : r.outliers) {
    outliers_released += r.released.count(id);
    outliers_rejected += r.rejected.count(id);
  }
  for (const auto id : r.rejected) inliers_rejected += r.outliers.count(id) ? 0 : 1;
  EXPECT_GT(outliers_rejected, r.outliers.size() * 8 / 10);
  EXPECT_LT(outliers_released, r.outliers.size() * 15 / 100);
  EXPECT_LE(inliers_rejected, r.released.size() / 20);
}

TEST(FeatureManager, RejectsABadRansacWindowByName) {
  FeatureManagerConfig cfg;
  cfg.ransac_min_window_ns = cfg.ransac_window_ns + 1;
  try {
    FeatureManager fm(cfg);
    FAIL() << "accepted ransac_min_window_ns > ransac_window_ns";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ransac_min_window_ns"), std::string::npos) << e.what();
  }
  cfg = FeatureManagerConfig();
  cfg.ransac_cover_fraction = 1.5;
  EXPECT_THROW(FeatureManager fm(cfg), std::invalid_argument);
}

}  // namespace
}  // namespace gpeio::frontend

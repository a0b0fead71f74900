// Gauge freedom of the GP-IMU window: with IMU factors and projection factors only (no prior),
// the Gauss-Newton information of the knots (landmarks eliminated by the Schur complement,
// as the marginalization does) must be blind to a global translation and a rotation about
// gravity (yaw), and must see roll, pitch and everything else.
#include <gtest/gtest.h>

#include "../inertial/test_motion.h"
#include "gpeio/backend/marginalization.h"
#include "gpeio/backend/projection_factors.h"
#include "gpeio/core/manifolds.h"
#include "gpeio/inertial/imu_factor.h"
#include "gpeio/inertial/preintegration.h"

namespace gpeio::backend {
namespace {

struct KnotBlocks {
  std::array<double, 7> T;
  std::array<double, 3> v;
  std::array<double, 6> b{};
};

TEST(Gauge, YawAndPositionAreUnobservableRollAndPitchAreNot) {
  const test::TestMotion motion(1.0);
  const Vec3 g(0, 0, -9.81);
  ProjectionModel pm;
  pm.T_b_c = SE3d(SO3d::exp(Vec3(0.01, -0.02, 0.005)), Vec3(0.006, 0.0007, 0.034));
  const auto imu = motion.imuSamples(0, fromSeconds(0.6), 1000.0);
  PreintegrationConfig pc;
  const int K = 4;
  std::vector<KnotBlocks> kb(K);
  std::vector<Timestamp> tk;
  for (int i = 0; i < K; ++i) {
    tk.push_back(fromSeconds(0.2 + 0.05 * i));
    const NavState s = motion.state(tk.back());
    se3ToParams(s.T_w_b, kb[i].T.data());
    for (int j = 0; j < 3; ++j) kb[i].v[j] = s.v_w[j];
    for (int j = 0; j < 3; ++j) kb[i].b[j] = s.b_a[j], kb[i].b[3 + j] = s.b_g[j];
  }
  std::vector<std::array<double, 3>> L;
  const SE3d T_w_c0 = motion.pose(0.2) * pm.T_b_c;
  for (int i = 0; i < 12; ++i)
    L.push_back({0, 0, 0}), Eigen::Map<Vec3>(L.back().data()) =
                                T_w_c0 * Vec3(0.4 * ((i % 4) - 1.5), 0.3 * ((i / 4) - 1.0), 2.5 + 0.2 * i);

  Marginalizer m;
  std::vector<std::unique_ptr<ceres::CostFunction>> owned;
  for (auto& k : kb) {
    m.declareBlock({k.T.data(), 7, BlockKind::SE3});
    m.declareBlock({k.v.data(), 3, BlockKind::Euclidean});
    m.declareBlock({k.b.data(), 6, BlockKind::Euclidean});
  }
  std::set<double*> points;
  for (auto& l : L) {
    m.declareBlock({l.data(), 3, BlockKind::Euclidean});
    points.insert(l.data());
  }
  for (int i = 0; i + 1 < K; ++i) {
    Preintegrator pre(pc, Eigen::Map<const Vec3>(kb[i].b.data()),
                      Eigen::Map<const Vec3>(kb[i].b.data() + 3));
    pre.integrate(imu, tk[i], tk[i + 1]);
    owned.emplace_back(new ImuFactor(pre.result(), pc.noise, g));
    m.addResidual(owned.back().get(), nullptr,
                  {kb[i].T.data(), kb[i].v.data(), kb[i].b.data(), kb[i + 1].T.data(),
                   kb[i + 1].v.data(), kb[i + 1].b.data()});
    for (double frac : {0.2, 0.5, 0.8}) {
      const Timestamp t = tk[i] + static_cast<Timestamp>(frac * (tk[i + 1] - tk[i]));
      for (auto& l : L) {
        const Vec3 p_c = (motion.pose(toSeconds(t)) * pm.T_b_c).inverse() * Eigen::Map<Vec3>(l.data());
        owned.emplace_back(new PreintProjectionFactor(pm, pre.at(t), g,
                                                      Eigen::Vector2d(p_c.x() / p_c.z(), p_c.y() / p_c.z())));
        m.addResidual(owned.back().get(), nullptr,
                      {kb[i].T.data(), kb[i].v.data(), kb[i].b.data(), l.data()});
      }
    }
  }
  const auto prior = m.marginalize(points, points);
  ASSERT_TRUE(prior);
  const Eigen::MatrixXd& H = prior->information();
  ASSERT_EQ(H.rows(), K * 15);

  // Tangent direction of a world motion of every knot, in the prior's block order.
  auto direction = [&](const Vec3& dp_w_axis_or_t, bool rotation) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(H.rows());
    int off = 0;
    for (const BlockSpec& b : prior->blocks()) {
      for (auto& k : kb) {
        const SE3d T = se3FromParams(k.T.data());
        const Mat3 Rt = T.rotationMatrix().transpose();
        if (b.ptr == k.T.data()) {
          if (rotation) {
            d.segment<3>(off) = Rt * dp_w_axis_or_t.cross(T.translation());
            d.segment<3>(off + 3) = Rt * dp_w_axis_or_t;
          } else {
            d.segment<3>(off) = Rt * dp_w_axis_or_t;
          }
        } else if (b.ptr == k.v.data() && rotation) {
          d.segment<3>(off) = dp_w_axis_or_t.cross(Eigen::Map<const Vec3>(k.v.data()));
        }
      }
      off += b.tangentSize();
    }
    return d.normalized();
  };
  const double scale = H.trace() / H.rows();
  double gauge_max = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::VectorXd t = direction(Vec3::Unit(axis), false);
    EXPECT_LT(t.dot(H * t), 1e-8 * scale) << "translation along axis " << axis;
    gauge_max = std::max(gauge_max, std::abs(t.dot(H * t)));
  }
  const Eigen::VectorXd yaw = direction(Vec3::UnitZ(), true);
  EXPECT_LT(yaw.dot(H * yaw), 1e-8 * scale) << "yaw";
  gauge_max = std::max(gauge_max, std::abs(yaw.dot(H * yaw)));
  // Roll and pitch: gravity makes them observable, weakly over a 0.15 s window (the
  // information of a unit direction is 1/sigma^2, about (0.1 rad)^-2 here), yet orders of
  // magnitude above the gauge directions' numerical zero.
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::VectorXd r = direction(Vec3::Unit(axis), true);
    EXPECT_GT(r.dot(H * r), 10.0) << "rotation about world axis " << axis;
    EXPECT_GT(r.dot(H * r), 100.0 * gauge_max) << "rotation about world axis " << axis;
  }
}

}  // namespace
}  // namespace gpeio::backend

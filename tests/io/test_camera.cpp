// Camera model: round trips, analytic Jacobians vs numeric, Jet projection, failure modes.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "gpeio/core/camera.h"
#include "test_support.h"

namespace gpeio {
namespace {

// The ECD DAVIS240C calibration (calib.txt of every slice; checked against the file below).
CameraModel ecdCamera() { return test::ecdDavis240(); }

// Same intrinsics with typical fisheye (Kannala-Brandt) coefficients.
CameraModel equidistantCamera() {
  CameraModel c = ecdCamera();
  c.distortion = Distortion::Equidistant;
  c.dist = {-0.0136, 0.0123, -0.0142, 0.0043, 0.0};
  return c;
}

std::vector<Vec3> samplePoints(const CameraModel& cam, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, cam.width - 0.5), v(-0.5, cam.height - 0.5),
      z(0.3, 10.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) {
    const Vec3 b = cam.unprojectBearing(Eigen::Vector2d(u(rng), v(rng)));
    pts.push_back(b / b.z() * z(rng));
  }
  pts.push_back(Vec3(0, 0, 2));        // on the optical axis
  pts.push_back(Vec3(1e-10, -2e-10, 1));  // next to it (equidistant small-r branch)
  return pts;
}

TEST(Camera, EcdCalibMatchesFiles) {
  GPEIO_REQUIRE_SHARED_DATA();
  const CameraModel c = ecdCamera();
  for (const char* seq : {"boxes_rotation", "dynamic_rotation", "shapes_translation"}) {
    std::ifstream f(test::sharedDataPath(std::string("ecd/slices/") + seq + "/calib.txt"));
    ASSERT_TRUE(f.good()) << seq;
    double v[9];
    for (double& x : v) ASSERT_TRUE(f >> x);
    EXPECT_EQ(v[0], c.fx);
    EXPECT_EQ(v[1], c.fy);
    EXPECT_EQ(v[2], c.cx);
    EXPECT_EQ(v[3], c.cy);
    EXPECT_EQ(v[4], c.dist[0]);
    EXPECT_EQ(v[5], c.dist[1]);
    EXPECT_EQ(v[6], c.dist[2]);
    EXPECT_EQ(v[7], c.dist[3]);
    EXPECT_EQ(v[8], c.dist[4]);
  }
}

void checkRoundTripOverImage(const CameraModel& cam) {
  double worst = 0;
  for (double v = -0.5; v <= cam.height - 0.5; v += 0.5) {
    for (double u = -0.5; u <= cam.width - 0.5; u += 0.5) {
      const Eigen::Vector2d uv(u, v);
      const Eigen::Vector2d xn = cam.undistortToNormalized(uv);
      Eigen::Vector2d uv2;
      ASSERT_TRUE(cam.project(Vec3(xn[0], xn[1], 1.0) * 3.0, &uv2));
      worst = std::max(worst, (uv2 - uv).norm());
    }
  }
  EXPECT_LT(worst, 1e-9) << distortionName(cam.distortion);
  // And the other direction: point -> pixel -> normalised equals the point's x/z, y/z.
  for (const Vec3& p : samplePoints(cam, 500, 7)) {
    Eigen::Vector2d uv;
    ASSERT_TRUE(cam.project(p, &uv));
    const Eigen::Vector2d xn = cam.undistortToNormalized(uv);
    EXPECT_NEAR(xn[0], p.x() / p.z(), 1e-11);
    EXPECT_NEAR(xn[1], p.y() / p.z(), 1e-11);
  }
}

TEST(Camera, RoundTripRadTanOverImage) { checkRoundTripOverImage(ecdCamera()); }
TEST(Camera, RoundTripEquidistantOverImage) { checkRoundTripOverImage(equidistantCamera()); }
TEST(Camera, RoundTripPinhole) {
  CameraModel c = ecdCamera();
  c.distortion = Distortion::None;
  checkRoundTripOverImage(c);
}

TEST(Camera, RadTanDistortionIsSignificant) {
  // Guards against a silently-ignored distortion: the ECD corner moves by many pixels.
  CameraModel c = ecdCamera(), pin = ecdCamera();
  pin.distortion = Distortion::None;
  const Eigen::Vector2d corner(0, 0);
  const Eigen::Vector2d a = c.undistortToNormalized(corner), b = pin.undistortToNormalized(corner);
  EXPECT_GT((a - b).norm() * c.fx, 20.0);
}

void checkJacobians(const CameraModel& cam) {
  for (const Vec3& p : samplePoints(cam, 50, 11)) {
    Eigen::Vector2d uv;
    Eigen::Matrix<double, 2, 3> J;
    ASSERT_TRUE(cam.project(p, &uv, &J));
    const Eigen::MatrixXd Jn = test::numericJacobian(
        [&](const Eigen::VectorXd& d) {
          Eigen::Vector2d q;
          cam.project(p + d, &q);
          return Eigen::VectorXd(q - uv);
        },
        3, 1e-7);
    EXPECT_LT((J - Jn).norm(), 1e-5 * (1 + J.norm())) << "p=" << p.transpose() << "\nJ=\n"
                                                       << J << "\nJn=\n" << Jn;
    const Eigen::Vector2d xn(p.x() / p.z(), p.y() / p.z());
    Eigen::Matrix2d Jd;
    const Eigen::Vector2d xd = cam.distortNormalized(xn, &Jd);
    const Eigen::MatrixXd Jdn = test::numericJacobian(
        [&](const Eigen::VectorXd& d) {
          return Eigen::VectorXd(cam.distortNormalized(xn + d) - xd);
        },
        2, 1e-7);
    EXPECT_LT((Jd - Jdn).norm(), 1e-7) << "xn=" << xn.transpose();
  }
}

TEST(Camera, ProjectJacobianRadTan) { checkJacobians(ecdCamera()); }
TEST(Camera, ProjectJacobianEquidistant) { checkJacobians(equidistantCamera()); }
TEST(Camera, ProjectJacobianPinhole) {
  CameraModel c = ecdCamera();
  c.distortion = Distortion::None;
  checkJacobians(c);
}

void checkJet(const CameraModel& cam) {
  using J3 = ceres::Jet<double, 3>;
  for (const Vec3& p : samplePoints(cam, 50, 13)) {
    Eigen::Vector2d uv;
    Eigen::Matrix<double, 2, 3> J;
    ASSERT_TRUE(cam.project(p, &uv, &J));
    const Vec3T<double> pd = p;
    const Eigen::Vector2d uvd = cam.projectT<double>(pd);
    EXPECT_NEAR((uvd - uv).norm(), 0.0, 1e-12);
    Vec3T<J3> pj(J3(p.x(), 0), J3(p.y(), 1), J3(p.z(), 2));
    const Eigen::Matrix<J3, 2, 1> uvj = cam.projectT<J3>(pj);
    for (int r = 0; r < 2; ++r) {
      EXPECT_NEAR(uvj[r].a, uv[r], 1e-12);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(uvj[r].v[c], J(r, c), 1e-9 * (1 + std::abs(J(r, c))));
    }
  }
}

TEST(Camera, ProjectTJetMatchesRadTan) { checkJet(ecdCamera()); }
TEST(Camera, ProjectTJetMatchesEquidistant) { checkJet(equidistantCamera()); }

TEST(Camera, ProjectRejectsPointsBehind) {
  const CameraModel c = ecdCamera();
  Eigen::Vector2d uv(-7, -7);
  EXPECT_FALSE(c.project(Vec3(0.1, 0.1, 1e-7), &uv));
  EXPECT_FALSE(c.project(Vec3(0.1, 0.1, -1), &uv));
  EXPECT_EQ(uv, Eigen::Vector2d(-7, -7));
  EXPECT_TRUE(c.project(Vec3(0.0, 0.0, 1.0), &uv));
  EXPECT_NEAR(uv[0], c.cx, 1e-12);  // optical axis hits the principal point
  EXPECT_NEAR(uv[1], c.cy, 1e-12);
}

TEST(Camera, UnprojectBearingIsUnitAndReprojects) {
  for (const CameraModel& c : {ecdCamera(), equidistantCamera()}) {
    for (const Eigen::Vector2d& uv : {Eigen::Vector2d(0, 0), Eigen::Vector2d(239, 179),
                                     Eigen::Vector2d(120.3, 40.7)}) {
      const Vec3 b = c.unprojectBearing(uv);
      EXPECT_NEAR(b.norm(), 1.0, 1e-15);
      EXPECT_GT(b.z(), 0.0);
      Eigen::Vector2d uv2;
      ASSERT_TRUE(c.project(b * 4.2, &uv2));
      EXPECT_LT((uv2 - uv).norm(), 1e-9);
    }
  }
}

TEST(Camera, UndistortThrowsWhenNotInvertible) {
  CameraModel c = ecdCamera();
  c.dist = {-1.0, 0.0, 0.0, 0.0, 0.0};  // r (1 - r^2) folds over at r = 1/sqrt(3): max r_d 0.385
  EXPECT_NO_THROW(c.undistortToNormalized(Eigen::Vector2d(c.cx + 0.2 * c.fx, c.cy)));
  try {
    c.undistortToNormalized(Eigen::Vector2d(c.cx + 0.6 * c.fx, c.cy));
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("undistortToNormalized"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ecdCamera().undistortToNormalized(Eigen::Vector2d(std::nan(""), 3)),
               std::runtime_error);
}

TEST(Camera, InImageUsesPixelCentreConvention) {
  const CameraModel c = ecdCamera();
  EXPECT_TRUE(c.inImage({0, 0}));
  EXPECT_TRUE(c.inImage({-0.5, -0.5}));
  EXPECT_FALSE(c.inImage({-0.51, 10}));
  EXPECT_TRUE(c.inImage({239.49, 179.49}));
  EXPECT_FALSE(c.inImage({239.5, 100}));
  EXPECT_FALSE(c.inImage({100, 179.5}));
  EXPECT_FALSE(c.inImage({2, 100}, 3.0));
  EXPECT_TRUE(c.inImage({2.5, 100}, 3.0));
}

TEST(Camera, DistortionNamesAndValidate) {
  EXPECT_EQ(distortionFromName("radtan"), Distortion::RadTan);
  EXPECT_EQ(distortionFromName("radial-tangential"), Distortion::RadTan);
  EXPECT_EQ(distortionFromName("equidistant"), Distortion::Equidistant);
  EXPECT_EQ(distortionFromName("none"), Distortion::None);
  EXPECT_THROW(distortionFromName("fov"), std::runtime_error);
  EXPECT_STREQ(distortionName(Distortion::Equidistant), "equidistant");
  EXPECT_NO_THROW(ecdCamera().validate());
  CameraModel bad = ecdCamera();
  bad.fx = 0;
  try {
    bad.validate("calib.txt:1");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("calib.txt:1: ", 0), 0u) << e.what();
  }
}

TEST(Camera, ModelsCompareEqualOnlyWhenEveryParameterMatches) {
  const CameraModel a = ecdCamera();
  EXPECT_TRUE(a == ecdCamera());
  EXPECT_FALSE(a == equidistantCamera());
  CameraModel b = a;
  b.dist[4] += 1e-12;  // the pipeline undistorts once only for the very model the back-end uses
  EXPECT_TRUE(a != b);
  b = a;
  b.height += 1;
  EXPECT_FALSE(a == b);
  b = a;
  b.cy = std::nextafter(a.cy, 1e9);
  EXPECT_FALSE(a == b);
}

}  // namespace
}  // namespace gpeio

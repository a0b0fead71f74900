// The rendered geometry agrees with CameraModel: where points land (< 0.1 px, with and
// without the ECD radtan distortion, with supersampling) and the linear depth values.
#include <gtest/gtest.h>

#include <iostream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "render_test_utils.h"

namespace gpeio::sim {
namespace {

using testing::asset;
using testing::castToPlane;
using testing::ecdCamera;
using testing::facingCamera;

// A float TIFF ramp: texel x holds (x + 0.5) / n, so bilinear magnification returns exactly
// the texture coordinate s (away from the wrap-around at s = 0 and 1). Float files are linear.
std::string writeRamp(int n) {
  cv::Mat m(8, n, CV_32F);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < n; ++x) m.at<float>(y, x) = (x + 0.5f) / n;
  const std::string path = gpeio::test::makeTempDir("render_ramp") + "/ramp.tiff";
  if (!cv::imwrite(path, m)) throw std::runtime_error("cannot write " + path);
  return path;
}

struct RampCase {
  bool distorted;
  int supersample;
  double tilt_deg;    // rotation of the plane about the camera's y axis
  double spin_deg;    // rotation of the plane about its normal (90: ramp along image y)
  bool exact = true;  // exact_magnification; false = llvmpipe's filter (documented ~0.1 texel)
};

class RampProjection : public ::testing::TestWithParam<RampCase> {};

// Every pixel's intensity is the texture coordinate of the surface point it sees; comparing
// it with the coordinate of the ray CameraModel casts through the pixel centre measures the
// projection error of the whole image in pixels.
TEST_P(RampProjection, EveryPixelSeesWhereCameraModelLooks) {
  const RampCase rc = GetParam();
  const CameraModel cam = ecdCamera(rc.distorted);
  // 128 texels over 4 m: every texel covers >= 2 px, so the (exact, float) magnification
  // filter is used; llvmpipe's fixed-function minification filter is only good to ~0.1 texel.
  const int n = 128;
  MeshInstance plane;
  plane.mesh_path = asset("plane.obj");
  plane.texture = writeRamp(n);
  plane.scale = 4.0;
  const double d2r = M_PI / 180.0;
  plane.T_w_m = SE3d(SO3d::exp(Vec3(0, rc.tilt_deg * d2r, 0)) * facingCamera() *
                         SO3d::exp(Vec3(0, 0, rc.spin_deg * d2r)),
                     Vec3(0.1, -0.05, 1.2));
  RendererConfig cfg;
  cfg.supersample = rc.supersample;
  cfg.exact_magnification = rc.exact;  // true: measure geometry, not llvmpipe's filter weights
  auto r = makeOsmesaRenderer({plane}, cam, cfg);
  ImageF I, D;
  const SE3d T_w_c;
  r->render(T_w_c, I, D);
  ASSERT_EQ(I.width, cam.width);
  ASSERT_EQ(I.height, cam.height);
  double max_err = 0, sum_err = 0;
  int count = 0;
  auto sAt = [&](double u, double v, double* s) {
    Eigen::Vector3d p_m;
    double z;
    if (!castToPlane(cam, T_w_c, plane, Eigen::Vector2d(u, v), &p_m, &z)) return false;
    *s = p_m.x() + 0.5;  // the ramp runs along the model x axis, whatever the spin
    return std::abs(p_m.y()) < 0.45;  // inside the plane, away from its silhouette
  };
  for (int y = 1; y < cam.height - 1; ++y)
    for (int x = 1; x < cam.width - 1; ++x) {
      double s, sxp, sxm, syp, sym;
      if (!sAt(x, y, &s)) continue;
      if (s < 0.03 || s > 0.97) continue;  // away from the GL_REPEAT wrap-around
      // Ramp gradient in texture units per pixel (central differences of the ray cast);
      // |I - s| / |grad s| is the distance to where the rendered value would be right.
      if (!sAt(x + 0.5, y, &sxp) || !sAt(x - 0.5, y, &sxm) || !sAt(x, y + 0.5, &syp) ||
          !sAt(x, y - 0.5, &sym))
        continue;
      const double slope = std::hypot(sxp - sxm, syp - sym);
      ASSERT_GT(slope, 1e-5);
      const double err_px = std::abs(I.at(x, y) - s) / slope;
      max_err = std::max(max_err, err_px);
      sum_err += err_px;
      ++count;
    }
  ASSERT_GT(count, cam.width * cam.height / 2);
  RecordProperty("max_err_px", std::to_string(max_err));
  // Hardware filter: 128 texels over 4 m at 1.2 m is ~5 px/texel, 0.1 texel ~ 0.5 px.
  EXPECT_LT(max_err, rc.exact ? 0.1 : 0.6) << "mean " << sum_err / count;
  EXPECT_LT(sum_err / count, rc.exact ? 0.02 : 0.2);
}

INSTANTIATE_TEST_SUITE_P(Cases, RampProjection,
                         ::testing::Values(RampCase{false, 1, 0, 0}, RampCase{false, 1, 0, 90},
                                           RampCase{false, 1, 35, 0}, RampCase{true, 1, 0, 0},
                                           RampCase{true, 1, 0, 90}, RampCase{true, 1, 35, 90},
                                           RampCase{true, 2, 20, 0}, RampCase{false, 3, 20, 90},
                                           RampCase{true, 1, 0, 0, false}));

// A small smooth bright dot (Gaussian texture, magnified so it is filtered exactly) at known
// 3-D points: its intensity centroid is where project() puts its centre.
TEST(RenderGeometry, DotCentroidMatchesProjection) {
  cv::Mat g(16, 16, CV_32F);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      g.at<float>(y, x) = std::exp(-((x - 7.5) * (x - 7.5) + (y - 7.5) * (y - 7.5)) / (2 * 2.5 * 2.5));
  const std::string dot_tex = gpeio::test::makeTempDir("render_dot") + "/dot.tiff";
  ASSERT_TRUE(cv::imwrite(dot_tex, g));
  for (bool distorted : {false, true})
    for (int s : {1, 2}) {
      const CameraModel cam = ecdCamera(distorted);
      std::vector<MeshInstance> dots;
      const std::vector<Vec3> centres = {{0, 0, 1.5}, {0.35, 0.25, 1.5}, {-0.45, -0.3, 1.4}, {-0.5, 0.4, 1.6}};
      for (const Vec3& c : centres) {
        MeshInstance m;
        m.mesh_path = asset("plane.obj");
        m.texture = dot_tex;
        m.scale = 0.15;  // ~20 px, 16 texels: magnified
        m.T_w_m = SE3d(facingCamera(), c);
        dots.push_back(m);
      }
      RendererConfig cfg;
      cfg.supersample = s;
      cfg.exact_magnification = true;
      auto r = makeOsmesaRenderer(dots, cam, cfg);
      ImageF I, D;
      r->render(SE3d(), I, D);
      for (const Vec3& c : centres) {
        Eigen::Vector2d uv;
        ASSERT_TRUE(cam.project(c, &uv));
        double sw = 0, sx = 0, sy = 0;
        for (int y = int(uv.y()) - 14; y <= int(uv.y()) + 14; ++y)
          for (int x = int(uv.x()) - 14; x <= int(uv.x()) + 14; ++x) {
            ASSERT_TRUE(x >= 0 && y >= 0 && x < I.width && y < I.height);
            sw += I.at(x, y);
            sx += I.at(x, y) * x;
            sy += I.at(x, y) * y;
          }
        ASSERT_GT(sw, 10.0);
        EXPECT_NEAR(sx / sw, uv.x(), 0.1) << "distorted " << distorted << " s " << s;
        EXPECT_NEAR(sy / sw, uv.y(), 0.1) << "distorted " << distorted << " s " << s;
      }
    }
}

// Depth is the camera-frame z of the surface (metres), 0 without geometry, also after the
// distortion remap and supersampling.
TEST(RenderGeometry, DepthIsCameraZOfTheSurface) {
  for (bool distorted : {false, true})
    for (int s : {1, 2})
      for (double tilt : {0.0, 40.0}) {
        const CameraModel cam = ecdCamera(distorted);
        MeshInstance plane;
        plane.mesh_path = asset("plane.obj");
        plane.scale = 1.5;
        plane.T_w_m = SE3d(SO3d::exp(Vec3(0.2, tilt * M_PI / 180, 0)) * facingCamera(), Vec3(0.3, 0.1, 2.5));
        RendererConfig cfg;
        cfg.supersample = s;
        auto r = makeOsmesaRenderer({plane}, cam, cfg);
        ImageF I, D;
        const SE3d T_w_c(SO3d::exp(Vec3(0.02, -0.03, 0.1)), Vec3(0.05, 0, -0.2));
        r->render(T_w_c, I, D);
        int inside = 0, outside = 0;
        double max_rel = 0;
        for (int y = 0; y < cam.height; ++y)
          for (int x = 0; x < cam.width; ++x) {
            Eigen::Vector3d p_m;
            double z;
            const bool hit = castToPlane(cam, T_w_c, plane, Eigen::Vector2d(x, y), &p_m, &z);
            const double margin = 0.03;  // stay away from the silhouette
            if (hit && std::abs(p_m.x()) < 0.5 - margin && std::abs(p_m.y()) < 0.5 - margin) {
              max_rel = std::max(max_rel, std::abs(D.at(x, y) - z) / z);
              ++inside;
            } else if (!hit || std::abs(p_m.x()) > 0.5 + margin || std::abs(p_m.y()) > 0.5 + margin) {
              EXPECT_EQ(D.at(x, y), 0.f);
              EXPECT_EQ(I.at(x, y), 0.f);
              ++outside;
            }
          }
        EXPECT_GT(inside, 2000);
        EXPECT_GT(outside, 2000);
        EXPECT_LT(max_rel, 1e-4) << "distorted " << distorted << " s " << s << " tilt " << tilt;
      }
}

// Per-instance pose and scale, and a moving camera: the front face of a scaled, shifted box.
TEST(RenderGeometry, InstancePoseScaleAndCameraPose) {
  const CameraModel cam = ecdCamera(true);
  MeshInstance box;
  box.mesh_path = asset("box.obj");
  box.scale = 0.5;
  box.T_w_m = SE3d(SO3d::exp(Vec3(0, 0, 0.3)), Vec3(0.2, -0.1, 3.0));
  auto r = makeOsmesaRenderer({box}, cam, RendererConfig());
  const SE3d T_w_c(SO3d::exp(Vec3(0, 0.05, 0)), Vec3(0.3, 0.0, 0.0));
  ImageF I, D;
  r->render(T_w_c, I, D);
  // The face z_m = -0.5 of the box faces the camera at world z = 3 - 0.25.
  const Vec3 face_w = box.T_w_m * Vec3(0.05, 0.1, -0.25);  // model (0.1, 0.2, -0.5) scaled
  ASSERT_NEAR(face_w.z(), 2.75, 1e-12);
  const Vec3 p_c = T_w_c.inverse() * face_w;
  Eigen::Vector2d uv;
  ASSERT_TRUE(cam.project(p_c, &uv));
  const int x = int(std::lround(uv.x())), y = int(std::lround(uv.y()));
  // Re-cast through the pixel centre (not uv itself) for an exact reference depth.
  const Vec3 b = cam.unprojectBearing(Eigen::Vector2d(x, y));
  const Vec3 o_w = T_w_c.translation(), d_w = T_w_c.rotationMatrix() * b;
  const double t = (2.75 - o_w.z()) / d_w.z();
  EXPECT_NEAR(D.at(x, y), t * b.z(), 1e-4);
  EXPECT_FLOAT_EQ(I.at(x, y), 1.0f);  // constant albedo, ambient 1, no texture
}

// Mesh vertices and edges (the silhouette, no texture involved) land where CameraModel::project
// puts them. A white quad on black, rendered with 4x4 supersampling (area coverage), is
// compared with its exact coverage (16x16 rays per pixel cast with CameraModel) in small
// windows on each edge near both ends: the covered-area difference divided by the edge length
// in the window is the edge's normal displacement there. Each vertex is the intersection of
// two such edges (about 90 degrees apart), so its error is below sqrt(2) x that displacement;
// asserted < 0.1 px with and without the ECD radtan distortion.
TEST(RenderGeometry, MeshVerticesProjectWithinATenthOfAPixel) {
  for (bool distorted : {false, true}) {
    const CameraModel cam = ecdCamera(distorted);
    MeshInstance quad;
    quad.mesh_path = asset("plane.obj");
    quad.scale = 1.0;
    quad.T_w_m = SE3d(SO3d::exp(Vec3(0.2, -0.25, 0.35)) * facingCamera(), Vec3(0.1, 0.0, 2.0));
    RendererConfig cfg;
    cfg.supersample = 4;
    auto r = makeOsmesaRenderer({quad}, cam, cfg);
    const SE3d T_w_c;  // identity
    ImageF I, D;
    r->render(T_w_c, I, D);
    auto coverage = [&](int x, int y) {
      constexpr int n = 16;
      int in = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          Eigen::Vector3d p_m;
          double z;
          const Eigen::Vector2d uv(x + (i + 0.5) / n - 0.5, y + (j + 0.5) / n - 0.5);
          in += castToPlane(cam, T_w_c, quad, uv, &p_m, &z) && std::abs(p_m.x()) <= 0.5 &&
                std::abs(p_m.y()) <= 0.5;
        }
      return double(in) / (n * n);
    };
    const Vec3 corners_m[4] = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}};
    double worst = 0;
    for (int e = 0; e < 4; ++e) {
      const Vec3 a = quad.T_w_m * (quad.scale * corners_m[e]);
      const Vec3 b = quad.T_w_m * (quad.scale * corners_m[(e + 1) % 4]);
      Eigen::Vector2d ua, ub;
      ASSERT_TRUE(cam.project(a, &ua) && cam.project(b, &ub));
      ASSERT_TRUE(cam.inImage(ua, 8) && cam.inImage(ub, 8)) << ua.transpose() << " " << ub.transpose();
      for (double f : {0.2, 0.8}) {
        // The projected edge point and the local edge direction (both via CameraModel).
        Eigen::Vector2d c, c2;
        ASSERT_TRUE(cam.project(a + f * (b - a), &c) && cam.project(a + (f + 0.01) * (b - a), &c2));
        const Eigen::Vector2d dir = (c2 - c).normalized();
        const int h = 4, cx = int(std::lround(c.x())), cy = int(std::lround(c.y()));
        double area_r = 0, area_e = 0;
        for (int y = cy - h; y <= cy + h; ++y)
          for (int x = cx - h; x <= cx + h; ++x) {
            area_r += I.at(x, y);
            area_e += coverage(x, y);
          }
        // Length of a straight edge through (near) the window centre inside the 9x9 px window.
        const double len = (2 * h + 1) / std::max(std::abs(dir.x()), std::abs(dir.y()));
        const double disp = std::abs(area_r - area_e) / len;
        worst = std::max(worst, disp);
        EXPECT_LT(disp, 0.07) << "distorted " << distorted << " edge " << e << " at " << f;
      }
    }
    EXPECT_GT(worst, 0.0);  // the comparison is not vacuous (sampling differs slightly)
    std::cout << "distorted " << distorted << ": worst edge displacement " << worst << " px\n";
  }
}

}  // namespace
}  // namespace gpeio::sim

// The CPU planar back-end (RendererBackend::CpuPlanar) against the OSMesa renderer it
// replaces for single planar meshes: images (log intensity), depth, projection, events,
// determinism, back-end selection and its errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gpeio/sim/event_sim.h"
#include "gpeio/sim/scene.h"
#include "render_planar.h"
#include "render_test_utils.h"

namespace gpeio::sim {
namespace {

using testing::asset;
using testing::castToPlane;
using testing::ecdCamera;
using testing::facingCamera;

constexpr double kD2R = M_PI / 180.0;

/// The poster scene's surface: plane.obj with the procedural poster texture, scale w metres,
/// turned by tilt_deg about the camera y axis, centred at c (camera at the origin, +z view).
MeshInstance poster(double w, double tilt_deg, const Vec3& c) {
  MeshInstance m;
  m.mesh_path = asset("plane.obj");
  m.texture = "procedural:poster:3";
  m.scale = w;
  m.T_w_m = SE3d(SO3d::exp(Vec3(0, tilt_deg * kD2R, 0)) * facingCamera(), c);
  return m;
}

struct Diff {
  double mean_signed = 0, mean_abs = 0, p99 = 0, max_depth_rel = 0;
  int both = 0, mismatched_coverage = 0, lod_max_px = 0;
};

/// Log-intensity difference (log(1e-3 + I), the event model's) over all pixels, depth
/// relative difference where both have geometry and the 3x3 neighbourhood too (away from the
/// outline, where GL uses the nearest virtual pixel).
Diff compare(const ImageF& Ia, const ImageF& Da, const ImageF& Ib, const ImageF& Db) {
  Diff d;
  std::vector<double> diffs;
  const int W = Ia.width, H = Ia.height;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      diffs.push_back(std::abs(std::log(1e-3 + Ia.at(x, y)) - std::log(1e-3 + Ib.at(x, y))));
      const bool ga = Da.at(x, y) > 0, gb = Db.at(x, y) > 0;
      d.mismatched_coverage += ga != gb;
      if (!ga || !gb || x == 0 || y == 0 || x == W - 1 || y == H - 1) continue;
      bool interior = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          interior = interior && Da.at(x + dx, y + dy) > 0 && Db.at(x + dx, y + dy) > 0;
      if (!interior) continue;
      ++d.both;
      d.max_depth_rel = std::max(d.max_depth_rel, std::abs(Da.at(x, y) / Db.at(x, y) - 1.0));
    }
  d.mean_abs = std::accumulate(diffs.begin(), diffs.end(), 0.0) / diffs.size();
  for (size_t i = 0; i < Ia.data.size(); ++i)
    d.mean_signed += (std::log(1e-3 + Ia.data[i]) - std::log(1e-3 + Ib.data[i])) / Ia.data.size();
  std::sort(diffs.begin(), diffs.end());
  d.p99 = diffs[size_t(0.99 * (diffs.size() - 1))];
  return d;
}

struct PoseCase {
  const char* name;
  double width_m, tilt_deg;
  Vec3 centre;
  bool expect_background;  // the outline is in view
  double tol_mean, tol_p99;  // log-intensity tolerances (measured, see below)
};

class CpuVsGl : public ::testing::TestWithParam<PoseCase> {};

// Tolerances (log(1e-3 + I), all pixels): measured mean |d| / 99th percentile / signed mean
// (with the back-end's LOD bias 0.25): frontal 0.017 / 0.18 / 0.000, oblique60 0.023 / 0.19 /
// -0.006, close 0.0055 / 0.099 / -0.003, far_lod3 (LOD ~3) 0.038 / 0.24 / -0.023, edge 0.027 /
// 0.16 / -0.018. The bounds are 1.5x those. The difference is mostly the GL path's bilinear
// remap of its virtual pinhole image, a sub-pixel blur the CPU path has not (the LOD bias
// stands in for it when minified; smallest difference where the texture is magnified,
// "close"), plus llvmpipe's per-quad LOD; the poster's dark, high-contrast detail makes log
// differences large where one side is near 0. Depth agrees to float rounding (4e-7 relative).
TEST_P(CpuVsGl, LogIntensityAndDepthAgree) {
  const PoseCase pc = GetParam();
  const CameraModel cam = ecdCamera(true);
  const std::vector<MeshInstance> scene = {poster(pc.width_m, pc.tilt_deg, pc.centre)};
  RendererConfig cfg;
  auto gl = makeOsmesaRenderer(scene, cam, cfg);
  auto cpu = makeCpuPlanarRenderer(scene, cam, cfg);
  ImageF Ig, Dg, Ic, Dc;
  gl->render(SE3d(), Ig, Dg);
  cpu->render(SE3d(), Ic, Dc);
  ASSERT_EQ(Ic.width, cam.width);
  ASSERT_EQ(Dc.height, cam.height);
  const Diff d = compare(Ic, Dc, Ig, Dg);
  int background = 0;
  for (float z : Dc.data) background += z == 0.f;
  std::cout << pc.name << ": mean dlogI " << d.mean_signed << ", mean |dlogI| " << d.mean_abs << ", p99 " << d.p99
            << ", depth max rel " << d.max_depth_rel << " over " << d.both
            << " px, coverage mismatch " << d.mismatched_coverage << " px, background "
            << background << " px\n";
  EXPECT_LT(d.mean_abs, pc.tol_mean);
  EXPECT_LT(std::abs(d.mean_signed), 0.6 * pc.tol_mean);  // bias bounded (measured <= 0.45x)
  EXPECT_LT(d.p99, pc.tol_p99);
  EXPECT_GT(d.both, 2000);
  EXPECT_LT(d.max_depth_rel, 1e-4);
  if (pc.expect_background) {
    EXPECT_GT(background, 500);
    EXPECT_LT(d.mismatched_coverage, 2 * (cam.width + cam.height));  // outline pixels only
  } else {
    EXPECT_EQ(background, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Poses, CpuVsGl,
    ::testing::Values(PoseCase{"frontal", 5.0, 0, Vec3(0, 0, 1.0), false, 0.026, 0.28},
                      PoseCase{"oblique60", 5.0, 60, Vec3(0, 0, 1.2), true, 0.035, 0.28},
                      PoseCase{"close", 5.0, 10, Vec3(0.1, 0, 0.3), false, 0.0085, 0.15},
                      PoseCase{"far_lod3", 5.0, 0, Vec3(0, 0, 8.0), true, 0.058, 0.36},
                      PoseCase{"edge", 1.0, 25, Vec3(0.45, 0.2, 1.0), true, 0.041, 0.24}),
    [](const ::testing::TestParamInfo<PoseCase>& i) { return std::string(i.param.name); });

// A float ramp texture (texel x holds (x + 0.5) / n): every plane pixel's intensity is the
// texture coordinate s of the surface point it sees, so |I - s| / |grad s| is the distance (px)
// from where CameraModel puts that point (the OSMesa test's measure, geometry_test.cpp).
TEST(CpuPlanar, EveryPixelSeesWhereCameraModelLooks) {
  cv::Mat m(8, 128, CV_32F);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m.at<float>(y, x) = (x + 0.5f) / m.cols;
  const std::string ramp = gpeio::test::makeTempDir("cpu_planar_ramp") + "/ramp.tiff";
  ASSERT_TRUE(cv::imwrite(ramp, m));
  for (bool distorted : {false, true})
    for (double tilt : {0.0, 35.0}) {
      const CameraModel cam = ecdCamera(distorted);
      MeshInstance plane = poster(4.0, tilt, Vec3(0.1, -0.05, 1.2));
      plane.texture = ramp;
      auto r = makeCpuPlanarRenderer({plane}, cam);
      ImageF I, D;
      r->render(SE3d(), I, D);
      double max_err = 0;
      int count = 0;
      auto sAt = [&](double u, double v, double* s) {
        Eigen::Vector3d p_m;
        double z;
        if (!castToPlane(cam, SE3d(), plane, Eigen::Vector2d(u, v), &p_m, &z)) return false;
        *s = p_m.x() + 0.5;
        return std::abs(p_m.y()) < 0.45 && *s > 0.03 && *s < 0.97;
      };
      for (int y = 1; y < cam.height - 1; ++y)
        for (int x = 1; x < cam.width - 1; ++x) {
          double s, sxp, sxm, syp, sym;
          if (!sAt(x, y, &s) || !sAt(x + 0.5, y, &sxp) || !sAt(x - 0.5, y, &sxm) ||
              !sAt(x, y + 0.5, &syp) || !sAt(x, y - 0.5, &sym))
            continue;
          max_err = std::max(max_err, std::abs(I.at(x, y) - s) / std::hypot(sxp - sxm, syp - sym));
          ++count;
        }
      ASSERT_GT(count, cam.width * cam.height / 2);
      EXPECT_LT(max_err, 0.02) << "distorted " << distorted << " tilt " << tilt;  // GL: < 0.1 (exact filter)
    }
}

// A corner of the plane (a known vertex) lands where CameraModel::project puts it: the
// geometry mask's corner pixel neighbourhood is split exactly at the projected point.
TEST(CpuPlanar, PlaneCornerAtProjection) {
  const CameraModel cam = ecdCamera(true);
  // 1 m plane at 1.5 m, tilted; its model corners (-0.5, 0.5) and (0.5, 0.5) are in view
  MeshInstance plane = poster(1.0, 20, Vec3(0.25, 0.3, 1.5));
  auto r = makeCpuPlanarRenderer({plane}, cam);
  ImageF I, D;
  r->render(SE3d(), I, D);
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(-0.5, 0.5), Eigen::Vector2d(0.5, 0.5)}) {
    const Vec3 p_c = plane.T_w_m * (plane.scale * Vec3(c.x(), c.y(), 0));
    Eigen::Vector2d uv;
    ASSERT_TRUE(cam.project(p_c, &uv));
    ASSERT_TRUE(uv.x() > 4 && uv.y() > 4 && uv.x() < cam.width - 5 && uv.y() < cam.height - 5) << uv;
    // Every pixel centre's coverage must agree with the exact ray cast (ray-plane + inside).
    for (int y = int(uv.y()) - 3; y <= int(uv.y()) + 3; ++y)
      for (int x = int(uv.x()) - 3; x <= int(uv.x()) + 3; ++x) {
        Eigen::Vector3d p_m;
        double z;
        const bool hit = castToPlane(cam, SE3d(), plane, Eigen::Vector2d(x, y), &p_m, &z) &&
                         std::abs(p_m.x()) <= 0.5 && std::abs(p_m.y()) <= 0.5;
        const double margin = std::min(0.5 - std::abs(p_m.x()), 0.5 - std::abs(p_m.y()));
        if (std::abs(margin) < 1e-5) continue;  // on the edge to float precision
        EXPECT_EQ(D.at(x, y) > 0, hit) << x << "," << y << " corner at " << uv.transpose();
        if (hit) {
          EXPECT_NEAR(D.at(x, y), z, 1e-5 * z);
        }
      }
  }
}

// Events from renders of both back-ends along the same short motion (0.3 s, 1 ms steps,
// a 6-DoF wobble in front of the poster): counts within 2.5 % (measured +1.5 %) and per-pixel
// counts correlated (measured 0.96).
TEST(CpuPlanar, EventStreamsAgreeWithOsmesa) {
  const CameraModel cam = ecdCamera(true);
  const std::vector<MeshInstance> scene = {poster(5.0, 15, Vec3(0, 0, 1.2))};
  auto gl = makeOsmesaRenderer(scene, cam);
  auto cpu = makeCpuPlanarRenderer(scene, cam);
  EventSimConfig ec;
  ec.C_pos = 0.33;
  ec.C_neg = 0.25;
  ec.refractory_ns = 1350000;
  ec.seed = 7;
  std::vector<int> count[2];
  std::uint64_t total[2] = {0, 0};
  Renderer* rs[2] = {gl.get(), cpu.get()};
  for (int b = 0; b < 2; ++b) {
    EventSimulator ev(cam.width, cam.height, ec);
    count[b].assign(size_t(cam.width) * cam.height, 0);
    ImageF I, D;
    std::vector<Event> out;
    for (int k = 0; k <= 300; ++k) {
      const double t = k * 1e-3;
      const SE3d T_w_c(SO3d::exp(Vec3(0.05 * std::sin(20 * t), 0.08 * std::sin(13 * t), 0.1 * t)),
                       Vec3(0.05 * std::sin(9 * t), 0.03 * t, 0.0));
      rs[b]->render(T_w_c, I, D);
      if (k == 0) {
        ev.reset(0, I);
        continue;
      }
      out.clear();
      ev.addSample(fromSeconds(t), I, &out);
      for (const Event& e : out) ++count[b][size_t(e.y) * cam.width + e.x];
      total[b] += out.size();
    }
  }
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  const double n = double(count[0].size());
  for (size_t i = 0; i < count[0].size(); ++i) {
    const double a = count[0][i], b = count[1][i];
    sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
  }
  const double corr = (sab - sa * sb / n) / std::sqrt((saa - sa * sa / n) * (sbb - sb * sb / n));
  std::cout << "events osmesa " << total[0] << ", cpu_planar " << total[1] << " (ratio "
            << double(total[1]) / double(total[0]) << "), per-pixel count correlation " << corr << "\n";
  ASSERT_GT(total[0], 100000u);
  EXPECT_NEAR(double(total[1]) / double(total[0]), 1.0, 0.025);
  EXPECT_GT(corr, 0.9);
}

// Same pose and seed -> bit-identical images and events from two CPU renderers.
TEST(CpuPlanar, Deterministic) {
  const CameraModel cam = ecdCamera(true);
  const std::vector<MeshInstance> scene = {poster(5.0, 30, Vec3(0.2, 0, 1.0))};
  auto a = makeCpuPlanarRenderer(scene, cam), b = makeCpuPlanarRenderer(scene, cam);
  const SE3d T(SO3d::exp(Vec3(0.1, -0.2, 0.05)), Vec3(0.05, 0.02, -0.1));
  ImageF Ia, Da, Ib, Db;
  a->render(T, Ia, Da);
  b->render(T, Ib, Db);
  EXPECT_EQ(Ia.data, Ib.data);
  EXPECT_EQ(Da.data, Db.data);
  // renderNearest: the same intensity, cells = the minimum of render()'s depth
  NearestDepthGrid near, ref;
  near.cell = ref.cell = 16;
  ImageF In;
  a->renderNearest(T, In, &near);
  EXPECT_EQ(In.data, Ia.data);
  reduceNearestDepth(Da, &ref);
  EXPECT_EQ(near.z_min, ref.z_min);
  EXPECT_EQ(near.overall, ref.overall);
}

TEST(CpuPlanar, SelectionAndErrors) {
  EXPECT_EQ(rendererBackendFromName("cpu_planar"), RendererBackend::CpuPlanar);
  EXPECT_EQ(std::string(rendererBackendName(RendererBackend::Osmesa)), "osmesa");
  try {
    rendererBackendFromName("vulkan");
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("auto, osmesa, cpu_planar"), std::string::npos) << e.what();
  }
  const std::vector<MeshInstance> one = {poster(2.0, 0, Vec3(0, 0, 1))};
  RendererConfig cfg;
  EXPECT_EQ(cfg.backend, RendererBackend::Osmesa);  // the default (simulator/README.md 2a)
  EXPECT_EQ(selectRendererBackend(one, cfg), RendererBackend::Osmesa);
  cfg.backend = RendererBackend::Auto;
  EXPECT_EQ(selectRendererBackend(one, cfg), RendererBackend::CpuPlanar);
  MeshInstance box;
  box.mesh_path = asset("box.obj");
  box.texture = "procedural:box:1";
  std::string why;
  EXPECT_FALSE(cpuPlanarQualifies({box}, cfg, &why));
  EXPECT_NE(why.find("not planar"), std::string::npos) << why;
  EXPECT_EQ(selectRendererBackend({box}, cfg), RendererBackend::Osmesa);
  EXPECT_EQ(selectRendererBackend({one[0], one[0]}, cfg), RendererBackend::Osmesa);
  cfg.max_anisotropy = 4;  // GL only
  EXPECT_EQ(selectRendererBackend(one, cfg), RendererBackend::Osmesa);
  cfg = RendererConfig();
  cfg.backend = RendererBackend::CpuPlanar;
  EXPECT_THROW(makeRenderer({box}, ecdCamera(false), cfg), std::runtime_error);
  // Scene files: the key is validated and an unusable cpu_planar names file and key.
  const std::string scenes = gpeio::test::sourceDir() + "/scenes/";
  SceneLoadOptions opt;
  opt.overrides = {{"renderer.backend", "bogus"}};
  try {
    loadScene(scenes + "shapes.yaml", opt);
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("shapes.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("renderer.backend"), std::string::npos) << m;
  }
  opt.overrides = {{"renderer.backend", "cpu_planar"}};
  EXPECT_EQ(loadScene(scenes + "shapes.yaml", opt).renderer.backend, RendererBackend::CpuPlanar);
  try {
    loadScene(scenes + "boxes.yaml", opt);
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("boxes.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("renderer.backend"), std::string::npos) << m;
    EXPECT_NE(m.find("meshes"), std::string::npos) << m;
  }
  // The effective scene round-trips the key.
  const SceneConfig sc = loadScene(scenes + "shapes.yaml", opt);
  EXPECT_NE(sceneToYaml(sc).find("backend: cpu_planar"), std::string::npos);
}

// The pyramid is glGenerateMipmap's: 2x2 box averages for even sizes, down to 1x1.
TEST(CpuPlanar, MipPyramidIsBoxFilter) {
  ImageF t(8, 4);
  for (size_t i = 0; i < t.data.size(); ++i) t.data[i] = float((i * 37) % 11) / 10.f;
  const auto lv = detail::buildMipPyramid(t, true);
  ASSERT_EQ(lv.size(), 4u);  // 8x4, 4x2, 2x1, 1x1
  EXPECT_EQ(lv[1].width, 4);
  EXPECT_EQ(lv[2].height, 1);
  EXPECT_EQ(lv[3].width, 1);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      const double box = (t.at(2 * x, 2 * y) + t.at(2 * x + 1, 2 * y) + t.at(2 * x, 2 * y + 1) +
                          t.at(2 * x + 1, 2 * y + 1)) / 4.0;
      EXPECT_NEAR(lv[1].texels[size_t(y) * 4 + x], box, 1e-6);
    }
  EXPECT_EQ(detail::buildMipPyramid(t, false).size(), 1u);
}

}  // namespace
}  // namespace gpeio::sim

// Renderer::renderNearest: the same intensity as render(), and per-cell nearest depths that
// are tight lower bounds of render()'s depth image (the simulator's flow bound relies on it),
// for the OSMesa back-end and for the default implementation (reduceNearestDepth).
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "render_test_utils.h"

namespace gpeio::sim {
namespace {

using testing::asset;
using testing::ecdCamera;
using testing::facingCamera;

/// Exact per-cell minimum of a depth image (0 = no geometry), the reference.
float cellMin(const ImageF& D, int cell, int cx, int cy) {
  float m = 0;
  for (int y = cy * cell; y < std::min(D.height, (cy + 1) * cell); ++y)
    for (int x = cx * cell; x < std::min(D.width, (cx + 1) * cell); ++x) {
      const float z = D.at(x, y);
      if (z > 0 && (m == 0 || z < m)) m = z;
    }
  return m;
}

/// A tilted textured plane partly in view (background in some cells) and a box in front.
std::vector<MeshInstance> scene() {
  MeshInstance plane;
  plane.mesh_path = asset("plane.obj");
  plane.texture = "procedural:poster:3";
  plane.scale = 1.2;
  plane.T_w_m = SE3d(SO3d::exp(Vec3(0.3, 0.6, 0)) * facingCamera(), Vec3(0.5, 0.1, 2.0));
  MeshInstance box;
  box.mesh_path = asset("box.obj");
  box.texture = "procedural:box:1";
  box.scale = 0.3;
  box.T_w_m = SE3d(SO3d::exp(Vec3(0.4, 0.2, 0.1)), Vec3(-0.3, 0.2, 1.2));
  return {plane, box};
}

void checkGrid(const NearestDepthGrid& g, const ImageF& D, const char* what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(g.cols, (D.width + g.cell - 1) / g.cell);
  ASSERT_EQ(g.rows, (D.height + g.cell - 1) / g.cell);
  int empty = 0, full = 0, tight = 0;
  float overall = 0;
  for (int cy = 0; cy < g.rows; ++cy)
    for (int cx = 0; cx < g.cols; ++cx) {
      const float ref = cellMin(D, g.cell, cx, cy), z = g.at(cx, cy);
      if (ref == 0) {
        // Nothing there to bound; a cell next to a silhouette may see its neighbour's depth
        // (the back-end reads the pinhole pixels around the cell), far cells see none.
        empty += z == 0.f;
        continue;
      }
      ++full;
      overall = overall == 0 ? ref : std::min(overall, ref);
      ASSERT_GT(z, 0.f) << "cell " << cx << "," << cy;
      EXPECT_LE(z, ref) << "cell " << cx << "," << cy;  // a lower bound ...
      tight += z > 0.97f * ref;                          // ... and a tight one off the edges
    }
  EXPECT_GT(empty, 3);
  EXPECT_GT(full, 50);
  EXPECT_GT(tight, 0.85 * full);
  EXPECT_LE(g.overall, overall);
  EXPECT_GT(g.overall, 0.95f * overall);
}

TEST(RenderNearest, SameIntensityAndBoundsDepthOfRender) {
  for (bool distorted : {false, true})
    for (int s : {1, 2}) {
      const CameraModel cam = ecdCamera(distorted);
      RendererConfig cfg;
      cfg.supersample = s;
      auto r = makeOsmesaRenderer(scene(), cam, cfg);
      const SE3d T_w_c(SO3d::exp(Vec3(0.02, -0.05, 0.1)), Vec3(0.05, 0, -0.1));
      ImageF I, D, I2, I3;
      r->render(T_w_c, I, D);
      for (int cell : {16, 7}) {
        NearestDepthGrid g;
        g.cell = cell;
        r->renderNearest(T_w_c, I2, &g);
        ASSERT_EQ(I2.data.size(), I.data.size());
        for (std::size_t i = 0; i < I.data.size(); ++i) ASSERT_EQ(I2.data[i], I.data[i]) << i;
        checkGrid(g, D, distorted ? "distorted" : "pinhole");
        // the base-class implementation (render + reduceNearestDepth) agrees with the image
        NearestDepthGrid g2;
        g2.cell = cell;
        r->Renderer::renderNearest(T_w_c, I3, &g2);
        for (int k = 0; k < g2.cols * g2.rows; ++k)
          EXPECT_EQ(g2.z_min[k], cellMin(D, cell, k % g2.cols, k / g2.cols));
      }
    }
}

// A single planar mesh is drawn without the depth test (render_osmesa.cpp): the same images
// as with it (forced here by a second, invisible mesh behind the camera).
TEST(RenderNearest, SinglePlaneWithoutDepthTestIsUnchanged) {
  const std::vector<MeshInstance> one = {scene()[0]};
  std::vector<MeshInstance> two = one;
  MeshInstance hidden = scene()[1];
  hidden.T_w_m = SE3d(SO3d(), Vec3(0, 0, -5));  // behind the camera (z < 0)
  two.push_back(hidden);
  const CameraModel cam = ecdCamera(true);
  auto r1 = makeOsmesaRenderer(one, cam, RendererConfig());
  auto r2 = makeOsmesaRenderer(two, cam, RendererConfig());
  EXPECT_NE(r1->info().find("no depth test"), std::string::npos);
  EXPECT_EQ(r2->info().find("no depth test"), std::string::npos);
  for (double a : {0.0, 0.2, -0.3}) {
    const SE3d T_w_c(SO3d::exp(Vec3(0.02, a, 0.1)), Vec3(0.05, 0, -0.1));
    ImageF I1, D1, I2, D2;
    r1->render(T_w_c, I1, D1);
    r2->render(T_w_c, I2, D2);
    int lit = 0;
    for (std::size_t i = 0; i < I1.data.size(); ++i) {
      ASSERT_NEAR(I1.data[i], I2.data[i], 1e-6) << i;
      ASSERT_NEAR(D1.data[i], D2.data[i], 1e-6) << i;
      lit += D1.data[i] > 0;
    }
    EXPECT_GT(lit, 3000);  // the plane covers part of the view at every pose
  }
}

// The footprint stencil (RendererConfig::footprint_mask) against the plain reference that
// shades every virtual pixel: bit-identical intensity, depth and nearest-depth cells, with
// and without the depth test (plane + box / plane alone), distorted and supersampled.
TEST(RenderNearest, FootprintMaskGivesTheUnmaskedImagesBitForBit) {
  for (bool both : {true, false})
    for (int s : {1, 2}) {
      SCOPED_TRACE(std::string(both ? "plane + box" : "plane") + ", supersample " + std::to_string(s));
      std::vector<MeshInstance> meshes = scene();
      if (!both) meshes.pop_back();
      RendererConfig plain, masked;
      plain.supersample = masked.supersample = s;
      plain.footprint_mask = false;
      auto r0 = makeOsmesaRenderer(meshes, ecdCamera(true), plain);
      auto r1 = makeOsmesaRenderer(meshes, ecdCamera(true), masked);
      EXPECT_EQ(r0->info().find("footprint mask"), std::string::npos) << r0->info();
      EXPECT_NE(r1->info().find("footprint mask"), std::string::npos) << r1->info();
      for (double a : {0.0, 0.25, -0.4}) {
        const SE3d T_w_c(SO3d::exp(Vec3(0.02, a, 0.1)), Vec3(0.05, 0, -0.1));
        ImageF I0, D0, I1, D1;
        r0->render(T_w_c, I0, D0);
        r1->render(T_w_c, I1, D1);
        EXPECT_EQ(I0.data, I1.data);
        EXPECT_EQ(D0.data, D1.data);
        NearestDepthGrid g0, g1;
        r0->renderNearest(T_w_c, I0, &g0);
        r1->renderNearest(T_w_c, I1, &g1);
        EXPECT_EQ(I0.data, I1.data);
        EXPECT_EQ(g0.z_min, g1.z_min);
        EXPECT_EQ(g0.overall, g1.overall);
      }
    }
}

// renderDeferred + resolve (the simulator resolves in its event thread while the render
// thread goes on): each buffer resolved after later renders still gives renderNearest's
// intensity of its own pose, bit for bit, with and without a nearest-depth grid, for the
// OSMesa back-end and the CPU planar one (the default implementations).
TEST(RenderNearest, DeferredRendersResolvedLaterGiveRenderNearestsImagesBitForBit) {
  for (RendererBackend backend : {RendererBackend::Osmesa, RendererBackend::CpuPlanar}) {
    SCOPED_TRACE(rendererBackendName(backend));
    std::vector<MeshInstance> meshes = scene();
    if (backend == RendererBackend::CpuPlanar) meshes.pop_back();  // one plane
    RendererConfig cfg;
    cfg.backend = backend;
    auto r = makeRenderer(meshes, ecdCamera(true), cfg);
    const auto pose = [](int k) {
      const double angles[] = {0.0, 0.25, -0.4};
      return SE3d(SO3d::exp(Vec3(0.02, angles[k], 0.1)), Vec3(0.05, 0, -0.1));
    };
    std::vector<ImageF> ref(3);
    std::vector<NearestDepthGrid> ref_grids(3), grids(3);
    for (int k = 0; k < 3; ++k) r->renderNearest(pose(k), ref[k], &ref_grids[k]);
    std::vector<DeferredIntensity> raw(3);
    for (int k = 0; k < 3; ++k) r->renderDeferred(pose(k), &raw[k], k == 1 ? nullptr : &grids[k]);
    for (int k = 2; k >= 0; --k) {  // each after the later renders
      ImageF I;
      r->resolve(&raw[k], I);
      ASSERT_EQ(I.width, ref[k].width);
      ASSERT_EQ(I.height, ref[k].height);
      EXPECT_EQ(I.data, ref[k].data) << "pose " << k;
      if (k != 1) {
        EXPECT_EQ(grids[k].z_min, ref_grids[k].z_min) << "pose " << k;
        EXPECT_EQ(grids[k].overall, ref_grids[k].overall) << "pose " << k;
      }
    }
    EXPECT_NE(ref[0].data, ref[2].data);  // the poses give different images
  }
}

TEST(RenderNearest, RejectsBadGrid) {
  auto r = makeOsmesaRenderer(scene(), ecdCamera(true), RendererConfig());
  ImageF I;
  NearestDepthGrid g;
  g.cell = 0;
  EXPECT_THROW(r->renderNearest(SE3d(), I, &g), std::runtime_error);
  EXPECT_THROW(r->renderNearest(SE3d(), I, nullptr), std::runtime_error);
  ImageF D(4, 4);
  EXPECT_THROW(reduceNearestDepth(D, &g), std::runtime_error);
}

}  // namespace
}  // namespace gpeio::sim

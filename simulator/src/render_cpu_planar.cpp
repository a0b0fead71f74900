// CPU planar implementation of Renderer (RendererBackend::CpuPlanar, see renderer.h).
//
// What it reproduces of the GL path (render_osmesa.cpp) and how:
//   * Geometry: every output pixel (and supersample) has its undistorted bearing r = (x, y, 1)
//     precomputed once (CameraModel::undistortToNormalized, the rays the GL remap samples).
//     Per pose the plane, its outline edges and its texture-coordinate map are expressed in
//     the camera frame, so per pixel t = d / (n . r) (= camera z, since r_z = 1), the outline
//     half-planes and the texture coordinates are h0 + t (h . r): no division but one.
//     A pixel shows the plane iff z_near <= t <= z_far (GL clipping) and inside the outline.
//   * Texture: GL_REPEAT, trilinear (GL_LINEAR_MIPMAP_LINEAR; GL_LINEAR on level 0 when
//     magnified, or always without mipmaps), float weights; levels as glGenerateMipmap
//     (buildMipPyramid). LOD per the GL spec: lambda = log2 rho, rho = max(|d(s,t)/dx|,
//     |d(s,t)/dy|) in texels per pixel of the VIRTUAL pinhole image GL rasterises (the remap
//     plan's, scaled by supersample and the distortion magnification), from the analytic
//     derivatives of the ray-plane map at the pixel (llvmpipe: finite differences per 2x2 quad;
//     measured agreement in tests/sim_render/test_render_cpu_planar.cpp), plus kLodBias.
//   * Shading: clamp(albedo * texel * (ambient + diffuse |n . l|), 0, 1); background and depth 0
//     where no plane. Depth = camera z of the hit at the pixel centre (exact; GL interpolates
//     1/z in the virtual image, identical on a plane up to float rounding).
//   * Not reproduced: the remap's bilinear resampling of the virtual image (a slight blur of
//     the GL image, < 1 virtual pixel; approximated by kLodBias), llvmpipe's per-quad LOD,
//     anisotropic filtering (such configs do not qualify), exact_magnification (the CPU filter
//     is always float-exact).
//   * Speed: the geometry loops vectorise (SSE2; LOD with a polynomial log2); outline edges
//     are tested only on spans (strip rows) whose bearing box they cross (classifySpan); the
//     trilinear sampler is 4-wide SSE2 (render_planar_sampler.h; scalar without SSE2, same
//     results), in vertical strips; renderNearest reduces the depth rows on the fly
//     (reports/simulator/bench_sim.md, rounds 3 and 4).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "gpeio/sim/renderer.h"
#include "render_camera.h"
#include "render_planar.h"
#include "render_planar_sampler.h"

namespace gpeio::sim {
namespace {

using detail::PlanarSurface;

constexpr int kMaxEdges = 32;
constexpr int kStrip = 48;  // columns per strip (renderImages; 16-240 measured the same)
// LOD bias standing in for the GL path's bilinear remap of its virtual image (a blur the
// direct distorted-pixel sampling does not have). Measured against OSMesa on the five poses of
// test_render_cpu_planar.cpp: bias 0 (the plain GL rule) mean |d log I| 0.006-0.044, 99th
// percentile 0.10-0.38, events +2.9 %; 0.25: 0.006-0.038, 0.10-0.24, +1.5 % (best image
// agreement on every pose); 0.5: 0.006-0.040, 0.10-0.27, -1.0 %.
constexpr float kLodBias = 0.25f;
constexpr std::int32_t kTinyBits = 0x0DA24260;  // bits of 1e-30f

inline std::int32_t bitsOf(float f) {
  std::int32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}
inline float floatOf(std::int32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

/// log2 of a positive normal float given by its bits b, to 1.1e-4 absolute: x = m 2^e with m in
/// [sqrt(1/2), sqrt(2)) from integer arithmetic (0x3F3504F3 = bits of sqrt(1/2)) and a degree-4
/// polynomial in m - 1 (least-max-error fit). Vectorises with SSE2. The LOD only needs ~1e-3
/// (llvmpipe's own log2 is coarser; an error e moves the trilinear weight by e).
inline float fastLog2Bits(std::int32_t bits) {
  const std::int32_t b = bits - 0x3F3504F3;
  const float f = floatOf((b & 0x007FFFFF) + 0x3F3504F3) - 1.0f;
  const float p = f * (1.44176149f + f * (-0.72490293f + f * (0.51749378f + f * -0.32962191f)));
  return float(b >> 23) + p;  // arithmetic shift (C++20; GCC/Clang always)
}

/// Per-pose constants in the camera frame (float), see the header comment.
struct PoseConsts {
  float N[3], dn;        // t = dn / (N . r)
  float GU[3], U0;       // s in level-0 texels: U0 + t (GU . r)
  float GV[3], V0;
  float inv_dn;
  int nedges = 0;
  float H[kMaxEdges][3], H0[kMaxEdges];  // inside: H0 + t (H . r) >= 0
  // The same test where t > 0 as a linear form in the bearing: G . r >= 0 with
  // G = sign(dn) (H0 N + dn H) (H0 + t (H . r) = (G . r) / |N . r|), and the coefficients of a
  // bound on the magnitude of its terms, |H0| |N|.|r| + |dn| |H|.|r| (per axis), for the margin.
  double G[kMaxEdges][3], B[kMaxEdges][3];
};

/// Bounding box of the bearings of one span (one row of one strip, all supersamples).
struct SpanBox {
  float x0, x1, y0, y1;
};

class CpuPlanarRenderer final : public Renderer {
 public:
  CpuPlanarRenderer(const std::vector<MeshInstance>& meshes, const CameraModel& camera,
                    const RendererConfig& cfg)
      : cam_(camera), cfg_(cfg) {
    if (!(cfg.z_near > 0) || !(cfg.z_far > cfg.z_near))
      throw std::runtime_error("renderer: need 0 < z_near < z_far");
    std::string why;
    if (!detail::analysePlanarScene(meshes, cfg, &surf_, &why))
      throw std::runtime_error("renderer: backend cpu_planar cannot render this scene: " + why);
    // The plan validates the camera as the GL path does and gives the virtual pinhole whose
    // pixels GL's LOD is computed in.
    const detail::RemapPlan plan = detail::makeRemapPlan(camera, cfg.supersample);
    virt_ = plan.virt;
    inv_fx2_ = float(1.0 / (virt_.fx * virt_.fx));
    inv_fy2_ = float(1.0 / (virt_.fy * virt_.fy));
    if (!surf_.texture.empty()) {
      const std::vector<detail::MipLevel> pyr = detail::buildMipPyramid(loadTexture(surf_.texture), cfg.mipmaps);
      tex_w_ = pyr[0].width;
      tex_h_ = pyr[0].height;
      atlas_ = detail::TexAtlas(pyr);
    }
    const int W = cam_.width, H = cam_.height, s = cfg.supersample;
    ss_ = s * s;
    const size_t np = size_t(W) * H;
    bx_.resize(np * ss_);
    by_.resize(np * ss_);
    auto xn = [&](double u, double v) {
      if (cam_.distortion == Distortion::None) return Eigen::Vector2d((u - cam_.cx) / cam_.fx, (v - cam_.cy) / cam_.fy);
      return cam_.undistortToNormalized(Eigen::Vector2d(u, v));
    };
    for (int ky = 0; ky < s; ++ky)
      for (int kx = 0; kx < s; ++kx)
        for (int y = 0; y < H; ++y)
          for (int x = 0; x < W; ++x) {
            const Eigen::Vector2d b = xn(x + (kx + 0.5) / s - 0.5, y + (ky + 0.5) / s - 0.5);
            const size_t i = size_t(ky * s + kx) * np + size_t(y) * W + x;
            bx_[i] = float(b.x());
            by_[i] = float(b.y());
          }
    if (s > 1) {
      cbx_.resize(np);
      cby_.resize(np);
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          const Eigen::Vector2d b = xn(x, y);
          cbx_[size_t(y) * W + x] = float(b.x());
          cby_[size_t(y) * W + x] = float(b.y());
        }
    }
    // bearing box of every span (strip x row), over all supersamples and the centres
    const int nstrips = (W + kStrip - 1) / kStrip;
    boxes_.resize(size_t(nstrips) * H);
    for (int j = 0; j < nstrips; ++j)
      for (int y = 0; y < H; ++y) {
        SpanBox b{INFINITY, -INFINITY, INFINITY, -INFINITY};
        const auto add = [&](const std::vector<float>& vx, const std::vector<float>& vy, size_t i) {
          b.x0 = std::min(b.x0, vx[i]), b.x1 = std::max(b.x1, vx[i]);
          b.y0 = std::min(b.y0, vy[i]), b.y1 = std::max(b.y1, vy[i]);
        };
        for (int x = j * kStrip; x < std::min(W, (j + 1) * kStrip); ++x) {
          for (int k = 0; k < ss_; ++k) add(bx_, by_, size_t(k) * np + size_t(y) * W + x);
          if (s > 1) add(cbx_, cby_, size_t(y) * W + x);
        }
        boxes_[size_t(j) * H + y] = b;
      }
    const size_t wr = size_t(W + 3) / 4 * 4;  // the SSE2 sampler reads groups of 4
    for (std::vector<float>* r : {&row_t_, &row_u_, &row_v_, &row_l_, &row_acc_, &row_tex_}) r->assign(wr, 0.f);
    row_m_.assign(wr, 0);
  }

  void render(const SE3d& T_w_c, ImageF& intensity, ImageF& depth) override {
    const Clock::time_point c0 = Clock::now();
    resize(depth);
    renderImages(T_w_c, intensity, &depth, nullptr);
    timings_.draw_s += seconds(c0, Clock::now());
    ++timings_.renders;
  }

  void renderNearest(const SE3d& T_w_c, ImageF& intensity, NearestDepthGrid* near) override {
    detail::checkNearestGrid(near, "Renderer::renderNearest");
    const Clock::time_point c0 = Clock::now();
    renderImages(T_w_c, intensity, nullptr, near);  // cells from exactly render()'s depths
    timings_.draw_s += seconds(c0, Clock::now());
    ++timings_.renders;
  }

  const CameraModel& camera() const override { return cam_; }
  RenderTimings timings() const override { return timings_; }
  std::string info() const override {
    std::ostringstream os;
    os << "cpu_planar (ray-plane, float trilinear"
       << (cfg_.mipmaps ? "" : " off: bilinear level 0") << "); LOD in virtual pinhole "
       << virt_.width << "x" << virt_.height << " (fx " << virt_.fx << "), output " << cam_.width
       << "x" << cam_.height << ", supersample " << cfg_.supersample << ", "
       << surf_.edges.size() << " outline edges, texture "
       << (atlas_.levels.empty() ? std::string("none")
                                 : std::to_string(tex_w_) + "x" + std::to_string(tex_h_) + ", " +
                                       std::to_string(atlas_.levels.size()) + " levels")
       << ", sampler " << (useSimd() ? "SSE2" : "scalar");
    return os.str();
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  }
  void resize(ImageF& img) const {
    if (img.width != cam_.width || img.height != cam_.height ||
        img.data.size() != size_t(cam_.width) * cam_.height)
      img = ImageF(cam_.width, cam_.height);
  }

  PoseConsts poseConstants(const SE3d& T_w_c) const {
    const Eigen::Matrix3d R_c_w = T_w_c.rotationMatrix().transpose();
    const Eigen::Vector3d o = T_w_c.translation(), rel = o - surf_.p0_w;
    const Eigen::Vector3d N = R_c_w * surf_.n_w, E1 = R_c_w * surf_.e1_w, E2 = R_c_w * surf_.e2_w;
    const double a0 = surf_.e1_w.dot(rel), b0 = surf_.e2_w.dot(rel), dn = -surf_.n_w.dot(rel);
    PoseConsts pc;
    const auto put = [](float* dst, const Eigen::Vector3d& v) {
      for (int k = 0; k < 3; ++k) dst[k] = float(v[k]);
    };
    put(pc.N, N);
    pc.dn = float(dn);
    pc.inv_dn = float(1.0 / dn);  // inf for a camera on the plane: every pixel misses anyway
    const double tw = tex_w_, th = tex_h_;
    const auto& M = surf_.uv_of_ab;
    put(pc.GU, tw * (M(0, 0) * E1 + M(0, 1) * E2));
    pc.U0 = float(tw * (M(0, 0) * a0 + M(0, 1) * b0 + M(0, 2)));
    put(pc.GV, th * (M(1, 0) * E1 + M(1, 1) * E2));
    pc.V0 = float(th * (M(1, 0) * a0 + M(1, 1) * b0 + M(1, 2)));
    pc.nedges = int(surf_.edges.size());
    for (int e = 0; e < pc.nedges; ++e) {
      const Eigen::Vector3d& k = surf_.edges[size_t(e)];
      put(pc.H[e], k.x() * E1 + k.y() * E2);
      pc.H0[e] = float(k.x() * a0 + k.y() * b0 + k.z());
      const Eigen::Vector3d h = k.x() * E1 + k.y() * E2;
      const double h0 = k.x() * a0 + k.y() * b0 + k.z(), sg = dn < 0 ? -1.0 : 1.0;
      for (int c = 0; c < 3; ++c) {
        pc.G[e][c] = sg * (h0 * N[c] + dn * h[c]);
        pc.B[e][c] = std::abs(h0 * N[c]) + std::abs(dn * h[c]);
      }
    }
    return pc;
  }

  /// Ray-plane geometry of one row of bearings into row_t_ and row_m_ (and, if uv, the
  /// texture coordinates in level-0 texels and the LOD into row_u_, row_v_, row_l_).
  /// Plain loops over arrays that the compiler vectorises.
  void geometryRow(const PoseConsts& pc, const float* __restrict bx, const float* __restrict by,
                   int W, bool uv) {
    float* __restrict t = row_t_.data();
    std::int32_t* __restrict m = row_m_.data();
    const float zn = float(cfg_.z_near), zf = float(cfg_.z_far);
    const float n0 = pc.N[0], n1 = pc.N[1], n2 = pc.N[2], dn = pc.dn;
    for (int i = 0; i < W; ++i) {
      const float ti = dn / (n0 * bx[i] + n1 * by[i] + n2);
      t[i] = ti;
      m[i] = (ti >= zn) & (ti <= zf);
    }
    for (int k = 0; k < nactive_; ++k) {
      const int e = active_[k];
      const float hx = pc.H[e][0], hy = pc.H[e][1], hz = pc.H[e][2], h0 = pc.H0[e];
      for (int i = 0; i < W; ++i) m[i] &= (h0 + t[i] * (hx * bx[i] + hy * by[i] + hz)) >= 0.f;
    }
    if (!uv) return;
    float* __restrict U = row_u_.data();
    float* __restrict V = row_v_.data();
    float* __restrict L = row_l_.data();
    const float nx = n0 * pc.inv_dn, ny = n1 * pc.inv_dn;
    const float ifx2 = inv_fx2_, ify2 = inv_fy2_;
    const float gu0 = pc.GU[0], gu1 = pc.GU[1], gu2 = pc.GU[2], u0 = pc.U0;
    const float gv0 = pc.GV[0], gv1 = pc.GV[1], gv2 = pc.GV[2], v0 = pc.V0;
    for (int i = 0; i < W; ++i) {
      const float x = bx[i], y = by[i], ti = t[i];
      const float uu = ti * (gu0 * x + gu1 * y + gu2);
      const float vv = ti * (gv0 * x + gv1 * y + gv2);
      U[i] = u0 + uu;
      V[i] = v0 + vv;
      // d(u, v)/d(x, y) of u = U0 + dn (GU . r) / (N . r): t (GU_x - uu N_x / dn) etc.
      const float dux = ti * (gu0 - uu * nx), duy = ti * (gu1 - uu * ny);
      const float dvx = ti * (gv0 - vv * nx), dvy = ti * (gv1 - vv * ny);
      const float rx2 = (dux * dux + dvx * dvx) * ifx2, ry2 = (duy * duy + dvy * dvy) * ify2;
      // max(rx2, ry2, 1e-30) on the bits (non-negative floats order as integers; an integer
      // select keeps the loop vectorisable under -ftrapping-math). NaN (masked pixels only)
      // stays NaN-like garbage, never trapped.
      const std::int32_t bmax = std::max(std::max(bitsOf(rx2), bitsOf(ry2)), kTinyBits);
      L[i] = 0.5f * fastLog2Bits(bmax) + kLodBias;  // 0.5 log2(rho^2)
    }
  }

  bool useSimd() const {
#if defined(__SSE2__)
    return atlas_.simd;
#else
    return false;
#endif
  }

  /// Texture values of the row's plane pixels (row_m_) into row_tex_ (garbage elsewhere).
  void sampleRow(int n) {
    const float *U = row_u_.data(), *V = row_v_.data(), *L = row_l_.data();
#if defined(__SSE2__)
    if (atlas_.simd && atlas_.pot) return atlas_.sampleSimd<true>(n, row_m_.data(), U, V, L, row_tex_.data());
    if (atlas_.simd) return atlas_.sampleSimd<false>(n, row_m_.data(), U, V, L, row_tex_.data());
#endif
    if (atlas_.pot)
      atlas_.sampleScalar<true>(n, row_m_.data(), U, V, L, row_tex_.data());
    else
      atlas_.sampleScalar<false>(n, row_m_.data(), U, V, L, row_tex_.data());
  }

  /// The outline edges the span's pixels must test (active_, nactive_); false if no pixel of
  /// the span can be inside the outline. An edge is skipped when its linear form G . r is
  /// above 1e-3 times the bound of its terms over the span's bearing box (so every per-pixel
  /// float test passes: its rounding is ~1e-7 of that bound, more only where n . r is tiny,
  /// i.e. t beyond ~1000x the plane distance); the span is out when the form is below minus
  /// that margin over the whole box (pixels with t <= 0 are clipped anyway).
  bool classifySpan(const PoseConsts& pc, const SpanBox& b) {
    nactive_ = 0;
    const double X = std::max(std::abs(b.x0), std::abs(b.x1)), Y = std::max(std::abs(b.y0), std::abs(b.y1));
    for (int e = 0; e < pc.nedges; ++e) {
      const double gx = pc.G[e][0], gy = pc.G[e][1], gz = pc.G[e][2];
      const double lo = gz + std::min(gx * b.x0, gx * b.x1) + std::min(gy * b.y0, gy * b.y1);
      const double hi = gz + std::max(gx * b.x0, gx * b.x1) + std::max(gy * b.y0, gy * b.y1);
      const double eps = 1e-3 * (pc.B[e][0] * X + pc.B[e][1] * Y + pc.B[e][2]);
      if (hi < -eps) return false;
      if (lo <= eps) active_[nactive_++] = e;
    }
    return true;
  }

  /// Intensity (resized here) and the depth (if depth: already sized) and/or its nearest
  /// depth grid (if near: the reduceNearestDepth of that depth, computed on the fly) in
  /// vertical strips of kStrip columns, top to bottom: one strip's texels stay in the caches.
  void renderImages(const SE3d& T_w_c, ImageF& intensity, ImageF* depth, NearestDepthGrid* near) {
    const PoseConsts pc = poseConstants(T_w_c);
    const int W = cam_.width, H = cam_.height;
    resize(intensity);
    if (near) {
      near->cols = (W + near->cell - 1) / near->cell;
      near->rows = (H + near->cell - 1) / near->cell;
      near->z_min.assign(size_t(near->cols) * size_t(near->rows), 0.f);
    }
    for (int x0 = 0; x0 < W; x0 += kStrip) {
      const int n = std::min(kStrip, W - x0);
      for (int y = 0; y < H; ++y) {
        const size_t o = size_t(y) * W + x0;
        if (classifySpan(pc, boxes_[size_t(x0 / kStrip) * H + y])) {
          shadeSpan(pc, o, n, &intensity.data[o]);
          if (ss_ > 1) geometryRow(pc, &cbx_[o], &cby_[o], n, false);
        } else {  // outside the outline: background
          std::fill_n(&intensity.data[o], n, cfg_.background);
          std::fill_n(row_m_.begin(), n, 0);
        }
        const float* __restrict t = row_t_.data();
        const std::int32_t* __restrict m = row_m_.data();
        if (depth) {
          float* __restrict d = &depth->data[o];
          for (int x = 0; x < n; ++x) d[x] = floatOf(bitsOf(t[x]) & -m[x]);  // m is 0 or 1
        }
        if (near) reduceRow(near, x0, y, n);
      }
    }
    if (near) {
      near->overall = 0.f;
      for (float z : near->z_min)
        if (z > 0.f && (near->overall == 0.f || z < near->overall)) near->overall = z;
    }
  }

  /// Folds the row's depths (row_t_ where row_m_, pixels x0 .. x0 + n - 1 of row y) into the
  /// grid's cells as reduceNearestDepth does: smallest positive depth, 0 = none yet.
  void reduceRow(NearestDepthGrid* near, int x0, int y, int n) const {
    const int c = near->cell;
    float* cells = near->z_min.data() + size_t(y / c) * size_t(near->cols);
    const float* __restrict t = row_t_.data();
    const std::int32_t* __restrict m = row_m_.data();
    const std::int32_t inf = bitsOf(std::numeric_limits<float>::infinity());
    for (int a = 0; a < n;) {
      const int j = (x0 + a) / c, b = std::min(n, (j + 1) * c - x0);
      std::int32_t mn = inf;  // positive floats order as integers
      for (int x = a; x < b; ++x) mn = std::min(mn, (bitsOf(t[x]) & -m[x]) | (inf & (m[x] - 1)));
      if (mn != inf && (cells[j] == 0.f || floatOf(mn) < cells[j])) cells[j] = floatOf(mn);
      a = b;
    }
  }

  /// n output pixels from pixel index o (one row) of intensity (all supersamples); leaves the
  /// geometry of the last supersample (the pixel centre when supersample == 1) in row_t_ / row_m_.
  void shadeSpan(const PoseConsts& pc, size_t o, int n, float* out) {
    const size_t np = size_t(cam_.width) * cam_.height;
    const float a = surf_.albedo, shade = surf_.shading;
    const std::int32_t bg = bitsOf(cfg_.background);
    float* __restrict acc = row_acc_.data();
    float* __restrict tex = row_tex_.data();
    const std::int32_t* __restrict m = row_m_.data();
    for (int k = 0; k < ss_; ++k) {
      const size_t off = size_t(k) * np + o;
      geometryRow(pc, &bx_[off], &by_[off], n, !atlas_.levels.empty());
      if (atlas_.levels.empty())
        std::fill(row_tex_.begin(), row_tex_.end(), 1.f);
      else
        sampleRow(n);
      for (int x = 0; x < n; ++x) {
        const float v = std::min(1.f, std::max(0.f, (a * tex[x]) * shade));
        const float r = floatOf((bitsOf(v) & -m[x]) | (bg & (m[x] - 1)));  // m is 0 or 1
        acc[x] = k == 0 ? r : acc[x] + r;
      }
    }
    if (ss_ == 1) std::memcpy(out, acc, sizeof(float) * size_t(n));
    if (ss_ > 1) {
      const float inv = 1.f / float(ss_);
      for (int x = 0; x < n; ++x) out[x] = acc[x] * inv;
    }
  }

  CameraModel cam_;
  RendererConfig cfg_;
  PlanarSurface surf_;
  detail::Pinhole virt_;
  float inv_fx2_ = 1.f, inv_fy2_ = 1.f;
  detail::TexAtlas atlas_;        // the mip pyramid (empty: no texture)
  int tex_w_ = 1, tex_h_ = 1;     // level-0 size (1 x 1 without texture)
  int ss_ = 1;
  std::vector<float> bx_, by_;    // bearings of every supersample, [k][y][x]
  std::vector<float> cbx_, cby_;  // pixel-centre bearings (supersample > 1 only)
  std::vector<float> row_t_, row_u_, row_v_, row_l_, row_acc_, row_tex_;
  std::vector<std::int32_t> row_m_;
  std::vector<SpanBox> boxes_;     // [strip][row]
  int active_[kMaxEdges] = {}, nactive_ = 0;  // classifySpan's edges to test
  RenderTimings timings_;
};

}  // namespace

std::unique_ptr<Renderer> makeCpuPlanarRenderer(const std::vector<MeshInstance>& meshes,
                                                const CameraModel& camera,
                                                const RendererConfig& config) {
  return std::make_unique<CpuPlanarRenderer>(meshes, camera, config);
}

}  // namespace gpeio::sim

// Camera geometry of the renderer: GL projection from intrinsics and the distortion /
// supersampling remap (see render_camera.h).
#include "render_camera.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <Eigen/SVD>

namespace gpeio::sim::detail {

Eigen::Matrix4d glProjection(const Pinhole& c, double n, double f) {
  // x_ndc = 2 (u + 0.5) / W - 1 so that pixel i (centre u = i) has window x = i + 0.5;
  // y_ndc = 1 - 2 (v + 0.5) / H so that image row 0 is the top of the GL framebuffer.
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * c.fx / c.width;
  P(0, 2) = 2.0 * (c.cx + 0.5) / c.width - 1.0;
  P(1, 1) = -2.0 * c.fy / c.height;
  P(1, 2) = 1.0 - 2.0 * (c.cy + 0.5) / c.height;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  return P;
}

namespace {

constexpr double kMaxTan = 4.0;
constexpr int kMaxVirtual = 8192;
constexpr double kMargin = 1.5;  // virtual pixels kept around the sampled area

Tap makeTap(const Pinhole& v, double x, double y) {
  // Snap round-off (e.g. 2.9999999 for an exact supersample position) to the integer.
  const double rx = std::round(x), ry = std::round(y);
  if (std::abs(x - rx) < 1e-7) x = rx;
  if (std::abs(y - ry) < 1e-7) y = ry;
  int x0 = static_cast<int>(std::floor(x));
  int y0 = static_cast<int>(std::floor(y));
  x0 = std::clamp(x0, 0, v.width - 2);
  y0 = std::clamp(y0, 0, v.height - 2);
  Tap t;
  t.ax = static_cast<float>(std::clamp(x - x0, 0.0, 1.0));
  t.ay = static_cast<float>(std::clamp(y - y0, 0.0, 1.0));
  t.idx = static_cast<std::int32_t>((v.height - 1 - y0) * v.width + x0);
  return t;
}

}  // namespace

RemapPlan makeRemapPlan(const CameraModel& cam, int s) {
  cam.validate("renderer camera");
  if (s < 1 || s > 8)
    throw std::runtime_error("renderer: supersample must be in [1, 8], got " + std::to_string(s));
  RemapPlan plan;
  plan.out_width = cam.width;
  plan.out_height = cam.height;
  plan.supersample = s;
  const int W = cam.width, H = cam.height;
  // Sub-sample k of pixel u sits at u + (k + 0.5) / s - 0.5.
  auto subOffset = [s](int k) { return (k + 0.5) / s - 0.5; };

  std::vector<Eigen::Vector2d> xn_taps(size_t(W) * H * s * s), xn_centres(size_t(W) * H);
  Pinhole& v = plan.virt;
  if (cam.distortion == Distortion::None) {
    // Scaled copy of the camera: sub-samples land exactly on virtual pixel centres.
    v.width = W * s;
    v.height = H * s;
    v.fx = cam.fx * s;
    v.fy = cam.fy * s;
    v.cx = (cam.cx + 0.5) * s - 0.5;
    v.cy = (cam.cy + 0.5) * s - 0.5;
    plan.identity = (s == 1);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        xn_centres[size_t(y) * W + x] = {(x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy};
        for (int ky = 0; ky < s; ++ky)
          for (int kx = 0; kx < s; ++kx)
            xn_taps[((size_t(y) * W + x) * s + ky) * s + kx] = {
                (x + subOffset(kx) - cam.cx) / cam.fx, (y + subOffset(ky) - cam.cy) / cam.fy};
      }
  } else {
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    double magnification = 1.0;
    auto undistort = [&](double u, double vv) {
      const Eigen::Vector2d xn = cam.undistortToNormalized(Eigen::Vector2d(u, vv));
      if (!xn.allFinite() || std::abs(xn.x()) > kMaxTan || std::abs(xn.y()) > kMaxTan) {
        std::ostringstream os;
        os << "renderer: camera field of view too wide for the pinhole pre-render at pixel ("
           << u << ", " << vv << ")";
        throw std::runtime_error(os.str());
      }
      lo = lo.cwiseMin(xn);
      hi = hi.cwiseMax(xn);
      return xn;
    };
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const Eigen::Vector2d xc = undistort(x, y);
        xn_centres[size_t(y) * W + x] = xc;
        for (int ky = 0; ky < s; ++ky)
          for (int kx = 0; kx < s; ++kx)
            xn_taps[((size_t(y) * W + x) * s + ky) * s + kx] =
                undistort(x + subOffset(kx), y + subOffset(ky));
        if ((x % 8 == 0 || x == W - 1) && (y % 8 == 0 || y == H - 1)) {
          // The virtual image must not be coarser than the output anywhere: scale the
          // virtual focal length by the largest compression of the distortion (<= 2).
          Eigen::Matrix2d J;
          cam.distortNormalized(xc, &J);
          const double smax = Eigen::JacobiSVD<Eigen::Matrix2d>(J).singularValues()(0);
          magnification = std::max(magnification, std::min(2.0, smax));
        }
      }
    v.fx = cam.fx * s * magnification;
    v.fy = cam.fy * s * magnification;
    v.cx = kMargin - v.fx * lo.x();
    v.cy = kMargin - v.fy * lo.y();
    v.width = static_cast<int>(std::ceil(v.fx * (hi.x() - lo.x()) + 2 * kMargin)) + 1;
    v.height = static_cast<int>(std::ceil(v.fy * (hi.y() - lo.y()) + 2 * kMargin)) + 1;
  }
  if (v.width > kMaxVirtual || v.height > kMaxVirtual || v.width < 2 || v.height < 2) {
    std::ostringstream os;
    os << "renderer: virtual pinhole image " << v.width << "x" << v.height
       << " out of range (reduce supersample or field of view)";
    throw std::runtime_error(os.str());
  }
  auto toTap = [&](const Eigen::Vector2d& xn) {
    return makeTap(v, v.fx * xn.x() + v.cx, v.fy * xn.y() + v.cy);
  };
  plan.taps.reserve(xn_taps.size());
  for (const auto& xn : xn_taps) plan.taps.push_back(toTap(xn));
  plan.centres.reserve(xn_centres.size());
  for (const auto& xn : xn_centres) plan.centres.push_back(toTap(xn));
  return plan;
}

namespace {

constexpr float kDepthJump = 0.05f;  // relative depth spread treated as a discontinuity

inline float bilinear(const float* p, int stride, float ax, float ay) {
  const float top = p[0] + ax * (p[1] - p[0]);
  const float bot = p[-stride] + ax * (p[-stride + 1] - p[-stride]);
  return top + ay * (bot - top);
}

inline float inverseToDepth(float w) { return w > 0.f ? 1.f / w : 0.f; }

inline float depthAt(const float* p, int stride, float ax, float ay) {
  // p holds inverse depth w = 1/z (0 = background), which is affine in pinhole pixel
  // coordinates on a plane: interpolate it, one division per output pixel.
  const float w00 = p[0], w10 = p[1], w01 = p[-stride], w11 = p[-stride + 1];
  const float wmin = std::min(std::min(w00, w10), std::min(w01, w11));
  const float wmax = std::max(std::max(w00, w10), std::max(w01, w11));
  if (wmin > 0.f && wmax <= wmin * (1.f + kDepthJump)) {
    const float top = w00 + ax * (w10 - w00);
    const float bot = w01 + ax * (w11 - w01);
    return 1.f / (top + ay * (bot - top));
  }
  // Silhouette or discontinuity (depth spread > kDepthJump): nearest virtual pixel.
  const bool right = ax >= 0.5f, down = ay >= 0.5f;
  return inverseToDepth(down ? (right ? w11 : w01) : (right ? w10 : w00));
}

}  // namespace

void applyRemapIntensity(const RemapPlan& plan, const std::vector<float>& gl_i, ImageF& I) {
  const int W = plan.out_width, H = plan.out_height, vw = plan.virt.width;
  if (I.width != W || I.height != H || I.data.size() != size_t(W) * H) I = ImageF(W, H);
  if (plan.identity) {
    for (int y = 0; y < H; ++y) {
      const size_t src = size_t(H - 1 - y) * W, dst = size_t(y) * W;
      std::copy(gl_i.begin() + src, gl_i.begin() + src + W, I.data.begin() + dst);
    }
    return;
  }
  const int ss = plan.supersample * plan.supersample;
  const size_t n = size_t(W) * H;
  const float* src = gl_i.data();
  float* dst = I.data.data();
  if (ss == 1) {
    for (size_t i = 0; i < n; ++i) {
      const Tap& t = plan.taps[i];
      dst[i] = bilinear(src + t.idx, vw, t.ax, t.ay);
    }
    return;
  }
  const float inv = 1.f / static_cast<float>(ss);
  for (size_t i = 0; i < n; ++i) {
    float acc = 0.f;
    const Tap* t = &plan.taps[i * ss];
    for (int k = 0; k < ss; ++k) acc += bilinear(src + t[k].idx, vw, t[k].ax, t[k].ay);
    dst[i] = acc * inv;
  }
}

void applyRemap(const RemapPlan& plan, const std::vector<float>& gl_i,
                const std::vector<float>& gl_d, ImageF& I, ImageF& D) {
  const int W = plan.out_width, H = plan.out_height, vw = plan.virt.width;
  applyRemapIntensity(plan, gl_i, I);
  if (D.width != W || D.height != H || D.data.size() != size_t(W) * H) D = ImageF(W, H);
  if (plan.identity) {
    for (int y = 0; y < H; ++y) {
      const size_t src = size_t(H - 1 - y) * W, dst = size_t(y) * W;
      for (int x = 0; x < W; ++x) D.data[dst + x] = inverseToDepth(gl_d[src + x]);
    }
    return;
  }
  const size_t n = size_t(W) * H;
  for (size_t i = 0; i < n; ++i) {
    const Tap& c = plan.centres[i];
    D.data[i] = depthAt(&gl_d[c.idx], vw, c.ax, c.ay);
  }
}

std::vector<BufferRect> makeCellRects(const RemapPlan& plan, int cell) {
  if (cell < 1) throw std::runtime_error("renderer: nearest-depth cell must be >= 1");
  const int W = plan.out_width, H = plan.out_height, vw = plan.virt.width;
  const int cols = (W + cell - 1) / cell, rows = (H + cell - 1) / cell;
  std::vector<BufferRect> rects(size_t(cols) * rows);
  std::vector<bool> seen(rects.size(), false);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t ci = size_t(y / cell) * cols + size_t(x / cell);
      if (plan.identity) {
        // plain row flip: output pixel (x, y) is buffer pixel (x, H - 1 - y)
        const int r = H - 1 - y;
        BufferRect& b = rects[ci];
        if (!seen[ci]) b = BufferRect{x, x, r, r};
        b.x0 = std::min(b.x0, x);
        b.x1 = std::max(b.x1, x);
        b.row0 = std::min(b.row0, r);
        b.row1 = std::max(b.row1, r);
        seen[ci] = true;
        continue;
      }
      // depthAt reads idx, idx + 1 (row r) and idx - vw, idx - vw + 1 (row r - 1)
      const int idx = plan.centres[size_t(y) * W + x].idx;
      const int r = idx / vw, c = idx % vw;
      BufferRect& b = rects[ci];
      if (!seen[ci]) b = BufferRect{c, c + 1, r - 1, r};
      b.x0 = std::min(b.x0, c);
      b.x1 = std::max(b.x1, c + 1);
      b.row0 = std::min(b.row0, r - 1);
      b.row1 = std::max(b.row1, r);
      seen[ci] = true;
    }
  return rects;
}

void nearestFromInverseDepth(const RemapPlan& plan, const std::vector<BufferRect>& rects,
                             const std::vector<float>& gl_d, NearestDepthGrid* near) {
  const int cell = near->cell, vw = plan.virt.width;
  near->cols = (plan.out_width + cell - 1) / cell;
  near->rows = (plan.out_height + cell - 1) / cell;
  if (rects.size() != size_t(near->cols) * near->rows)
    throw std::runtime_error("renderer: nearest-depth cells do not match the plan");
  near->z_min.resize(rects.size());
  float w_all = 0.f;
  for (size_t k = 0; k < rects.size(); ++k) {
    const BufferRect& b = rects[k];
    // w >= 0 (0 = background): compare the bits as integers (same order; a loop the
    // compiler vectorises, unlike a float max under the default -ftrapping-math).
    std::int32_t wb = 0;
    for (int r = b.row0; r <= b.row1; ++r) {
      const float* p = gl_d.data() + size_t(r) * vw;
      for (int x = b.x0; x <= b.x1; ++x) {
        std::int32_t v;
        std::memcpy(&v, p + x, sizeof v);
        wb = std::max(wb, v);
      }
    }
    float w;
    std::memcpy(&w, &wb, sizeof w);
    // (1 - 2^-20): margin for the float rounding of depthAt's interpolation
    near->z_min[k] = w > 0.f ? (1.f - 0x1p-20f) / w : 0.f;
    w_all = std::max(w_all, w);
  }
  near->overall = w_all > 0.f ? (1.f - 0x1p-20f) / w_all : 0.f;
}

}  // namespace gpeio::sim::detail

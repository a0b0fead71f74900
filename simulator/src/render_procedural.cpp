// Procedural textures (see makeProceduralTexture in renderer.h). Everything is drawn on a
// float canvas at kSS times the output resolution with OpenCV's integer polygon filler and
// box-downsampled (anti-aliased edges); randomness only from TexRng (seeded mt19937_64).
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "gpeio/sim/renderer.h"
#include "render_assets.h"

namespace gpeio::sim {
namespace {

using detail::TexRng;
constexpr int kSS = 2;        // canvas supersampling
constexpr int kShift = 4;     // sub-pixel bits of the polygon coordinates
constexpr double kPi = 3.14159265358979323846;

/// A float canvas in output-pixel coordinates.
class Canvas {
 public:
  Canvas(int w, int h, float fill) : w_(w), h_(h), m_(h * kSS, w * kSS, CV_32F, cv::Scalar(fill)) {}
  int width() const { return w_; }
  int height() const { return h_; }
  void polygon(const std::vector<cv::Point2d>& pts, float value) {
    std::vector<cv::Point> q;
    for (const auto& p : pts)
      q.emplace_back(int(std::lround(p.x * kSS * (1 << kShift))), int(std::lround(p.y * kSS * (1 << kShift))));
    const cv::Point* data = q.data();
    const int n = int(q.size());
    cv::fillPoly(m_, &data, &n, 1, cv::Scalar(value), cv::LINE_8, kShift);
  }
  void rect(double x0, double y0, double x1, double y1, float v) {
    polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, v);
  }
  /// Regular polygon / ellipse (n >= 24 segments) centred at c, radii rx, ry, rotated by a.
  void ngon(cv::Point2d c, double rx, double ry, double a, int n, float v, double star = 1.0) {
    std::vector<cv::Point2d> pts;
    const int m = star < 1.0 ? 2 * n : n;
    for (int i = 0; i < m; ++i) {
      const double t = 2 * kPi * i / m, r = (star < 1.0 && (i % 2)) ? star : 1.0;
      const double x = r * rx * std::cos(t), y = r * ry * std::sin(t);
      pts.emplace_back(c.x + std::cos(a) * x - std::sin(a) * y, c.y + std::sin(a) * x + std::cos(a) * y);
    }
    polygon(pts, v);
  }
  /// Adds amp * noise (noise at output resolution, nearest-upsampled on the canvas).
  void addNoise(const ImageF& n, float amp) {
    for (int y = 0; y < m_.rows; ++y) {
      float* row = m_.ptr<float>(y);
      for (int x = 0; x < m_.cols; ++x) row[x] += amp * n.data[size_t(y / kSS) * w_ + x / kSS];
    }
  }
  ImageF finish(float lo = 0.02f, float hi = 0.98f) const {
    cv::Mat small;
    cv::resize(m_, small, cv::Size(w_, h_), 0, 0, cv::INTER_AREA);
    ImageF out(w_, h_);
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) out.data[size_t(y) * w_ + x] = std::clamp(small.at<float>(y, x), lo, hi);
    return out;
  }
  /// Pastes an image (output resolution) with its top-left corner at (x0, y0).
  void paste(const ImageF& img, int x0, int y0) {
    for (int y = 0; y < img.height * kSS; ++y)
      for (int x = 0; x < img.width * kSS; ++x) {
        const int cy = y0 * kSS + y, cx = x0 * kSS + x;
        if (cy >= 0 && cy < m_.rows && cx >= 0 && cx < m_.cols)
          m_.at<float>(cy, cx) = img.data[size_t(y / kSS) * img.width + x / kSS];
      }
  }

 private:
  int w_, h_;
  cv::Mat m_;
};

ImageF shapes(std::uint64_t seed, int W) {
  TexRng rng(seed);
  Canvas c(W, W, 0.9f);
  // Jittered 7x7 grid keeps shapes apart like the ECD poster; 7 (not 5) so that, 1 m from a
  // 2 m poster, about 10 shapes of 20-40 px are in view, as in the real shapes slices.
  const int g = 7;
  const double cell = double(W) / g;
  for (int gy = 0; gy < g; ++gy)
    for (int gx = 0; gx < g; ++gx) {
      if (rng.uniform() < 0.25) continue;
      const cv::Point2d ctr((gx + rng.uniform(0.35, 0.65)) * cell, (gy + rng.uniform(0.35, 0.65)) * cell);
      const double r = cell * rng.uniform(0.2, 0.36), a = rng.uniform(0, 2 * kPi);
      const float v = 0.05f;
      switch (rng.integer(0, 6)) {
        case 0: c.ngon(ctr, r, r, 0, 64, v); break;                                // circle
        case 1: c.ngon(ctr, r, r * rng.uniform(0.45, 0.8), a, 64, v); break;       // ellipse
        case 2: c.ngon(ctr, r, r, a, 4, v); break;                                 // square
        case 3: c.ngon(ctr, r, r, a, 3, v); break;                                 // triangle
        case 4: c.ngon(ctr, r, r, a, rng.integer(5, 6), v); break;                 // penta/hexagon
        case 5: c.ngon(ctr, r, r, a, 5, v, 0.45); break;                           // star
        default: {                                                                 // rectangle
          const double h = r * rng.uniform(0.35, 0.6), ca = std::cos(a), sa = std::sin(a);
          std::vector<cv::Point2d> p;
          for (auto [x, y] : {std::pair{-r, -h}, {r, -h}, {r, h}, {-r, h}})
            p.emplace_back(ctr.x + ca * x - sa * y, ctr.y + sa * x + ca * y);
          c.polygon(p, v);
        }
      }
    }
  return c.finish();
}

ImageF poster(std::uint64_t seed, int W, int H) {
  // Dead-leaves model (occluding shapes with power-law sizes: scale-invariant statistics,
  // many edges and corners, like the photo collage of the ECD "poster" sequences) plus
  // multi-scale noise for texture inside the regions. The number of leaves is chosen so the
  // canvas is covered about kCoverage times over (uncovered fraction e^-kCoverage ~ 2 %):
  // with a fixed count, most of a large poster was flat background, which made the
  // simulated event rate several times lower than the real poster's.
  TexRng rng(seed);
  Canvas c(W, H, float(rng.uniform(0.3, 0.7)));
  const double rmin = std::max(2.0, W / 256.0), rmax = W / 5.0;
  // E[r^2] of the density ~ r^-3 on [rmin, rmax]; the shapes below average ~1.65 r^2 area.
  const double er2 = std::log(rmax / rmin) / (0.5 * (1.0 / (rmin * rmin) - 1.0 / (rmax * rmax)));
  constexpr double kCoverage = 4.0;
  const int n = int(std::clamp(kCoverage * double(W) * H / (1.65 * er2), 600.0, 200000.0));
  for (int i = 0; i < n; ++i) {
    // r ~ r^-3 on [rmin, rmax] by inverse CDF of 1/r^2.
    const double u = rng.uniform();
    const double r = 1.0 / std::sqrt(1.0 / (rmin * rmin) - u * (1.0 / (rmin * rmin) - 1.0 / (rmax * rmax)));
    const cv::Point2d ctr(rng.uniform(-0.05, 1.05) * W, rng.uniform(-0.05, 1.05) * H);
    const float v = float(rng.uniform(0.05, 0.95));
    const double a = rng.uniform(0, 2 * kPi);
    switch (rng.integer(0, 3)) {
      case 0: c.ngon(ctr, r, r * rng.uniform(0.3, 1.0), a, 48, v); break;
      case 1: c.ngon(ctr, r, r * rng.uniform(0.3, 1.0), a, 4, v); break;
      case 2: c.ngon(ctr, r, r, a, 3, v); break;
      default: c.ngon(ctr, r, r, a, rng.integer(5, 7), v, rng.uniform(0.4, 0.8)); break;
    }
  }
  c.addNoise(detail::fractalNoise(W, H, rng, W / 4.0, 8, 0.6), 0.12f);
  return c.finish();
}

ImageF stretchedNoise(int W, int H, TexRng& rng, int stretch, double cell, int octaves) {
  const ImageF n = detail::fractalNoise(std::max(2, W / stretch), H, rng, cell, octaves, 0.55);
  ImageF out(W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double gx = std::min(double(n.width - 1), double(x) / stretch);
      const int x0 = std::min(int(gx), n.width - 2);
      const double f = gx - x0;
      out.data[size_t(y) * W + x] =
          float((1 - f) * n.data[size_t(y) * n.width + x0] + f * n.data[size_t(y) * n.width + x0 + 1]);
    }
  return out;
}

ImageF wood(std::uint64_t seed, int W) {
  TexRng rng(seed);
  const int H = W, rows = 8;
  const double ph = double(H) / rows;
  const ImageF grain = stretchedNoise(W, H, rng, 12, H / 16.0, 5);
  ImageF out(W, H);
  for (int r = 0; r < rows; ++r) {
    double x = -rng.uniform(0, W * 0.8);
    while (x < W) {
      const double len = rng.uniform(0.5, 1.2) * W, tone = rng.uniform(0.3, 0.6);
      const double freq = rng.uniform(6, 14) / ph, phase = rng.uniform(0, 10);
      for (int y = int(r * ph); y < int((r + 1) * ph) && y < H; ++y)
        for (int xi = std::max(0, int(x)); xi < std::min(W, int(x + len)); ++xi) {
          const double gn = grain.data[size_t(y) * W + xi];
          const double rings = 0.5 + 0.5 * std::sin(2 * kPi * (y * freq + phase + 3.0 * gn));
          double v = tone * (0.78 + 0.3 * std::pow(rings, 3.0)) + 0.05 * gn;
          const bool seam = (y - int(r * ph)) < 2 || xi - int(x) < 2;
          out.data[size_t(y) * W + xi] = float(seam ? 0.12 : std::clamp(v, 0.02, 0.98));
        }
      x += len;
    }
  }
  return out;
}

ImageF floorTiles(std::uint64_t seed, int W) {
  TexRng rng(seed);
  Canvas c(W, W, 0.25f);  // grout
  const int n = 8;
  const double cell = double(W) / n, grout = std::max(1.0, W / 160.0);
  for (int ty = 0; ty < n; ++ty)
    for (int tx = 0; tx < n; ++tx) {
      const float v = rng.uniform() < 0.3 ? float(rng.uniform(0.12, 0.3)) : float(rng.uniform(0.55, 0.85));
      c.rect(tx * cell + grout, ty * cell + grout, (tx + 1) * cell - grout, (ty + 1) * cell - grout, v);
    }
  c.addNoise(detail::fractalNoise(W, W, rng, W / 8.0, 6, 0.6), 0.08f);
  return c.finish();
}

ImageF box(std::uint64_t seed, int W) {
  TexRng rng(seed);
  const float base = float(rng.uniform(0.45, 0.6));
  Canvas c(W, W, base);
  c.addNoise(detail::fractalNoise(W, W, rng, W / 6.0, 6, 0.6), 0.06f);
  const double b = W / 32.0;  // dark border
  c.rect(0, 0, W, b, 0.15f);
  c.rect(0, W - b, W, W, 0.15f);
  c.rect(0, 0, b, W, 0.15f);
  c.rect(W - b, 0, W, W, 0.15f);
  const double tape = W * rng.uniform(0.1, 0.16), ty = W * rng.uniform(0.35, 0.6);
  c.rect(b, ty, W - b, ty + tape, std::min(0.95f, base + 0.2f));
  // Label with "text" bars.
  const double lx = W * rng.uniform(0.12, 0.4), ly = W * rng.uniform(0.08, 0.2);
  const double lw = W * rng.uniform(0.3, 0.45), lh = W * rng.uniform(0.15, 0.22);
  c.rect(lx, ly, lx + lw, ly + lh, 0.9f);
  for (double y = ly + lh * 0.15; y < ly + lh * 0.85; y += lh * 0.2)
    c.rect(lx + lw * 0.08, y, lx + lw * rng.uniform(0.4, 0.92), y + lh * 0.09, 0.1f);
  // An arrow ("this side up") and a symbol near the bottom.
  const cv::Point2d a(W * rng.uniform(0.2, 0.8), W * 0.8);
  const double s = W * 0.08;
  c.polygon({{a.x - s * 0.3, a.y + s}, {a.x + s * 0.3, a.y + s}, {a.x + s * 0.3, a.y}, {a.x + s * 0.7, a.y},
             {a.x, a.y - s}, {a.x - s * 0.7, a.y}, {a.x - s * 0.3, a.y}},
            0.1f);
  c.ngon({W * rng.uniform(0.65, 0.85), W * 0.25}, s * 0.6, s * 0.6, 0, 48, 0.12f);
  return c.finish();
}

ImageF roomWall(std::uint64_t seed, int W) {
  TexRng rng(seed);
  const int H = W * 3 / 4;
  Canvas c(W, H, float(rng.uniform(0.6, 0.8)));
  c.addNoise(detail::fractalNoise(W, H, rng, W / 4.0, 6, 0.6), 0.03f);
  c.rect(0, H * 0.95, W, H, 0.3f);  // skirting board
  const int posters = rng.integer(1, 3);
  double x = W * rng.uniform(0.03, 0.12);
  for (int i = 0; i < posters && x < W * 0.85; ++i) {
    const int pw = int(W * rng.uniform(0.18, 0.3)), ph = int(pw * rng.uniform(0.7, 1.4));
    const int py = int(H * rng.uniform(0.15, 0.3));
    const int frame = std::max(2, pw / 30);
    c.rect(x - frame, py - frame, x + pw + frame, py + ph + frame, 0.08f);
    const ImageF pic = rng.uniform() < 0.5 ? poster(seed * 977 + i, pw, ph) : shapes(seed * 977 + i, pw);
    ImageF crop(pw, ph);
    for (int yy = 0; yy < ph; ++yy)
      for (int xx = 0; xx < pw; ++xx) crop.at(xx, yy) = pic.at(xx % pic.width, yy % pic.height);
    c.paste(crop, int(x), py);
    x += pw + W * rng.uniform(0.06, 0.2);
  }
  // Light switch.
  const double sx = W * rng.uniform(0.05, 0.95), sy = H * 0.5;
  c.rect(sx, sy, sx + W * 0.02, sy + W * 0.03, 0.92f);
  return c.finish();
}

ImageF ceiling(std::uint64_t seed, int W) {
  TexRng rng(seed);
  Canvas c(W, W, 0.45f);
  const int n = 4;
  const double cell = double(W) / n, g = W / 100.0;
  for (int ty = 0; ty < n; ++ty)
    for (int tx = 0; tx < n; ++tx)
      c.rect(tx * cell + g, ty * cell + g, (tx + 1) * cell - g, (ty + 1) * cell - g,
             rng.uniform() < 0.2 ? 0.97f : float(rng.uniform(0.72, 0.82)));
  c.addNoise(detail::fractalNoise(W, W, rng, W / 16.0, 5, 0.6), 0.03f);
  return c.finish();
}

}  // namespace

ImageF makeProceduralTexture(const std::string& kind, std::uint64_t seed, int size) {
  using Gen = std::function<ImageF(std::uint64_t, int)>;
  static const std::map<std::string, std::pair<int, Gen>> kinds = {
      {"shapes", {1024, shapes}},
      {"poster", {1024, [](std::uint64_t s, int w) { return poster(s, w, w); }}},
      {"wood", {1024, wood}},
      {"floor", {1024, floorTiles}},
      {"box", {512, box}},
      {"room", {1024, roomWall}},
      {"ceiling", {512, ceiling}},
      {"gradient", {256,
                    [](std::uint64_t, int w) {
                      ImageF g(w, w);
                      for (int y = 0; y < w; ++y)
                        for (int x = 0; x < w; ++x)
                          g.at(x, y) = float(0.05 + 0.9 * (0.75 * x / (w - 1.0) + 0.25 * y / (w - 1.0)));
                      return g;
                    }}},
      {"checker", {256, [](std::uint64_t, int w) {
                     ImageF g(w, w);
                     for (int y = 0; y < w; ++y)
                       for (int x = 0; x < w; ++x) g.at(x, y) = ((x + y) % 2) ? 0.9f : 0.1f;
                     return g;
                   }}}};
  const auto it = kinds.find(kind);
  if (it == kinds.end()) throw std::runtime_error("unknown procedural texture kind '" + kind + "'");
  const int w = size > 0 ? size : it->second.first;
  if (w < 4 || w > 8192) throw std::runtime_error("procedural texture size out of range");
  return it->second.second(seed, w);
}

}  // namespace gpeio::sim

// The CPU planar back-end's texture sampler (simulator/src/render_planar_sampler.h): the
// 4-wide SSE2 trilinear lookup against the scalar one (bit-identical) and both against a
// direct GL_REPEAT trilinear reference on the mip levels, for power-of-two and other sizes,
// with garbage (NaN, huge) coordinates on masked-out pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "render_planar_sampler.h"

namespace gpeio::sim {
namespace {

/// GL_REPEAT bilinear at level-0 texel coordinates (u, v) in level l, in double.
double refBilinear(const std::vector<detail::MipLevel>& lv, int l, double u, double v) {
  const detail::MipLevel& m = lv[size_t(l)];
  const double X = u * m.width / lv[0].width - 0.5, Y = v * m.height / lv[0].height - 0.5;
  const double fx = std::floor(X), fy = std::floor(Y), ax = X - fx, ay = Y - fy;
  const auto at = [&](long x, long y) {
    x = ((x % m.width) + m.width) % m.width;
    y = ((y % m.height) + m.height) % m.height;
    return double(m.texels[size_t(y) * m.width + size_t(x)]);
  };
  const long x0 = long(fx), y0 = long(fy);
  const double top = at(x0, y0) + ax * (at(x0 + 1, y0) - at(x0, y0));
  const double bot = at(x0, y0 + 1) + ax * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
  return top + ay * (bot - top);
}

double refTrilinear(const std::vector<detail::MipLevel>& lv, double u, double v, double lam) {
  const int q = int(lv.size()) - 1;
  if (lam <= 0 || q == 0) return refBilinear(lv, 0, u, v);
  if (lam >= q) return refBilinear(lv, q, u, v);
  const int l0 = int(lam);
  const double f = lam - l0;
  return (1 - f) * refBilinear(lv, l0, u, v) + f * refBilinear(lv, l0 + 1, u, v);
}

void checkSize(int w, int h, bool expect_pot) {
  std::mt19937_64 rng(42 + w * 1000 + h);
  std::uniform_real_distribution<float> tex(0.f, 1.f);
  ImageF t(w, h);
  for (float& p : t.data) p = tex(rng);
  const auto lv = detail::buildMipPyramid(t, true);
  const detail::TexAtlas atlas(lv);
  ASSERT_EQ(atlas.pot, expect_pot);
  ASSERT_TRUE(atlas.simd);
  const int n = 1001;  // not a multiple of 4: the arrays hold n rounded up
  const size_t nr = size_t(n + 3) / 4 * 4;
  std::vector<float> U(nr), V(nr), L(nr), ts(nr, -1.f), tv(nr, -1.f);
  std::vector<std::int32_t> m(nr, 0);
  std::uniform_real_distribution<float> uc(-3.f * w, 3.f * w), vc(-3.f * h, 3.f * h);
  std::uniform_real_distribution<float> lc(-1.f, float(lv.size()) + 0.5f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  int inside = 0;
  for (int i = 0; i < n; ++i) {
    m[size_t(i)] = (i % 7) != 3;
    U[size_t(i)] = uc(rng), V[size_t(i)] = vc(rng), L[size_t(i)] = lc(rng);
    if (i % 50 == 0) L[size_t(i)] = float(int(L[size_t(i)]));  // exact level boundaries
    if (!m[size_t(i)]) {  // what masked-out pixels may hold
      U[size_t(i)] = i % 2 ? nan : 3e20f;
      V[size_t(i)] = i % 3 ? -3e20f : nan;
      L[size_t(i)] = i % 5 ? nan : std::numeric_limits<float>::infinity();
    }
    inside += m[size_t(i)];
  }
  if (atlas.pot)
    atlas.sampleScalar<true>(n, m.data(), U.data(), V.data(), L.data(), ts.data());
  else
    atlas.sampleScalar<false>(n, m.data(), U.data(), V.data(), L.data(), ts.data());
  double max_err = 0;
  for (int i = 0; i < n; ++i) {
    if (!m[size_t(i)]) continue;
    max_err = std::max(max_err, std::abs(ts[size_t(i)] - refTrilinear(lv, U[size_t(i)], V[size_t(i)], L[size_t(i)])));
  }
  EXPECT_LT(max_err, 2e-5) << w << "x" << h;  // float rounding of coordinates and weights
#if defined(__SSE2__)
  if (atlas.pot)
    atlas.sampleSimd<true>(n, m.data(), U.data(), V.data(), L.data(), tv.data());
  else
    atlas.sampleSimd<false>(n, m.data(), U.data(), V.data(), L.data(), tv.data());
  int same = 0;
  for (int i = 0; i < n; ++i) same += m[size_t(i)] && ts[size_t(i)] == tv[size_t(i)];
  EXPECT_EQ(same, inside) << w << "x" << h;  // bit-identical on every plane pixel
#endif
}

TEST(CpuPlanarSampler, PowerOfTwoMatchesReference) { checkSize(64, 16, true); }
TEST(CpuPlanarSampler, OtherSizesMatchReference) { checkSize(37, 12, false); }
TEST(CpuPlanarSampler, WideRowsArePadded) { checkSize(512, 4, true); }

}  // namespace
}  // namespace gpeio::sim

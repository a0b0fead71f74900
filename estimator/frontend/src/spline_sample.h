// Internal: quadratic B-spline sampling of a GradientImage (shared by the exact patch cost
// and the linearised patch model).
#pragma once

#include <cmath>

#include "gpeio/frontend/patch_cost.h"

namespace gpeio::frontend::detail {

// Quadratic B-spline sample of (gx, gy) at (x, y) and the exact derivative of the
// interpolant: H = [dgx/dx dgx/dy; dgy/dx dgy/dy]. The spline is C1, so the cost has no kinks
// at integer positions. Returns false (and zeros) outside the image.
inline bool sampleGrad(const GradientImage& t, double x, double y, double g[2], double H[4]) {
  const int ix = int(std::floor(x + 0.5)), iy = int(std::floor(y + 0.5));
  if (ix < 1 || iy < 1 || ix >= t.width - 1 || iy >= t.height - 1) {
    g[0] = g[1] = H[0] = H[1] = H[2] = H[3] = 0;
    return false;
  }
  const double tx = x - ix, ty = y - iy;
  const double wx[3] = {0.5 * (0.5 - tx) * (0.5 - tx), 0.75 - tx * tx, 0.5 * (0.5 + tx) * (0.5 + tx)};
  const double dx[3] = {tx - 0.5, -2 * tx, tx + 0.5};
  const double wy[3] = {0.5 * (0.5 - ty) * (0.5 - ty), 0.75 - ty * ty, 0.5 * (0.5 + ty) * (0.5 + ty)};
  const double dy[3] = {ty - 0.5, -2 * ty, ty + 0.5};
  double v[2] = {0, 0}, vx[2] = {0, 0}, vy[2] = {0, 0};
  for (int j = 0; j < 3; ++j) {
    const float* p = &t.g[2 * (size_t(iy - 1 + j) * t.width + (ix - 1))];
    const double r0 = wx[0] * p[0] + wx[1] * p[2] + wx[2] * p[4];
    const double r1 = wx[0] * p[1] + wx[1] * p[3] + wx[2] * p[5];
    const double d0 = dx[0] * p[0] + dx[1] * p[2] + dx[2] * p[4];
    const double d1 = dx[0] * p[1] + dx[1] * p[3] + dx[2] * p[5];
    v[0] += wy[j] * r0;
    v[1] += wy[j] * r1;
    vx[0] += wy[j] * d0;
    vx[1] += wy[j] * d1;
    vy[0] += dy[j] * r0;
    vy[1] += dy[j] * r1;
  }
  g[0] = v[0];
  g[1] = v[1];
  H[0] = vx[0];
  H[1] = vy[0];
  H[2] = vx[1];
  H[3] = vy[1];
  return true;
}

}  // namespace gpeio::frontend::detail

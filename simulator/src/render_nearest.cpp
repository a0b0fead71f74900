// Renderer::renderNearest's and renderDeferred's default implementations and
// reduceNearestDepth (see renderer.h).
#include <algorithm>
#include <stdexcept>

#include <string>
#include <utility>

#include "gpeio/sim/renderer.h"
#include "render_camera.h"

namespace gpeio::sim {

void detail::checkNearestGrid(const NearestDepthGrid* near, const char* who) {
  if (near == nullptr) throw std::runtime_error(std::string(who) + ": null grid");
  if (near->cell < 1) throw std::runtime_error(std::string(who) + ": NearestDepthGrid.cell must be >= 1");
}

void reduceNearestDepth(const ImageF& depth, NearestDepthGrid* near) {
  detail::checkNearestGrid(near, "reduceNearestDepth");
  const int c = near->cell;
  near->cols = (depth.width + c - 1) / c;
  near->rows = (depth.height + c - 1) / c;
  near->z_min.assign(size_t(near->cols) * size_t(near->rows), 0.f);
  for (int y = 0; y < depth.height; ++y) {
    const float* row = depth.data.data() + size_t(y) * size_t(depth.width);
    float* cells = near->z_min.data() + size_t(y / c) * size_t(near->cols);
    for (int x = 0; x < depth.width; ++x) {
      const float z = row[x];
      float& m = cells[x / c];
      if (z > 0.f && (m == 0.f || z < m)) m = z;
    }
  }
  near->overall = 0.f;
  for (float z : near->z_min)
    if (z > 0.f && (near->overall == 0.f || z < near->overall)) near->overall = z;
}

void Renderer::renderNearest(const SE3d& T_w_c, ImageF& intensity, NearestDepthGrid* near) {
  detail::checkNearestGrid(near, "Renderer::renderNearest");
  ImageF depth;
  render(T_w_c, intensity, depth);
  reduceNearestDepth(depth, near);
}

void Renderer::renderDeferred(const SE3d& T_w_c, DeferredIntensity* raw, NearestDepthGrid* near) {
  NearestDepthGrid unused;  // the caller wants no depth; this back-end computes it anyway
  renderNearest(T_w_c, raw->image, near ? near : &unused);
}

void Renderer::resolve(DeferredIntensity* raw, ImageF& intensity) const {
  std::swap(intensity, raw->image);  // both keep their buffers for the next use
}

}  // namespace gpeio::sim

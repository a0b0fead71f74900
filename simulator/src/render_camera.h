// Private: camera geometry of the renderer (pure CPU, unit-tested without GL).
//   * glProjection: the GL clip matrix of a pinhole camera with pixel centres at integer
//     coordinates (u = fx x/z + cx), image row 0 at the TOP (NDC y = +1), so glReadPixels
//     (bottom row first) must be flipped, which the remap does for free.
//   * RemapPlan: for each output (distorted) pixel and each of its supersamples, where to
//     sample bilinearly in the virtual pinhole image; built once from
//     CameraModel::undistortToNormalized.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "gpeio/core/camera.h"
#include "gpeio/core/image.h"
#include "gpeio/sim/renderer.h"

namespace gpeio::sim::detail {

struct Pinhole {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

/// Column-vector clip matrix: clip = P * (x, y, z, 1) of a camera-frame point (z forward).
/// z_ndc = -1 at z = near, +1 at z = far; w_clip = z.
Eigen::Matrix4d glProjection(const Pinhole& cam, double z_near, double z_far);

/// Bilinear tap into a GL read-back buffer (bottom row first, width virt.width).
/// idx is the element of virtual pixel (x0, y0) (y0 counted from the top); (x0+1, y0) is
/// idx + 1, (x0, y0+1) is idx - width. ax, ay in [0, 1] are the weights of x0+1 / y0+1.
struct Tap {
  std::int32_t idx = 0;
  float ax = 0, ay = 0;
};

struct RemapPlan {
  Pinhole virt;          ///< the pinhole camera actually rasterised
  int out_width = 0, out_height = 0;
  int supersample = 1;
  bool identity = false; ///< virt == output camera, s = 1: a plain row flip
  std::vector<Tap> taps;    ///< out_w * out_h * s * s, pixel-major, row-major pixels
  std::vector<Tap> centres; ///< out_w * out_h, the pixel centres (for depth)
};

/// Builds the plan. Throws std::runtime_error if the camera is invalid or its field of view
/// is too wide for a pinhole pre-render (|x/z| or |y/z| > 4, about 76 deg off-axis) or the
/// virtual image would exceed 8192 px.
RemapPlan makeRemapPlan(const CameraModel& camera, int supersample);

/// Rectangle of a GL read-back (inclusive; row 0 = the bottom row, as in the buffer).
struct BufferRect {
  int x0 = 0, x1 = -1, row0 = 0, row1 = -1;
};

/// For each cell of cell x cell output pixels (row-major, ceil(W / cell) x ceil(H / cell)):
/// the bounding rectangle of every virtual pixel that the centre taps of the cell's pixels
/// read, so that the largest inverse depth over the rectangle bounds the nearest depth the
/// full remap produces in the cell. Throws if cell < 1.
std::vector<BufferRect> makeCellRects(const RemapPlan& plan, int cell);

/// The intensity half of applyRemap (the same values).
void applyRemapIntensity(const RemapPlan& plan, const std::vector<float>& gl_intensity,
                         ImageF& intensity);

/// Nearest depth per cell from the inverse-depth read-back (0 = background) over the cells'
/// rectangles (from makeCellRects with near->cell): z_min = 1 / max w, 0 where max w = 0.
void nearestFromInverseDepth(const RemapPlan& plan, const std::vector<BufferRect>& rects,
                             const std::vector<float>& gl_depth, NearestDepthGrid* near);

/// Resamples GL read-backs (virt.width x virt.height, bottom row first) into the output images.
/// gl_depth holds inverse depth 1/z (0 = background); the output depth is z (0 = background).
/// Output images are resized as needed.
void applyRemap(const RemapPlan& plan, const std::vector<float>& gl_intensity,
                const std::vector<float>& gl_depth, ImageF& intensity, ImageF& depth);

/// Throws (naming `who`) unless near is a usable grid (non-null, cell >= 1).
void checkNearestGrid(const NearestDepthGrid* near, const char* who);

}  // namespace gpeio::sim::detail

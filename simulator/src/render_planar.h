// Private: the scene analysis and texture pyramid of the CPU planar back-end
// (RendererBackend::CpuPlanar, render_cpu_planar.cpp); pure CPU, unit-tested.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "gpeio/sim/renderer.h"

namespace gpeio::sim::detail {

/// One planar mesh in the world: the plane p = p0_w + a e1_w + b e2_w (orthonormal axes,
/// n_w = e1_w x e2_w), the convex polygon it covers in (a, b) as half-planes, the affine
/// texture-coordinate map and the shading constant.
struct PlanarSurface {
  Eigen::Vector3d p0_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d e1_w = Eigen::Vector3d::UnitX(), e2_w = Eigen::Vector3d::UnitY();
  Eigen::Vector3d n_w = Eigen::Vector3d::UnitZ();
  /// Edges (ka, kb, kc): a point is inside iff ka a + kb b + kc >= 0 for all of them.
  std::vector<Eigen::Vector3d> edges;
  std::string texture;  ///< spec (empty: constant albedo)
  /// (s, t) texture coordinates (GL convention, as the mesh's UVs) = uv_of_ab * (a, b, 1).
  Eigen::Matrix<double, 2, 3> uv_of_ab = Eigen::Matrix<double, 2, 3>::Zero();
  float albedo = 1.f;
  /// ambient + diffuse |n_vertex . l| (the GL fragment shader's factor after the albedo).
  float shading = 1.f;
};

/// Checks cpuPlanarQualifies' conditions (renderer.h) and fills *out when they hold; false
/// with the reason in *why (if not null) otherwise. Loads the mesh; throws on file errors
/// and, like the GL path, on a textured mesh without UVs.
bool analysePlanarScene(const std::vector<MeshInstance>& meshes, const RendererConfig& config,
                        PlanarSurface* out, std::string* why);

/// One mip level, row-major, row 0 = texture coordinate t = 0 (as uploaded to GL).
struct MipLevel {
  int width = 0, height = 0;
  std::vector<float> texels;
};

/// The levels glGenerateMipmap makes on llvmpipe (a linear-filtered blit of each level into
/// the next, max(1, floor(size / 2)) per axis, down to 1 x 1): for even sizes exactly the 2 x 2
/// box average; for odd sizes the bilinear sample at the destination texel centre (clamped at
/// the edges). Only level 0 if mipmaps is false.
std::vector<MipLevel> buildMipPyramid(const ImageF& level0, bool mipmaps);

}  // namespace gpeio::sim::detail

// Scene analysis and mip pyramid of the CPU planar back-end, and the back-end selection
// (see render_planar.h and renderer.h).
#include "render_planar.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "render_assets.h"

namespace gpeio::sim {

const char* rendererBackendName(RendererBackend b) {
  switch (b) {
    case RendererBackend::Auto: return "auto";
    case RendererBackend::Osmesa: return "osmesa";
    case RendererBackend::CpuPlanar: return "cpu_planar";
  }
  return "?";
}

RendererBackend rendererBackendFromName(const std::string& name) {
  for (RendererBackend b : {RendererBackend::Auto, RendererBackend::Osmesa, RendererBackend::CpuPlanar})
    if (name == rendererBackendName(b)) return b;
  throw std::runtime_error("unknown renderer backend '" + name + "' (expected auto, osmesa, cpu_planar)");
}

namespace detail {
namespace {

constexpr size_t kMaxEdges = 32;

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Convex hull, counter-clockwise, no collinear points (Andrew's monotone chain).
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

bool refuse(std::string* why, const std::string& what) {
  if (why) *why = what;
  return false;
}

}  // namespace

bool analysePlanarScene(const std::vector<MeshInstance>& meshes, const RendererConfig& cfg,
                        PlanarSurface* out, std::string* why) {
  if (meshes.size() != 1)
    return refuse(why, "the scene has " + std::to_string(meshes.size()) + " meshes (needs exactly one)");
  if (cfg.max_anisotropy > 1.f)
    return refuse(why, "max_anisotropy > 1 (anisotropic filtering is GL only)");
  const MeshInstance& inst = meshes[0];
  const MeshData mesh = loadMesh(inst.mesh_path);
  if (mesh.parts.size() != 1)
    return refuse(why, "mesh " + inst.mesh_path + " has " + std::to_string(mesh.parts.size()) +
                           " parts (needs exactly one)");
  const SubMesh& part = mesh.parts[0];
  PlanarSurface s;
  s.texture = inst.texture.empty() ? part.texture : inst.texture;
  if (!s.texture.empty() && !part.has_uv)
    throw std::runtime_error("renderer: mesh " + inst.mesh_path + " has no UVs for texture " + s.texture);
  s.albedo = inst.albedo;
  const size_t n = part.vertices.size() / 8;
  const Eigen::Matrix3d R_w_m = inst.T_w_m.rotationMatrix();
  std::vector<Eigen::Vector3d> p(n);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const float* v = &part.vertices[8 * i];
    p[i] = inst.T_w_m * (inst.scale * Eigen::Vector3d(v[0], v[1], v[2]));
    mean += p[i] / double(n);
  }
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  double extent = 0;
  for (const auto& q : p) {
    C += (q - mean) * (q - mean).transpose();
    extent = std::max(extent, (q - mean).norm());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  if (n < 3 || !(es.eigenvalues()(1) > 1e-18 * extent * extent))
    return refuse(why, "mesh " + inst.mesh_path + " is degenerate (no area)");
  s.n_w = es.eigenvectors().col(0).normalized();
  s.e1_w = es.eigenvectors().col(2).normalized();
  s.e2_w = s.n_w.cross(s.e1_w);
  s.p0_w = mean;
  std::vector<Eigen::Vector2d> ab(n);
  for (size_t i = 0; i < n; ++i) {
    if (std::abs(s.n_w.dot(p[i] - mean)) > 1e-6 * extent)
      return refuse(why, "mesh " + inst.mesh_path + " is not planar");
    ab[i] = {s.e1_w.dot(p[i] - mean), s.e2_w.dot(p[i] - mean)};
  }
  // Coverage: the triangles tile their convex hull (areas add up, sample points covered).
  const std::vector<Eigen::Vector2d> hull = convexHull(ab);
  if (hull.size() < 3 || hull.size() > kMaxEdges)
    return refuse(why, "mesh " + inst.mesh_path + " outline has " + std::to_string(hull.size()) +
                           " edges (needs 3-" + std::to_string(kMaxEdges) + ")");
  double hull_area = 0, tri_area = 0;
  for (size_t i = 0; i < hull.size(); ++i) hull_area += 0.5 * cross2(hull[i], hull[(i + 1) % hull.size()]);
  const auto& idx = part.indices;
  for (size_t t = 0; t + 2 < idx.size(); t += 3)
    tri_area += 0.5 * std::abs(cross2(ab[idx[t + 1]] - ab[idx[t]], ab[idx[t + 2]] - ab[idx[t]]));
  if (std::abs(tri_area - hull_area) > 1e-6 * hull_area)
    return refuse(why, "mesh " + inst.mesh_path + " does not cover its convex outline exactly once");
  Eigen::Vector2d lo = hull[0], hi = hull[0];
  for (const auto& h : hull) {
    lo = lo.cwiseMin(h);
    hi = hi.cwiseMax(h);
  }
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], d = hull[(i + 1) % hull.size()] - a;
    // inside: cross(d, q - a) >= 0, i.e. -d.y qa + d.x qb + (d.y a.x - d.x a.y) >= 0 (scaled to unit d)
    const double len = d.norm();
    s.edges.emplace_back(-d.y() / len, d.x() / len, (d.y() * a.x() - d.x() * a.y()) / len);
  }
  const int kGrid = 24;
  for (int gy = 0; gy < kGrid; ++gy)
    for (int gx = 0; gx < kGrid; ++gx) {
      const Eigen::Vector2d q = lo + Eigen::Vector2d((gx + 0.5) / kGrid * (hi.x() - lo.x()),
                                                     (gy + 0.5) / kGrid * (hi.y() - lo.y()));
      bool in_hull = true;
      for (const auto& e : s.edges) in_hull = in_hull && e.x() * q.x() + e.y() * q.y() + e.z() > 1e-6 * extent;
      if (!in_hull) continue;
      bool covered = false;
      for (size_t t = 0; t + 2 < idx.size() && !covered; t += 3) {
        const Eigen::Vector2d A = ab[idx[t]], B = ab[idx[t + 1]], Cc = ab[idx[t + 2]];
        const double area = cross2(B - A, Cc - A);
        const double l1 = cross2(B - q, Cc - q) / area, l2 = cross2(Cc - q, A - q) / area;
        covered = l1 >= -1e-9 && l2 >= -1e-9 && 1 - l1 - l2 >= -1e-9;
      }
      if (!covered) return refuse(why, "mesh " + inst.mesh_path + " has holes in its convex outline");
    }
  // Texture coordinates: one affine map of (a, b) for the whole mesh.
  if (!s.texture.empty()) {
    Eigen::MatrixXd A(n, 3), U(n, 2);
    for (size_t i = 0; i < n; ++i) {
      A.row(i) << ab[i].x(), ab[i].y(), 1.0;
      U.row(i) << part.vertices[8 * i + 6], part.vertices[8 * i + 7];
    }
    const Eigen::MatrixXd M = A.colPivHouseholderQr().solve(U);  // 3 x 2
    s.uv_of_ab = M.transpose();
    const double range = std::max(1.0, (U.colwise().maxCoeff() - U.colwise().minCoeff()).maxCoeff());
    if ((A * M - U).cwiseAbs().maxCoeff() > 1e-5 * range)
      return refuse(why, "mesh " + inst.mesh_path + " texture coordinates are not affine in the plane");
  }
  // Shading: the GL shader's |normalize(n) . l| is constant iff every vertex normal agrees.
  float lambert = 0.f;
  if (cfg.diffuse > 0.f) {
    const Eigen::Vector3d l = cfg.light_dir_w.normalized();
    Eigen::Vector3d n0 = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < n; ++i) {
      const float* v = &part.vertices[8 * i + 3];
      const Eigen::Vector3d nv = (R_w_m * Eigen::Vector3d(v[0], v[1], v[2])).normalized();
      if (i == 0) n0 = nv;
      if (!(nv.dot(n0) > 1 - 1e-6))
        return refuse(why, "mesh " + inst.mesh_path + " vertex normals differ (diffuse shading varies)");
    }
    lambert = float(std::abs(n0.dot(l)));
  }
  s.shading = cfg.ambient + cfg.diffuse * lambert;
  if (out) *out = std::move(s);
  return true;
}

std::vector<MipLevel> buildMipPyramid(const ImageF& img, bool mipmaps) {
  std::vector<MipLevel> levels(1);
  levels[0].width = img.width;
  levels[0].height = img.height;
  levels[0].texels = img.data;
  while (mipmaps && (levels.back().width > 1 || levels.back().height > 1)) {
    const MipLevel& src = levels.back();
    MipLevel dst;
    dst.width = std::max(1, src.width / 2);
    dst.height = std::max(1, src.height / 2);
    dst.texels.resize(size_t(dst.width) * dst.height);
    const double sx = double(src.width) / dst.width, sy = double(src.height) / dst.height;
    for (int y = 0; y < dst.height; ++y) {
      const double fy = std::clamp((y + 0.5) * sy - 0.5, 0.0, double(src.height - 1));
      const int y0 = std::min(int(fy), src.height - 1), y1 = std::min(y0 + 1, src.height - 1);
      const float wy = float(fy - y0);
      for (int x = 0; x < dst.width; ++x) {
        const double fx = std::clamp((x + 0.5) * sx - 0.5, 0.0, double(src.width - 1));
        const int x0 = std::min(int(fx), src.width - 1), x1 = std::min(x0 + 1, src.width - 1);
        const float wx = float(fx - x0);
        const float* r0 = &src.texels[size_t(y0) * src.width];
        const float* r1 = &src.texels[size_t(y1) * src.width];
        const float top = r0[x0] + wx * (r0[x1] - r0[x0]), bot = r1[x0] + wx * (r1[x1] - r1[x0]);
        dst.texels[size_t(y) * dst.width + x] = top + wy * (bot - top);
      }
    }
    levels.push_back(std::move(dst));
  }
  return levels;
}

}  // namespace detail

bool cpuPlanarQualifies(const std::vector<MeshInstance>& meshes, const RendererConfig& config,
                        std::string* why) {
  return detail::analysePlanarScene(meshes, config, nullptr, why);
}

RendererBackend selectRendererBackend(const std::vector<MeshInstance>& meshes,
                                      const RendererConfig& config) {
  if (config.backend != RendererBackend::Auto) return config.backend;
  // Qualifying is the whole rule: the CPU back-end is faster than OSMesa for every camera
  // measured (pinhole and radtan, 240x180 and 346x260, supersample 1 and 2: 1.4-2.8x less CPU
  // per render, bench_sim_render, reports/simulator/bench_sim.md section 4).
  if (meshes.size() != 1) return RendererBackend::Osmesa;  // no need to load anything
  return cpuPlanarQualifies(meshes, config) ? RendererBackend::CpuPlanar : RendererBackend::Osmesa;
}

std::unique_ptr<Renderer> makeRenderer(const std::vector<MeshInstance>& meshes,
                                       const CameraModel& camera, const RendererConfig& config) {
  return selectRendererBackend(meshes, config) == RendererBackend::CpuPlanar
             ? makeCpuPlanarRenderer(meshes, camera, config)
             : makeOsmesaRenderer(meshes, camera, config);
}

}  // namespace gpeio::sim

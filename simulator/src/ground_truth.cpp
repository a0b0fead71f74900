// Ground truth, landmarks and ideal tracks (see ground_truth.h).
#include "gpeio/sim/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "render_assets.h"  // detail::loadMesh, the renderer's assimp loader (same library)

namespace gpeio::sim {

// ----------------------------------------------------------------------------------------
// RayCaster: median-split BVH over triangle centroids, Moller-Trumbore intersection.

RayCaster::RayCaster(const std::vector<MeshInstance>& meshes) {
  for (const MeshInstance& m : meshes) {
    const detail::MeshData data = detail::loadMesh(m.mesh_path);
    for (const detail::SubMesh& part : data.parts) {
      for (size_t f = 0; f + 2 < part.indices.size(); f += 3) {
        Eigen::Matrix3d tri;
        for (int c = 0; c < 3; ++c) {
          const float* v = &part.vertices[size_t(part.indices[f + c]) * 8];
          tri.col(c) = m.T_w_m * (m.scale * Vec3(v[0], v[1], v[2]));
        }
        tris_.push_back(tri);
      }
    }
  }
  build();
}

RayCaster::RayCaster(std::vector<Eigen::Matrix3d> triangles) : tris_(std::move(triangles)) {
  build();
}

void RayCaster::build() {
  nodes_.clear();
  if (tris_.empty()) return;
  nodes_.reserve(2 * tris_.size());
  buildNode(0, static_cast<int>(tris_.size()), 0);
}

int RayCaster::buildNode(int first, int count, int depth) {
  const int idx = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int i = first; i < first + count; ++i) {
    lo = lo.cwiseMin(tris_[i].rowwise().minCoeff());
    hi = hi.cwiseMax(tris_[i].rowwise().maxCoeff());
  }
  // Slightly inflated float box so that float rounding never loses a hit.
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(1e-6) + 1e-6 * (hi - lo);
  nodes_[idx].lo = (lo - pad).cast<float>();
  nodes_[idx].hi = (hi + pad).cast<float>();
  if (count <= 4 || depth > 40) {
    nodes_[idx].first = first;
    nodes_[idx].count = count;
    return idx;
  }
  int axis;
  (hi - lo).maxCoeff(&axis);
  const int mid = first + count / 2;
  std::nth_element(tris_.begin() + first, tris_.begin() + mid, tris_.begin() + first + count,
                   [axis](const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
                     return a.row(axis).sum() < b.row(axis).sum();
                   });
  const int l = buildNode(first, mid - first, depth + 1);
  const int r = buildNode(mid, first + count - mid, depth + 1);
  nodes_[idx].left = l;
  nodes_[idx].right = r;
  return idx;
}

bool RayCaster::intersect(const Vec3& o, const Vec3& d, double s_min, double s_max,
                          double* s_hit) const {
  if (nodes_.empty()) return false;
  const Vec3 inv(1.0 / d.x(), 1.0 / d.y(), 1.0 / d.z());
  double best = s_max;
  bool hit = false;
  int stack[128];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& n = nodes_[stack[--sp]];
    double t0 = s_min, t1 = best;
    for (int a = 0; a < 3; ++a) {
      double ta = (double(n.lo[a]) - o[a]) * inv[a];
      double tb = (double(n.hi[a]) - o[a]) * inv[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (!(t0 <= t1)) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const Eigen::Matrix3d& T = tris_[i];
        const Vec3 e1 = T.col(1) - T.col(0), e2 = T.col(2) - T.col(0);
        const Vec3 p = d.cross(e2);
        const double det = e1.dot(p);
        if (std::abs(det) < 1e-18) continue;
        const double idet = 1.0 / det;
        const Vec3 s = o - T.col(0);
        const double u = s.dot(p) * idet;
        if (u < 0 || u > 1) continue;
        const Vec3 q = s.cross(e1);
        const double v = d.dot(q) * idet;
        if (v < 0 || u + v > 1) continue;
        const double t = e2.dot(q) * idet;
        if (t > s_min && t < best) {
          best = t;
          hit = true;
        }
      }
    } else if (sp + 2 <= 128) {
      stack[sp++] = n.left;
      stack[sp++] = n.right;
    }
  }
  if (hit && s_hit) *s_hit = best;
  return hit;
}

bool RayCaster::occluded(const Vec3& from, const Vec3& to) const {
  const Vec3 d = to - from;
  const double dist = d.norm();
  if (dist <= 0) return false;
  const double tol = 1e-4 * dist + 1e-5;
  return intersect(from, d / dist, 1e-9, dist - tol);
}

// ----------------------------------------------------------------------------------------
std::vector<GroundTruthRow> sampleGroundTruth(const Trajectory& traj, double rate_hz, Timestamp t0,
                                              Timestamp t1,
                                              const std::vector<ImuGroundTruth>& biases) {
  if (!(rate_hz > 0)) throw std::invalid_argument("sampleGroundTruth: rate_hz must be > 0");
  const Timestamp dt = std::max<Timestamp>(1, std::llround(1e9 / rate_hz));
  std::vector<GroundTruthRow> rows;
  size_t b = 0;
  for (Timestamp t = t0; t <= t1; t += dt) {
    const TrajectorySample s = traj.sample(t);
    GroundTruthRow r;
    r.t_ns = t;
    r.T_w_b = s.T_w_b;
    r.v_w = s.v_w;
    r.omega_b = s.omega_b;
    while (b + 1 < biases.size() && biases[b + 1].t_ns <= t) ++b;
    if (!biases.empty()) {
      r.b_a = biases[b].b_a;
      r.b_g = biases[b].b_g;
    }
    rows.push_back(r);
  }
  return rows;
}

namespace {
SE3d cameraPose(const Trajectory& traj, const CameraImuCalib& calib, Timestamp t) {
  return traj.sample(t).T_w_b * calib.T_b_c;
}

/// Projection of p_w in camera pose T_w_c if visible (depth, image border, occlusion).
bool visibleProjection(const CameraImuCalib& calib, const RayCaster& geo,
                       const IdealTracksConfig& cfg, const SE3d& T_w_c, const Vec3& p_w,
                       Eigen::Vector2d* uv, bool check_occlusion) {
  const Vec3 p_c = T_w_c.inverse() * p_w;
  if (p_c.z() < cfg.min_depth_m) return false;
  if (!calib.camera.project(p_c, uv)) return false;
  if (!calib.camera.inImage(*uv, cfg.border_px)) return false;
  if (check_occlusion && geo.occluded(T_w_c.translation(), p_w)) return false;
  return true;
}
}  // namespace

std::vector<SimLandmark> sampleLandmarks(const Trajectory& traj, const CameraImuCalib& calib,
                                         const RayCaster& geo, const IdealTracksConfig& cfg,
                                         Timestamp t0, Timestamp t1) {
  std::vector<SimLandmark> out;
  if (cfg.num_landmarks <= 0 || geo.numTriangles() == 0) return out;
  std::mt19937_64 rng(deriveSeed(cfg.seed, 1));
  const CameraModel& cam = calib.camera;
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int views = std::max(1, cfg.reference_views);
  for (int v = 0; v < views; ++v) {
    const Timestamp t = t0 + static_cast<Timestamp>((v + 0.5) / views * double(t1 - t0));
    const SE3d T_w_c = cameraPose(traj, calib, t);
    const int want = cfg.num_landmarks * (v + 1) / views - cfg.num_landmarks * v / views;
    int got = 0;
    for (int attempt = 0; attempt < 50 * want && got < want; ++attempt) {
      const double b = cfg.border_px + 1;
      const Eigen::Vector2d uv(b + U(rng) * (cam.width - 1 - 2 * b), b + U(rng) * (cam.height - 1 - 2 * b));
      Vec3 bearing;
      try {
        bearing = cam.unprojectBearing(uv);
      } catch (const std::exception&) {
        continue;
      }
      const Vec3 dir = T_w_c.so3() * bearing;
      double s;
      if (!geo.intersect(T_w_c.translation(), dir, 1e-6, 1e6, &s)) continue;
      const Vec3 p_w = T_w_c.translation() + s * dir;
      if ((T_w_c.inverse() * p_w).z() < cfg.min_depth_m) continue;
      out.push_back({static_cast<std::int64_t>(out.size()), p_w});
      ++got;
    }
  }
  return out;
}

std::vector<FeatureObservation> generateIdealTracks(const Trajectory& traj,
                                                    const CameraImuCalib& calib,
                                                    const RayCaster& geo,
                                                    const std::vector<SimLandmark>& landmarks,
                                                    const IdealTracksConfig& cfg, Timestamp t0,
                                                    Timestamp t1) {
  std::vector<FeatureObservation> obs;
  if (landmarks.empty() || t1 <= t0) return obs;
  // Camera poses on a fine grid (h <= 1 ms and <= 0.25 / max_rate) for the image speed.
  const Timestamp h = std::max<Timestamp>(
      10'000, std::min<Timestamp>(1'000'000, fromSeconds(0.25 / cfg.max_rate_hz)));
  std::vector<SE3d> grid_inv;
  std::vector<Timestamp> grid_t;
  for (Timestamp t = t0; t <= t1; t += h) {
    grid_t.push_back(t);
    grid_inv.push_back(cameraPose(traj, calib, t).inverse());
  }
  const CameraModel& cam = calib.camera;
  for (const SimLandmark& lm : landmarks) {
    std::mt19937_64 rng(deriveSeed(cfg.seed, 1000 + static_cast<std::uint64_t>(lm.id)));
    std::exponential_distribution<double> expo(1.0);
    std::normal_distribution<double> noise(0.0, 1.0);
    double hazard = 0, threshold = expo(rng);
    bool prev_ok = false;
    Eigen::Vector2d prev_uv;
    for (size_t k = 0; k < grid_t.size(); ++k) {
      const Vec3 p_c = grid_inv[k] * lm.p_w;
      Eigen::Vector2d uv;
      const bool ok = p_c.z() >= cfg.min_depth_m && cam.project(p_c, &uv) &&
                      cam.inImage(uv, cfg.border_px);
      if (!ok) {
        prev_ok = false;
        continue;
      }
      if (!prev_ok) {  // (re-)entering the view: start a fresh wait
        prev_ok = true;
        prev_uv = uv;
        hazard = 0;
        threshold = expo(rng);
        continue;
      }
      const double speed = (uv - prev_uv).norm() / toSeconds(h);
      prev_uv = uv;
      const double rate = std::clamp(cfg.obs_per_pixel * speed, cfg.min_rate_hz, cfg.max_rate_hz);
      const double step = rate * toSeconds(h);
      if (rate <= 0) continue;
      double consumed = 0;  // part of this step's hazard already used by arrivals
      while (hazard + (step - consumed) >= threshold) {
        // Arrival inside (t_{k-1}, t_k] where the accumulated hazard reaches the threshold.
        consumed += threshold - hazard;
        const double frac = consumed / step;
        const Timestamp t_obs =
            std::min(t1, grid_t[k - 1] + std::max<Timestamp>(1, std::llround(frac * h)));
        hazard = 0;
        threshold = expo(rng);
        const double du = cfg.pixel_sigma * noise(rng), dv = cfg.pixel_sigma * noise(rng);
        const SE3d T_w_c = cameraPose(traj, calib, t_obs);
        Eigen::Vector2d uv_obs;
        if (!visibleProjection(calib, geo, cfg, T_w_c, lm.p_w, &uv_obs, true)) continue;
        FeatureObservation o;
        o.feature_id = lm.id;
        o.t_ns = t_obs;
        o.pixel = uv_obs + Eigen::Vector2d(du, dv);
        if (!cam.inImage(o.pixel)) continue;  // the noise pushed it off the sensor: no pixel there
        try {
          o.normalized = cam.undistortToNormalized(o.pixel);
        } catch (const std::exception&) {
          continue;
        }
        obs.push_back(o);
      }
      hazard += step - consumed;
    }
  }
  std::sort(obs.begin(), obs.end(), [](const FeatureObservation& a, const FeatureObservation& b) {
    return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.feature_id < b.feature_id;
  });
  return obs;
}

}  // namespace gpeio::sim

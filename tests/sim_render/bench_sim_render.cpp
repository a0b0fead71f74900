// Manual renderer benchmark (not a unit test): ms per Renderer::render call for the asset
// scenes at 240x180 (ECD DAVIS240C, pinhole and radtan) and 346x260 (DAVIS346), against a
// baseline in the same process (an empty scene: clear + float read-back + remap only).
// Usage: bench_sim_render [frames=300] [supersample=1] [max_anisotropy=1] [pinhole_only=0]
// Prints wall ms and process-CPU ms per frame (CPU time is meaningful on a loaded machine).
// Single planar scenes (poster, shapes) are also rendered with the CPU planar back-end.
#include <cstdio>
#include <cstdlib>

#include "gpeio/sim/renderer.h"
#include "test_support.h"

using namespace gpeio;
using namespace gpeio::sim;

namespace {

std::string asset(const std::string& n) { return gpeio::test::sourceDir() + "/scenes/assets/" + n; }

CameraModel camera(int w, int h, bool distorted) {
  CameraModel c;
  c.width = w;
  c.height = h;
  c.fx = 199.09 * w / 240.0;
  c.fy = 198.83 * w / 240.0;
  c.cx = 132.19 * w / 240.0;
  c.cy = 110.71 * h / 180.0;
  if (distorted) {
    c.distortion = Distortion::RadTan;
    c.dist = {-0.3684, 0.1509, -0.0003, -0.00076, 0.0};
  }
  return c;
}

SO3d facing() { return SO3d(Eigen::Quaterniond(Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal()))); }

// Poses: a small 6-DoF wobble around a nominal pose (like ECD hand-held sequences).
std::vector<SE3d> wobble(const SE3d& T0, int n) {
  std::vector<SE3d> out;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    out.push_back(T0 * SE3d(SO3d::exp(Vec3(0.1 * std::sin(t), 0.15 * std::sin(2 * t), 0.2 * std::cos(t))),
                            Vec3(0.2 * std::sin(t), 0.1 * std::cos(3 * t), 0.1 * std::sin(2 * t))));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 300;
  RendererConfig cfg;
  cfg.supersample = argc > 2 ? std::atoi(argv[2]) : 1;
  if (argc > 3) cfg.max_anisotropy = float(std::atof(argv[3]));
  const bool pinhole_only = argc > 4 && std::atoi(argv[4]) != 0;
  MeshInstance poster{asset("plane.obj"), "procedural:poster:7", SE3d(facing(), Vec3(0, 0, 1.0)), 1.5, 1.f};
  MeshInstance shapes{asset("plane.obj"), "procedural:shapes:3", SE3d(facing(), Vec3(0, 0, 1.0)), 1.5, 1.f};
  std::vector<MeshInstance> boxes = {{asset("floor.obj"), "procedural:wood:1", SE3d(), 1.0, 1.f}};
  for (int i = 0; i < 8; ++i)
    boxes.push_back({asset("box.obj"), "procedural:box:" + std::to_string(i),
                     SE3d(SO3d::exp(Vec3(0, 0, 0.5 * i)), Vec3(2.0 + 0.6 * (i % 3), -1.5 + 0.45 * i, 0.25)),
                     0.5, 1.f});
  Eigen::Matrix3d R_w_c;
  R_w_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const SE3d T_front(SO3d::fromMatrix(R_w_c) * SO3d::exp(Vec3(-0.3, 0, 0)), Vec3(-0.5, 0, 1.2));
  std::vector<MeshInstance> room = {{asset("room.obj"), "", SE3d(), 1.0, 1.f}};
  struct Scene {
    const char* name;
    std::vector<MeshInstance> meshes;
    SE3d T0;
  };
  const std::vector<Scene> scenes = {{"empty (baseline)", {}, SE3d()},
                                     {"poster", {poster}, SE3d()},
                                     {"shapes", {shapes}, SE3d()},
                                     {"boxes", boxes, T_front},
                                     {"room", room, SE3d(SO3d::fromMatrix(R_w_c), Vec3(-1, 0.5, 1.5))}};
  std::printf("frames %d, supersample %d, max_anisotropy %.0f\n", frames, cfg.supersample, cfg.max_anisotropy);
  for (const auto& [w, h, dist] : {std::tuple{240, 180, false}, std::tuple{240, 180, true},
                                   std::tuple{346, 260, false}, std::tuple{346, 260, true}}) {
    if (pinhole_only && dist) continue;
    const CameraModel cam = camera(w, h, dist);
    double base = 0;
    for (const Scene& s : scenes) {
      auto r = makeOsmesaRenderer(s.meshes, cam, cfg);
      if (s.meshes.empty()) std::printf("%dx%d %s: %s\n", w, h, dist ? "radtan" : "pinhole", r->info().c_str());
      benchmarkRender(*r, wobble(s.T0, 10));  // warm-up
      const RenderBenchResult b = benchmarkRender(*r, wobble(s.T0, frames));
      if (s.meshes.empty()) base = b.cpu_ms_per_frame;
      std::printf("  %-18s wall %7.3f ms/frame, cpu %7.3f ms/frame (x%.2f of baseline cpu)\n", s.name,
                  b.ms_per_frame, b.cpu_ms_per_frame, b.cpu_ms_per_frame / base);
      if (s.meshes.size() == 1 && cpuPlanarQualifies(s.meshes, cfg)) {
        // The CPU planar back-end on the same poses, same process: ratio to OSMesa.
        auto c = makeCpuPlanarRenderer(s.meshes, cam, cfg);
        benchmarkRender(*c, wobble(s.T0, 10));
        const RenderBenchResult bc = benchmarkRender(*c, wobble(s.T0, frames));
        std::printf("  %-18s wall %7.3f ms/frame, cpu %7.3f ms/frame (osmesa / cpu_planar cpu: x%.2f)\n",
                    "  cpu_planar", bc.ms_per_frame, bc.cpu_ms_per_frame, b.cpu_ms_per_frame / bc.cpu_ms_per_frame);
      }
    }
  }
  return 0;
}

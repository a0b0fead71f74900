// Off-screen renderer of textured meshes into float intensity + linear depth images in the
// (distorted) geometry of a CameraModel. The general implementation is OSMesa/llvmpipe (CPU,
// headless); a single planar mesh can instead be rendered by the CPU planar back-end (see
// RendererBackend, makeRenderer), which reproduces the image formation below. The GL context lives behind one small private class so an EGL back-end can
// replace it (OSMesa is removed in Mesa >= 25.1).
//
// Image formation
//   * A pinhole image is rasterised (GL 3.3 core, R32F colour + R32F linear-z + DEPTH32F
//     attachments) in a *virtual* pinhole camera: for Distortion::None it is the camera itself
//     scaled by RendererConfig::supersample; with distortion it is a pinhole camera whose
//     field of view covers every (undistorted) ray of the distorted image. Every output pixel
//     (and every supersample of it) is then looked up through a map precomputed once with
//     CameraModel::undistortToNormalized, sampling the float pinhole image bilinearly.
//     So a 3-D point lands exactly where CameraModel::project puts it (tests: < 0.1 px).
//   * intensity = clamp(albedo * texture * (ambient + diffuse * |n . l|), 0, 1), linear,
//     float end to end (never 8-bit). Textures from 8-bit/16-bit files are sRGB-decoded to
//     linear luminance; float files (CV_32F, e.g. .exr/.tiff) are taken as linear.
//   * depth = z of the surface point in the camera frame (metres), 0 where there is no
//     geometry. Under remapping/supersampling it is interpolated as 1/z (exact for planes),
//     falling back to the nearest pinhole pixel at depth discontinuities and silhouettes.
//   * Textures are mipmapped (trilinear) with anisotropic filtering when the driver has it.
//     Geometry (silhouettes, depth, texture coordinates) is exact to float precision; the
//     driver's texture filter is good to ~0.1 texel unless exact_magnification is set.
//
// Textures: a file path (OpenCV-readable) or "procedural:<kind>:<seed>[:<size>]", generated in
// memory, deterministic from the seed. Kinds: shapes, poster, wood, floor, box, room, ceiling,
// gradient, checker (see makeProceduralTexture). A mesh whose instance texture is empty uses
// its material's diffuse texture (an MTL map_Kd may itself be a "procedural:..." spec; file
// paths are relative to the mesh), else a constant albedo.
//
// Environment (process-wide, documented side effect): before the first GL context is
// created, GALLIUM_DRIVER is set to "llvmpipe" if it is unset (softpipe is 10x slower), and
// LP_NUM_THREADS is set from RendererConfig::lp_num_threads (if >= 0). Mesa creates its
// llvmpipe screen once per process, so only the first renderer's thread count takes effect.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gpeio/core/camera.h"
#include "gpeio/core/image.h"
#include "gpeio/core/se3.h"

namespace gpeio::sim {

/// One mesh placed in the world. Point p_m of the mesh file appears at T_w_m * (scale * p_m).
struct MeshInstance {
  std::string mesh_path;  ///< OBJ / PLY / glTF / anything assimp reads
  std::string texture;    ///< file path, or "procedural:<kind>:<seed>[:<size>]"; empty = material's
  SE3d T_w_m;
  double scale = 1.0;
  float albedo = 1.0f;  ///< multiplies the texture (or is the constant grey without texture)
};

/// Which implementation renders (RendererConfig::backend, scene key renderer.backend).
///   Auto:      CpuPlanar when the scene qualifies (cpuPlanarQualifies), else Osmesa (CpuPlanar
///              is the faster one for every qualifying scene and camera measured, pinhole or
///              distorted: reports/simulator/bench_sim.md, section 4).
///   Osmesa:    the GL (llvmpipe) renderer, any scene.
///   CpuPlanar: ray-plane intersection and float trilinear sampling on the CPU for a scene that
///              is one planar, convex, affine-UV mesh (the poster and shapes scenes); an error
///              for any other scene. See render_cpu_planar.cpp for what it reproduces.
enum class RendererBackend { Auto, Osmesa, CpuPlanar };
/// "auto", "osmesa", "cpu_planar".
const char* rendererBackendName(RendererBackend b);
/// Inverse of rendererBackendName; throws std::runtime_error listing the valid names.
RendererBackend rendererBackendFromName(const std::string& name);

struct RendererConfig {
  /// Default Osmesa: the committed studies' datasets were made with it and the CPU back-end
  /// changes the shapes front-end's track count (see simulator/README.md 2a); choose auto or
  /// cpu_planar for speed (poster replay RTF 0.9 -> 1.3).
  RendererBackend backend = RendererBackend::Osmesa;
  int supersample = 1;      ///< s x s samples per output pixel (box filter), >= 1
  bool mipmaps = true;      ///< trilinear mipmapping; false = bilinear on level 0 only
  float ambient = 1.0f;     ///< constant shading term
  float diffuse = 0.0f;     ///< two-sided Lambert term weight, |n . light_dir_w|
  Vec3 light_dir_w = Vec3(0.3, -0.4, 0.866);  ///< direction towards the light (normalised inside)
  /// Anisotropic filtering cap (1 = off, the default: llvmpipe's anisotropic path costs ~4-9x
  /// the render time, measured with bench_sim_render); clamped to the driver maximum.
  float max_anisotropy = 1.0f;
  /// Filter magnified textures in the shader with float bilinear weights. llvmpipe's own
  /// bilinear filter places intensity gradients only to ~0.1 texel (0.3 px at 2.6 px/texel);
  /// the exact path fixes that for magnified textures but costs ~3-4x the render time.
  bool exact_magnification = false;
  float background = 0.0f;      ///< intensity where there is no geometry
  double z_near = 0.05;         ///< clip distances along the optical axis (m)
  double z_far = 200.0;
  /// LP_NUM_THREADS for llvmpipe (first context of the process only). 0 (default): llvmpipe
  /// rasterises in the calling thread (no rasteriser thread, no hand-off at glFinish: ~25 %
  /// less wall and ~10 % less CPU per render than 1 thread, measured on the poster replay);
  /// n > 0: n rasteriser threads; -1: leave the environment as it is.
  int lp_num_threads = 0;
  /// OSMesa: stencil out the virtual pinhole pixels that no remap tap or nearest-depth cell
  /// reads, so llvmpipe skips their shading (identical images; the room's fisheye reads 57 %
  /// of its 630x467 pinhole). false: shade every virtual pixel (the plain reference).
  bool footprint_mask = true;
};

/// Nearest depth per cell of the output image, the input of the simulator's flow bound
/// (Renderer::renderNearest). Cell (cx, cy) covers output pixels [cx cell, (cx+1) cell) x
/// [cy cell, (cy+1) cell) (the last row/column of cells may be partial). Every value is a
/// lower bound of the depth the full render() returns over the cell (0 = no geometry there).
struct NearestDepthGrid {
  int cell = 16;                ///< cell size in output pixels (set by the caller, >= 1)
  int cols = 0, rows = 0;       ///< ceil(width / cell), ceil(height / cell)
  std::vector<float> z_min;     ///< rows x cols, row-major; 0 = no geometry in the cell
  float overall = 0;            ///< min over the cells with geometry (0 = none)
  /// z_min of cell (cx, cy) (no bounds check).
  float at(int cx, int cy) const { return z_min[size_t(cy) * size_t(cols) + size_t(cx)]; }
};

/// A render not yet resampled into the output image (Renderer::renderDeferred / resolve).
struct DeferredIntensity {
  std::vector<float> raw;  ///< back-end data (OSMesa: the virtual pinhole intensity read-back)
  ImageF image;            ///< back-ends without a resampling step: the final image
};

/// Cumulative wall time of the stages of Renderer::render (for profiling; steady clock).
struct RenderTimings {
  std::uint64_t renders = 0;
  double draw_s = 0;      ///< GL commands and rasterisation (up to glFinish)
  double readback_s = 0;  ///< glReadPixels of intensity and depth
  double remap_s = 0;     ///< distortion / supersampling remap into the output images
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  /// Renders the scene seen from camera pose T_w_c (optical frame: x right, y down, z fwd).
  /// intensity and depth are (re)sized to the camera's width x height.
  virtual void render(const SE3d& T_w_c, ImageF& intensity, ImageF& depth) = 0;
  virtual const CameraModel& camera() const = 0;
  /// Human-readable back-end description (GL renderer string, virtual image size).
  virtual std::string info() const { return {}; }
  /// Stage timings accumulated since construction (all zero if not measured).
  virtual RenderTimings timings() const { return {}; }
  /// Like render(), but instead of the full depth image only the nearest depth per cell of
  /// near->cell output pixels (lower bounds, see NearestDepthGrid), which a back-end can get
  /// far more cheaply. intensity is identical to render()'s. The default implementation calls
  /// render() and reduces its depth image. Throws on near == nullptr or near->cell < 1.
  virtual void renderNearest(const SE3d& T_w_c, ImageF& intensity, NearestDepthGrid* near);
  /// renderNearest split in two, so that the resampling into the output image can run in
  /// another thread: renderDeferred rasterises (and fills *near unless it is null: no depth
  /// wanted, e.g. APS frames), resolve turns *raw into the intensity renderNearest gives, bit
  /// for bit. resolve reads only *raw and state fixed at construction, so it may run
  /// concurrently with later renderDeferred calls of this renderer on other buffers. The
  /// default implementations render into raw->image and move it out.
  virtual void renderDeferred(const SE3d& T_w_c, DeferredIntensity* raw, NearestDepthGrid* near);
  virtual void resolve(DeferredIntensity* raw, ImageF& intensity) const;
};

/// Fills *near (cols, rows, z_min, overall; near->cell is kept) from a depth image.
void reduceNearestDepth(const ImageF& depth, NearestDepthGrid* near);

/// OSMesa (llvmpipe) renderer. Throws std::runtime_error naming the file on a missing or
/// unloadable mesh or texture, and on an unusable camera or config.
std::unique_ptr<Renderer> makeOsmesaRenderer(const std::vector<MeshInstance>& meshes,
                                             const CameraModel& camera,
                                             const RendererConfig& config = RendererConfig());

/// CPU renderer of a single planar textured mesh (RendererBackend::CpuPlanar): for every
/// output (distorted) pixel the ray of its precomputed bearing is intersected with the plane,
/// the hit mapped to texture coordinates with the mesh's affine UV map and the texture sampled
/// trilinearly in float with the GL LOD rule, the mip pyramid built as llvmpipe's
/// glGenerateMipmap does; shading, background, clipping, depth (camera z) as the GL path.
/// Throws std::runtime_error (with the reason) if cpuPlanarQualifies is false, and like
/// makeOsmesaRenderer on missing files or an unusable camera.
std::unique_ptr<Renderer> makeCpuPlanarRenderer(const std::vector<MeshInstance>& meshes,
                                                const CameraModel& camera,
                                                const RendererConfig& config = RendererConfig());

/// True if the CPU planar back-end can render the scene the way the GL path does: exactly one
/// mesh instance with one part, all vertices on one plane, one constant vertex normal (if
/// config.diffuse > 0), a texture-coordinate map that is affine in the plane (if textured),
/// triangles covering their convex hull (<= 32 edges) exactly once, max_anisotropy 1.
/// Otherwise false with the reason in *why (if not null). Loads the mesh (throws on a
/// missing/unloadable file).
bool cpuPlanarQualifies(const std::vector<MeshInstance>& meshes, const RendererConfig& config,
                        std::string* why = nullptr);

/// The renderer config.backend selects (Auto: cpuPlanarQualifies ? CpuPlanar : Osmesa).
/// Throws for CpuPlanar on a scene that does not qualify ("renderer.backend cpu_planar: ...").
std::unique_ptr<Renderer> makeRenderer(const std::vector<MeshInstance>& meshes,
                                       const CameraModel& camera,
                                       const RendererConfig& config = RendererConfig());

/// The back-end makeRenderer picks for these meshes and config (never Auto).
RendererBackend selectRendererBackend(const std::vector<MeshInstance>& meshes,
                                      const RendererConfig& config);

/// A texture as the renderer uses it: linear grey in [0,1], row 0 = top of the image.
/// spec is a file path or "procedural:<kind>:<seed>[:<size>]". Throws naming spec on failure.
ImageF loadTexture(const std::string& spec);

/// Procedural textures, deterministic from seed (own mt19937_64 stream). size = width in
/// pixels (0 = the kind's default). Kinds:
///   shapes   flat dark geometric shapes on white (like the ECD "shapes" poster), 1024
///   poster   natural-image-like: multi-scale noise, blobs, edges, strong corners, 1024
///   wood     wooden planks with grain and seams, 1024
///   floor    square floor tiles with grout and mottling, 1024
///   box      cardboard-like box face with labels, stripes and a border, 512
///   room     painted wall with posters and a frame, 4:3 (1024 x 768)
///   ceiling  ceiling panels with a grid, 512
///   gradient smooth ramp I = 0.05 + 0.9 * (0.75 x/w + 0.25 y/h) (tests: > 256 levels), 256
///   checker  1-texel checkerboard 0.1 / 0.9, mean 0.5 (tests: mipmapping), 256
ImageF makeProceduralTexture(const std::string& kind, std::uint64_t seed, int size = 0);

/// Timing of Renderer::render over a list of poses (call from a benchmark program).
struct RenderBenchResult {
  int frames = 0;
  double total_ms = 0;
  double ms_per_frame = 0;
  double first_frame_ms = 0;  ///< included in total
  double cpu_ms_per_frame = 0;  ///< process CPU time (all threads) per frame: robust to load
};
RenderBenchResult benchmarkRender(Renderer& renderer, const std::vector<SE3d>& T_w_c_list,
                                  int repeats = 1);

}  // namespace gpeio::sim

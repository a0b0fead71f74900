// OSMesa/llvmpipe implementation of Renderer (see renderer.h for the image formation).
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "gpeio/sim/renderer.h"
#include "render_assets.h"
#include "render_camera.h"
#include "render_context.h"

namespace gpeio::sim {
namespace {

using detail::GlContext;
using detail::RemapPlan;

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_model_view;   // camera <- model, scale included
uniform mat4 u_proj;
uniform mat3 u_normal_world; // world <- model rotation
out vec2 v_uv;
out float v_z;
out vec3 v_n_w;
void main() {
  vec4 p_c = u_model_view * vec4(a_pos, 1.0);
  v_uv = a_uv;
  v_z = p_c.z;
  v_n_w = u_normal_world * a_normal;
  gl_Position = u_proj * p_c;
}
)";

// With EXACT_MAGNIFICATION (RendererConfig::exact_magnification) magnified textures are
// filtered in the shader with float weights from texelFetch: llvmpipe's fixed-function
// bilinear weights are coarse (measured: ~0.1 texel position error on a float ramp, i.e.
// up to 0.3 px at 2.6 px/texel), but the exact path costs ~3x the fragment time. Minified
// textures always use the hardware path (trilinear mipmapping, anisotropic).
constexpr const char* kFragmentShader = R"(#version 330 core
in vec2 v_uv;
in float v_z;
in vec3 v_n_w;
uniform sampler2D u_tex;
uniform int u_has_tex;
uniform vec2 u_tex_size;
uniform float u_albedo;
uniform float u_ambient;
uniform float u_diffuse;
uniform vec3 u_light_w;
layout(location = 0) out float o_intensity;
layout(location = 1) out float o_depth;

float wrapFetch(ivec2 i, ivec2 size) {
  ivec2 w = ((i % size) + size) % size;  // GL_REPEAT
  return texelFetch(u_tex, w, 0).r;
}

float sampleTexture(vec2 uv) {
  float hw = texture(u_tex, uv).r;  // uniform control flow: implicit-derivative lookup
#if EXACT_MAGNIFICATION == 0
  return hw;
#endif
  vec2 px = dFdx(uv) * u_tex_size, py = dFdy(uv) * u_tex_size;
  if (max(dot(px, px), dot(py, py)) > 1.0) return hw;  // minified: mipmapped hardware path
  vec2 q = uv * u_tex_size - 0.5;
  vec2 f = q - floor(q);
  ivec2 i0 = ivec2(floor(q)), size = ivec2(u_tex_size);
  float t00 = wrapFetch(i0, size), t10 = wrapFetch(i0 + ivec2(1, 0), size);
  float t01 = wrapFetch(i0 + ivec2(0, 1), size), t11 = wrapFetch(i0 + ivec2(1, 1), size);
  return mix(mix(t00, t10, f.x), mix(t01, t11, f.x), f.y);
}

void main() {
  float a = u_albedo;
  if (u_has_tex != 0) a *= sampleTexture(v_uv);
#if HAS_DIFFUSE
  float lambert = u_diffuse > 0.0 ? abs(dot(normalize(v_n_w), u_light_w)) : 0.0;
  o_intensity = clamp(a * (u_ambient + u_diffuse * lambert), 0.0, 1.0);
#else
  o_intensity = clamp(a * u_ambient, 0.0, 1.0);  // = ambient + 0 * 0: the same value
#endif
  o_depth = 1.0 / v_z;  // inverse depth: affine on planes, so the remap needs no division
}
)";

// Writes the footprint stencil: the quads cover runs of virtual pixels no read-back uses.
constexpr const char* kMaskVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_ndc;
void main() { gl_Position = vec4(a_ndc, 0.0, 1.0); }
)";
constexpr const char* kMaskFragmentShader = R"(#version 330 core
layout(location = 0) out float o_unused;
void main() { o_unused = 0.0; }
)";

void checkGl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    std::ostringstream os;
    os << "renderer: GL error 0x" << std::hex << e << " in " << where;
    throw std::runtime_error(os.str());
  }
}

GLuint compileShader(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s, sizeof(log) - 1, nullptr, log);
    glDeleteShader(s);
    throw std::runtime_error(std::string("renderer: shader compilation failed: ") + log);
  }
  return s;
}

/// Links a program from two compiled shaders (deleted here); throws naming `what`.
GLuint linkProgram(GLuint vs, GLuint fs, const char* what) {
  const GLuint prog = glCreateProgram();
  glAttachShader(prog, vs);
  glAttachShader(prog, fs);
  glLinkProgram(prog);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error(std::string("renderer: ") + what + " link failed");
  return prog;
}

Eigen::Matrix4f toFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

/// All vertices of the part on one plane (to 1e-6 of its extent). One such part drawn alone
/// cannot occlude itself, so the depth test (and its buffer) can be skipped: the image is the
/// same, except where two of its triangles overlap (a degenerate mesh), where the last drawn
/// wins instead of the first.
bool isPlanar(const detail::SubMesh& part) {
  const std::vector<float>& v = part.vertices;  // 8 floats per vertex, position first
  const size_t n = v.size() / 8;
  if (n < 3) return true;
  const auto pos = [&](size_t i) { return Eigen::Vector3d(v[8 * i], v[8 * i + 1], v[8 * i + 2]); };
  Eigen::Vector3d lo = pos(0), hi = pos(0);
  for (size_t i = 1; i < n; ++i) {
    lo = lo.cwiseMin(pos(i));
    hi = hi.cwiseMax(pos(i));
  }
  const double extent = (hi - lo).norm();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (size_t t = 0; t + 2 < part.indices.size() && normal.norm() <= 1e-9 * extent * extent; t += 3) {
    normal = (pos(part.indices[t + 1]) - pos(part.indices[t])).cross(pos(part.indices[t + 2]) - pos(part.indices[t]));
  }
  if (normal.norm() <= 1e-9 * extent * extent) return true;  // all triangles degenerate
  normal.normalize();
  const Eigen::Vector3d p0 = pos(part.indices[0]);
  for (size_t i = 0; i < n; ++i)
    if (std::abs(normal.dot(pos(i) - p0)) > 1e-6 * extent) return false;
  return true;
}

class OsmesaRenderer final : public Renderer {
 public:
  OsmesaRenderer(const std::vector<MeshInstance>& meshes, const CameraModel& camera,
                 const RendererConfig& cfg)
      : cam_(camera), cfg_(cfg), plan_(detail::makeRemapPlan(camera, cfg.supersample)) {
    if (!(cfg.z_near > 0) || !(cfg.z_far > cfg.z_near))
      throw std::runtime_error("renderer: need 0 < z_near < z_far");
    // Load everything on the CPU first so file errors surface before any GL work.
    std::map<std::string, detail::MeshData> mesh_cache;
    std::map<std::string, ImageF> tex_cache;
    struct Pending {
      const detail::SubMesh* part;
      std::string tex;
      const MeshInstance* inst;
    };
    std::vector<Pending> pending;
    for (const MeshInstance& inst : meshes) {
      auto it = mesh_cache.find(inst.mesh_path);
      if (it == mesh_cache.end()) it = mesh_cache.emplace(inst.mesh_path, detail::loadMesh(inst.mesh_path)).first;
      for (const detail::SubMesh& part : it->second.parts) {
        const std::string tex = inst.texture.empty() ? part.texture : inst.texture;
        if (!tex.empty() && !part.has_uv)
          throw std::runtime_error("renderer: mesh " + inst.mesh_path + " has no UVs for texture " + tex);
        if (!tex.empty() && !tex_cache.count(tex)) tex_cache.emplace(tex, loadTexture(tex));
        pending.push_back({&part, tex, &inst});
      }
    }
    ctx_ = detail::makeOsmesaContext(cfg.lp_num_threads);
    ctx_->makeCurrent();
    setupProgram();
    setupFramebuffer();
    std::map<std::string, GLuint> tex_ids;
    for (const auto& [spec, img] : tex_cache) tex_ids[spec] = uploadTexture(img);
    std::map<const detail::SubMesh*, size_t> part_ids;
    for (const Pending& p : pending) {
      auto pit = part_ids.find(p.part);
      if (pit == part_ids.end()) pit = part_ids.emplace(p.part, uploadMesh(*p.part)).first;
      Draw d;
      d.mesh = pit->second;
      d.tex = p.tex.empty() ? 0 : tex_ids.at(p.tex);
      if (d.tex != 0) {
        d.tex_w = float(tex_cache.at(p.tex).width);
        d.tex_h = float(tex_cache.at(p.tex).height);
      }
      d.albedo = p.inst->albedo;
      Eigen::Matrix4d M = p.inst->T_w_m.matrix();
      M.block<3, 3>(0, 0) *= p.inst->scale;
      d.M_w_m = M;
      d.R_w_m = p.inst->T_w_m.rotationMatrix().cast<float>();
      draws_.push_back(d);
    }
    // A single planar part (the poster and shapes scenes) needs no depth test (~5 % of the
    // rasterisation time on llvmpipe).
    depth_test_ = !(draws_.size() == 1 && pending.size() == 1 && isPlanar(*pending[0].part));
    if (!depth_test_) glDisable(GL_DEPTH_TEST);
    checkGl("renderer set-up");
    read_i_.resize(size_t(plan_.virt.width) * plan_.virt.height);
    read_d_.resize(read_i_.size());
    updateFootprintMask();
  }

  ~OsmesaRenderer() override {
    try {
      ctx_->makeCurrent();
      for (const GpuMesh& m : gpu_meshes_) {
        glDeleteVertexArrays(1, &m.vao);
        glDeleteBuffers(1, &m.vbo);
        glDeleteBuffers(1, &m.ebo);
      }
      for (GLuint t : textures_) glDeleteTextures(1, &t);
      glDeleteRenderbuffers(3, rbs_);
      if (mask_prog_) glDeleteProgram(mask_prog_);
      glDeleteFramebuffers(1, &fbo_);
      glDeleteProgram(prog_);
    } catch (...) {
      // Never throw from a destructor; the context teardown frees everything anyway.
    }
  }

  void render(const SE3d& T_w_c, ImageF& intensity, ImageF& depth) override {
    drawAndRead(T_w_c, read_i_, true);
    const Clock::time_point c2 = Clock::now();
    detail::applyRemap(plan_, read_i_, read_d_, intensity, depth);
    timings_.remap_s += seconds(c2, Clock::now());
    ++timings_.renders;
  }

  void renderNearest(const SE3d& T_w_c, ImageF& intensity, NearestDepthGrid* near) override {
    detail::checkNearestGrid(near, "Renderer::renderNearest");
    renderDeferred(T_w_c, &own_raw_, near);
    const Clock::time_point c2 = Clock::now();
    resolve(&own_raw_, intensity);
    timings_.remap_s += seconds(c2, Clock::now());
  }

  void renderDeferred(const SE3d& T_w_c, DeferredIntensity* raw, NearestDepthGrid* near) override {
    if (near) {
      detail::checkNearestGrid(near, "Renderer::renderDeferred");
      if (near->cell != rects_cell_) {
        cell_rects_ = detail::makeCellRects(plan_, near->cell);
        rects_cell_ = near->cell;
        updateFootprintMask();  // the cells' rectangles are read too
      }
    }
    raw->raw.resize(read_i_.size());
    drawAndRead(T_w_c, raw->raw, near != nullptr);
    if (near) {
      const Clock::time_point c2 = Clock::now();
      detail::nearestFromInverseDepth(plan_, cell_rects_, read_d_, near);
      timings_.remap_s += seconds(c2, Clock::now());
    }
    ++timings_.renders;
  }

  void resolve(DeferredIntensity* raw, ImageF& intensity) const override {
    // plan_ is fixed after construction: safe beside a concurrent renderDeferred
    detail::applyRemapIntensity(plan_, raw->raw, intensity);
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  }

  /// Rasterises the scene and reads the intensity back into `intensity` and, if `with_depth`,
  /// the inverse depth into read_d_ (APS frames need no depth).
  void drawAndRead(const SE3d& T_w_c, std::vector<float>& intensity, bool with_depth) {
    const Clock::time_point c0 = Clock::now();
    ctx_->makeCurrent();
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, 0, plan_.virt.width, plan_.virt.height);
    const float bg[4] = {cfg_.background, 0, 0, 0}, zero[4] = {0, 0, 0, 0}, one = 1.f;
    glClearBufferfv(GL_COLOR, 0, bg);
    glClearBufferfv(GL_COLOR, 1, zero);
    if (depth_test_) glClearBufferfv(GL_DEPTH, 0, &one);
    glUseProgram(prog_);
    const Eigen::Matrix4d T_c_w = T_w_c.inverse().matrix();
    glBindVertexArray(0);
    for (const Draw& d : draws_) {
      const Eigen::Matrix4f MV = toFloat(T_c_w * d.M_w_m);
      glUniformMatrix4fv(loc_model_view_, 1, GL_FALSE, MV.data());
      glUniformMatrix3fv(loc_normal_, 1, GL_FALSE, d.R_w_m.data());
      glUniform1f(loc_albedo_, d.albedo);
      glUniform1i(loc_has_tex_, d.tex != 0);
      glUniform2f(loc_tex_size_, d.tex_w, d.tex_h);
      glBindTexture(GL_TEXTURE_2D, d.tex);
      const GpuMesh& m = gpu_meshes_[d.mesh];
      glBindVertexArray(m.vao);
      glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(0);
    glFinish();  // rasterise now, so draw and read-back are timed apart
    const Clock::time_point c1 = Clock::now();
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, plan_.virt.width, plan_.virt.height, GL_RED, GL_FLOAT, intensity.data());
    if (with_depth) {
      glReadBuffer(GL_COLOR_ATTACHMENT1);
      glReadPixels(0, 0, plan_.virt.width, plan_.virt.height, GL_RED, GL_FLOAT, read_d_.data());
    }
    checkGl("render");
    timings_.draw_s += seconds(c0, c1);
    timings_.readback_s += seconds(c1, Clock::now());
  }

 public:
  RenderTimings timings() const override { return timings_; }

  const CameraModel& camera() const override { return cam_; }

  std::string info() const override {
    std::ostringstream os;
    os << ctx_->description() << "; virtual pinhole " << plan_.virt.width << "x" << plan_.virt.height
       << " (fx " << plan_.virt.fx << "), output " << cam_.width << "x" << cam_.height
       << ", supersample " << cfg_.supersample << ", anisotropy " << anisotropy_
       << ", exact magnification " << (cfg_.exact_magnification ? "on" : "off")
       << (depth_test_ ? "" : ", single planar mesh: no depth test");
    if (mask_on_) {
      os << ", footprint mask: shades " << std::fixed << std::setprecision(1)
         << 100.0 * double(mask_needed_) / double(read_i_.size()) << " % of the virtual pixels";
    }
    return os.str();
  }

 private:
  struct GpuMesh {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei count = 0;
  };
  struct Draw {
    size_t mesh = 0;
    GLuint tex = 0;
    float tex_w = 1.f, tex_h = 1.f;
    float albedo = 1.f;
    Eigen::Matrix4d M_w_m;
    Eigen::Matrix3f R_w_m;
  };

  void setupProgram() {
    const GLuint vs = compileShader(GL_VERTEX_SHADER, kVertexShader);
    std::string fsrc = kFragmentShader;  // insert the define after the #version line
    // Without a diffuse term the normal is neither normalised nor interpolated per fragment.
    fsrc.insert(fsrc.find('\n') + 1, std::string("#define EXACT_MAGNIFICATION ") +
                                         (cfg_.exact_magnification ? "1\n" : "0\n") +
                                         "#define HAS_DIFFUSE " + (cfg_.diffuse > 0.f ? "1\n" : "0\n"));
    prog_ = linkProgram(vs, compileShader(GL_FRAGMENT_SHADER, fsrc.c_str()), "shader program");
    glUseProgram(prog_);
    loc_model_view_ = glGetUniformLocation(prog_, "u_model_view");
    loc_normal_ = glGetUniformLocation(prog_, "u_normal_world");
    loc_albedo_ = glGetUniformLocation(prog_, "u_albedo");
    loc_has_tex_ = glGetUniformLocation(prog_, "u_has_tex");
    loc_tex_size_ = glGetUniformLocation(prog_, "u_tex_size");
    const Eigen::Matrix4f P = toFloat(detail::glProjection(plan_.virt, cfg_.z_near, cfg_.z_far));
    glUniformMatrix4fv(glGetUniformLocation(prog_, "u_proj"), 1, GL_FALSE, P.data());
    glUniform1i(glGetUniformLocation(prog_, "u_tex"), 0);
    glUniform1f(glGetUniformLocation(prog_, "u_ambient"), cfg_.ambient);
    glUniform1f(glGetUniformLocation(prog_, "u_diffuse"), cfg_.diffuse);
    const Eigen::Vector3f l = cfg_.light_dir_w.normalized().cast<float>();
    glUniform3f(glGetUniformLocation(prog_, "u_light_w"), l.x(), l.y(), l.z());
    glActiveTexture(GL_TEXTURE0);
    glDisable(GL_CULL_FACE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_BLEND);
    glDisable(GL_DITHER);
  }

  void setupFramebuffer() {
    const int w = plan_.virt.width, h = plan_.virt.height;
    glGenFramebuffers(1, &fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glGenRenderbuffers(3, rbs_);
    // With the footprint mask the depth buffer carries a stencil (same 32-bit float depth).
    const GLenum formats[3] = {GL_R32F, GL_R32F,
                               GLenum(cfg_.footprint_mask ? GL_DEPTH32F_STENCIL8 : GL_DEPTH_COMPONENT32F)};
    const GLenum points[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                              GLenum(cfg_.footprint_mask ? GL_DEPTH_STENCIL_ATTACHMENT : GL_DEPTH_ATTACHMENT)};
    for (int i = 0; i < 3; ++i) {
      glBindRenderbuffer(GL_RENDERBUFFER, rbs_[i]);
      glRenderbufferStorage(GL_RENDERBUFFER, formats[i], w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, points[i], GL_RENDERBUFFER, rbs_[i]);
    }
    const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, bufs);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("renderer: R32F/DEPTH32F framebuffer incomplete");
    checkGl("framebuffer set-up");
    // Anisotropic filtering: core in GL 4.6, EXT before; same enum value.
    GLint n = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint i = 0; i < n; ++i) {
      const char* e = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i)));
      if (e && (std::strcmp(e, "GL_EXT_texture_filter_anisotropic") == 0 ||
                std::strcmp(e, "GL_ARB_texture_filter_anisotropic") == 0)) {
        GLfloat mx = 1.f;
        glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY_EXT, &mx);
        anisotropy_ = std::max(1.f, std::min(cfg_.max_anisotropy, mx));
      }
    }
  }

  GLuint uploadTexture(const ImageF& img) {
    GLuint t = 0;
    glGenTextures(1, &t);
    textures_.push_back(t);
    glBindTexture(GL_TEXTURE_2D, t);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    // Row 0 (top of the image) goes to t = 0; assimp's FlipUVs makes the UVs agree.
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, img.width, img.height, 0, GL_RED, GL_FLOAT, img.data.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    if (cfg_.mipmaps) {
      glGenerateMipmap(GL_TEXTURE_2D);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
      if (anisotropy_ > 1.f) glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY_EXT, anisotropy_);
    } else {
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    }
    checkGl("texture upload");
    return t;
  }

  /// Marks the virtual pixels some read-back consumer uses (bilinear taps of every output
  /// sample, depth taps of the pixel centres, the nearest-depth cells' rectangles) and writes
  /// stencil 1 on all others, so that the early stencil test rejects them before shading.
  /// Pixels outside the mask keep the clear value, which nothing reads: images are unchanged.
  void updateFootprintMask() {
    if (!cfg_.footprint_mask || plan_.identity) return;
    const int vw = plan_.virt.width, vh = plan_.virt.height;
    std::vector<std::uint8_t> need(size_t(vw) * vh, 0);
    const auto markTap = [&](const detail::Tap& t) {  // bilinear(): idx, +1, -vw, -vw + 1
      for (const std::int32_t k : {t.idx, t.idx + 1, t.idx - vw, t.idx - vw + 1})
        if (k >= 0 && size_t(k) < need.size()) need[size_t(k)] = 1;
    };
    for (const detail::Tap& t : plan_.taps) markTap(t);
    for (const detail::Tap& t : plan_.centres) markTap(t);
    for (const detail::BufferRect& b : cell_rects_)
      for (int r = std::max(0, b.row0); r <= std::min(vh - 1, b.row1); ++r)
        for (int x = std::max(0, b.x0); x <= std::min(vw - 1, b.x1); ++x) need[size_t(r) * vw + x] = 1;
    mask_needed_ = size_t(std::count(need.begin(), need.end(), std::uint8_t(1)));
    // Quads (two triangles each) over the runs of unused pixels of every buffer row.
    std::vector<float> ndc;
    for (int r = 0; r < vh; ++r) {
      for (int x = 0; x < vw;) {
        if (need[size_t(r) * vw + x]) {
          ++x;
          continue;
        }
        int x1 = x;
        while (x1 < vw && !need[size_t(r) * vw + x1]) ++x1;
        const float xa = 2.f * float(x) / float(vw) - 1.f, xb = 2.f * float(x1) / float(vw) - 1.f;
        const float ya = 2.f * float(r) / float(vh) - 1.f, yb = 2.f * float(r + 1) / float(vh) - 1.f;
        for (const float v : {xa, ya, xb, ya, xb, yb, xa, ya, xb, yb, xa, yb}) ndc.push_back(v);
        x = x1;
      }
    }
    ctx_->makeCurrent();
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, 0, vw, vh);
    const GLint zero = 0;
    glStencilMask(0xFF);
    glClearBufferiv(GL_STENCIL, 0, &zero);
    if (!ndc.empty()) {
      if (!mask_prog_) {
        mask_prog_ = linkProgram(compileShader(GL_VERTEX_SHADER, kMaskVertexShader),
                                 compileShader(GL_FRAGMENT_SHADER, kMaskFragmentShader),
                                 "footprint mask program");
      }
      GLuint vao = 0, vbo = 0;
      glGenVertexArrays(1, &vao);
      glBindVertexArray(vao);
      glGenBuffers(1, &vbo);
      glBindBuffer(GL_ARRAY_BUFFER, vbo);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(ndc.size() * sizeof(float)), ndc.data(), GL_STATIC_DRAW);
      glEnableVertexAttribArray(0);
      glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
      glUseProgram(mask_prog_);
      glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      glDepthMask(GL_FALSE);
      glDisable(GL_DEPTH_TEST);
      glEnable(GL_STENCIL_TEST);
      glStencilFunc(GL_ALWAYS, 1, 0xFF);
      glStencilOp(GL_REPLACE, GL_REPLACE, GL_REPLACE);
      glDrawArrays(GL_TRIANGLES, 0, GLsizei(ndc.size() / 2));
      glFinish();
      glBindVertexArray(0);
      glDeleteBuffers(1, &vbo);
      glDeleteVertexArrays(1, &vao);
      glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glDepthMask(GL_TRUE);
      if (depth_test_) glEnable(GL_DEPTH_TEST);
    }
    // From now on: shade only where the stencil is 0, never write it.
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glStencilMask(0);
    checkGl("footprint mask");
    mask_on_ = true;
  }

  size_t uploadMesh(const detail::SubMesh& part) {
    GpuMesh m;
    glGenVertexArrays(1, &m.vao);
    glBindVertexArray(m.vao);
    glGenBuffers(1, &m.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(part.vertices.size() * sizeof(float)), part.vertices.data(),
                 GL_STATIC_DRAW);
    glGenBuffers(1, &m.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(part.indices.size() * sizeof(std::uint32_t)),
                 part.indices.data(), GL_STATIC_DRAW);
    const GLsizei stride = 8 * sizeof(float);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
    glBindVertexArray(0);
    m.count = GLsizei(part.indices.size());
    gpu_meshes_.push_back(m);
    checkGl("mesh upload");
    return gpu_meshes_.size() - 1;
  }

  CameraModel cam_;
  RendererConfig cfg_;
  RemapPlan plan_;
  std::unique_ptr<GlContext> ctx_;
  GLuint prog_ = 0, fbo_ = 0, rbs_[3] = {0, 0, 0};
  GLint loc_model_view_ = -1, loc_normal_ = -1, loc_albedo_ = -1, loc_has_tex_ = -1, loc_tex_size_ = -1;
  float anisotropy_ = 1.f;
  bool depth_test_ = true;
  GLuint mask_prog_ = 0;     // footprint stencil writer
  bool mask_on_ = false;     // the stencil test is active
  size_t mask_needed_ = 0;   // virtual pixels inside the footprint
  std::vector<GpuMesh> gpu_meshes_;
  std::vector<GLuint> textures_;
  std::vector<Draw> draws_;
  std::vector<float> read_i_, read_d_;
  DeferredIntensity own_raw_;  // renderNearest's read-back
  std::vector<detail::BufferRect> cell_rects_;  // for renderNearest, cell size rects_cell_
  int rects_cell_ = 0;
  RenderTimings timings_;
};

}  // namespace

std::unique_ptr<Renderer> makeOsmesaRenderer(const std::vector<MeshInstance>& meshes,
                                             const CameraModel& camera, const RendererConfig& config) {
  return std::make_unique<OsmesaRenderer>(meshes, camera, config);
}

}  // namespace gpeio::sim

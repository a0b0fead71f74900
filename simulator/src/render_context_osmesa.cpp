// OSMesa implementation of GlContext (see render_context.h).
#include <GL/osmesa.h>

#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "render_context.h"

namespace gpeio::sim::detail {
namespace {

// Serialises the environment set-up and context creation (setenv is not thread-safe).
std::mutex& contextMutex() {
  static std::mutex m;
  return m;
}

class OsmesaContext final : public GlContext {
 public:
  explicit OsmesaContext(int lp_num_threads) {
    std::lock_guard<std::mutex> lock(contextMutex());
    // Documented process-wide side effect: pick llvmpipe unless the user chose a driver.
    if (std::getenv("GALLIUM_DRIVER") == nullptr) setenv("GALLIUM_DRIVER", "llvmpipe", 0);
    if (lp_num_threads >= 0)  // 0: llvmpipe rasterises in the calling thread
      setenv("LP_NUM_THREADS", std::to_string(lp_num_threads).c_str(), 1);
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (ctx_ == nullptr)
      throw std::runtime_error("renderer: OSMesaCreateContextAttribs (GL 3.3 core) failed");
    dummy_.assign(size_t(kDummy) * kDummy * 4, 0);
    if (!OSMesaMakeCurrent(ctx_, dummy_.data(), GL_UNSIGNED_BYTE, kDummy, kDummy)) {
      OSMesaDestroyContext(ctx_);
      throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
    }
    const auto str = [](GLenum e) {
      const GLubyte* s = glGetString(e);
      return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    description_ = str(GL_RENDERER) + ", GL " + str(GL_VERSION);
  }
  ~OsmesaContext() override {
    if (OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(ctx_);
  }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void makeCurrent() override {
    if (OSMesaGetCurrentContext() == ctx_) return;
    if (!OSMesaMakeCurrent(ctx_, dummy_.data(), GL_UNSIGNED_BYTE, kDummy, kDummy))
      throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
  }
  std::string description() const override { return description_; }

 private:
  static constexpr int kDummy = 4;
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> dummy_;
  std::string description_;
};

}  // namespace

std::unique_ptr<GlContext> makeOsmesaContext(int lp_num_threads) {
  return std::make_unique<OsmesaContext>(lp_num_threads);
}

}  // namespace gpeio::sim::detail

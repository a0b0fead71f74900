// Private: the GL context behind the renderer. Only this class knows about OSMesa, so an
// EGL (surfaceless, llvmpipe) context can replace it when OSMesa disappears (Mesa >= 25.1).
// All GL entry points come from libOSMesa itself (it exports the full core API).
#pragma once

#include <memory>
#include <string>

namespace gpeio::sim::detail {

class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Makes the context current on the calling thread (no-op if it already is).
  virtual void makeCurrent() = 0;
  /// GL_RENDERER / GL_VERSION of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 ...".
  virtual std::string description() const = 0;
};

/// Creates a GL 3.3 core-profile OSMesa context (the default framebuffer is a tiny dummy:
/// all rendering goes to FBOs). Sets GALLIUM_DRIVER=llvmpipe if unset and LP_NUM_THREADS
/// from lp_num_threads (>= 0; 0 = no rasteriser thread) before the first context of the
/// process. Throws on failure.
std::unique_ptr<GlContext> makeOsmesaContext(int lp_num_threads);

}  // namespace gpeio::sim::detail

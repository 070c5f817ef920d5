#pragma once

#include <memory>
#include <string>

namespace nbv::sim {

// An OpenGL context current on the calling thread, without a display. Behind this small interface
// because upstream Mesa has removed OSMesa: EGL surfaceless is the drop-in alternative.
class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void MakeCurrent() = 0;
  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits); 4.5 (Compatibility ...)".
  virtual std::string Description() const = 0;
};

// OSMesa context with a width x height RGBA buffer, 24-bit depth and 8-bit stencil. `threads` is
// llvmpipe's thread count (LP_NUM_THREADS, 0 = render on this thread); it must be set before the
// first context of the process. Throws std::runtime_error if no context can be made.
std::unique_ptr<GlContext> CreateOsMesaContext(int width, int height, int threads);

}  // namespace nbv::sim

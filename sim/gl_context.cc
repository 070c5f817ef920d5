#include "sim/gl_context.h"

#include <GL/osmesa.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace nbv::sim {
namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext(int width, int height)
      : width_(width), height_(height), buffer_(static_cast<size_t>(width) * height * 4) {
    context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!context_) throw std::runtime_error("OSMesaCreateContextExt failed");
    MakeCurrent();
  }
  ~OsMesaContext() override { OSMesaDestroyContext(context_); }

  void MakeCurrent() override {
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
  }

  std::string Description() const override {
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return std::string(renderer ? renderer : "unknown") + "; OpenGL " +
           (version ? version : "unknown") + " (OSMesa)";
  }

 private:
  OSMesaContext context_ = nullptr;
  int width_;
  int height_;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> CreateOsMesaContext(int width, int height, int threads) {
  const std::string value = std::to_string(threads);
  setenv("LP_NUM_THREADS", value.c_str(), 1);
  return std::make_unique<OsMesaContext>(width, height);
}

}  // namespace nbv::sim

// render/gl/headless_renderer: the GL renderer with a context of its own (gl_context.h: EGL, no
// window), for programs that render images without showing them — `funcvol render`, the
// benchmarks, tests. The viewer makes its own window context and uses GlRenderer directly.
#pragma once
#include <string>

#include "funcvol/render/gl/gl_context.h"
#include "funcvol/render/gl/gl_renderer.h"
#include "funcvol/render/renderer.h"

namespace funcvol::gl {

class HeadlessRenderer final : public Renderer {
 public:
  HeadlessRenderer() = default;  // opens the context, then compiles the shaders; throws Error
  void set_field(const RenderField& field) override { renderer_.upload(field); }
  Image render(const Scene& scene, const RenderOptions& options,
               RenderStats* stats = nullptr) override {
    return renderer_.render(scene, options, stats);
  }
  // "gl: llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 … (software, no GPU)".
  std::string description() const override {
    return renderer_.description() + (context_.software() ? " (software, no GPU)" : "");
  }

 private:
  HeadlessContext context_;  // first: the renderer needs it current
  GlRenderer renderer_;
};

}  // namespace funcvol::gl

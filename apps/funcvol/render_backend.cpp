#include "render_backend.h"

#include <chrono>

#include "funcvol/core/error.h"
#ifdef FUNCVOL_HAVE_GL
#include "funcvol/render/gl/gl_context.h"
#include "funcvol/render/gl/gl_renderer.h"
#endif

namespace funcvol::cli {

namespace {

class CpuBackend : public RenderBackend {
 public:
  void set_field(const RenderField& field) override { field_ = &field; }
  Image render(const Scene& scene, const RenderOptions& options, RenderStats* stats) override {
    if (!field_) throw Error("render: no field");
    return render_cpu(scene, *field_, options, stats);
  }
  std::string description() const override { return "cpu (reference renderer)"; }

 private:
  const RenderField* field_ = nullptr;
};

#ifdef FUNCVOL_HAVE_GL
class GlBackend : public RenderBackend {
 public:
  void set_field(const RenderField& field) override { renderer_.upload(field); }
  Image render(const Scene& scene, const RenderOptions& options, RenderStats* stats) override {
    gl::GlRenderStats gl_stats;
    Image image = renderer_.render(scene, options, &gl_stats);
    if (stats) *stats = RenderStats{}, stats->seconds = gl_stats.seconds;
    return image;
  }
  std::string description() const override {
    return "gl: " + context_.renderer() + ", OpenGL " + context_.version() +
           (context_.software() ? " (software, no GPU)" : "");
  }

 private:
  gl::HeadlessContext context_;  // first: the renderer needs it current
  gl::GlRenderer renderer_;
};
#endif

}  // namespace

std::unique_ptr<RenderBackend> make_render_backend(const std::string& name) {
  if (name == "cpu") return std::make_unique<CpuBackend>();
  if (name == "gl") {
#ifdef FUNCVOL_HAVE_GL
    return std::make_unique<GlBackend>();
#else
    throw Error("--backend gl: this funcvol was built without OpenGL (FUNCVOL_GL=OFF)");
#endif
  }
  throw Error("--backend " + name + ": unknown backend (cpu or gl)");
}

}  // namespace funcvol::cli

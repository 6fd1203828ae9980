#include "render_backend.h"

#include "funcvol/core/error.h"
#include "funcvol/render/cpu/cpu_renderer.h"
#ifdef FUNCVOL_HAVE_GL
#include "funcvol/render/gl/headless_renderer.h"
#endif

namespace funcvol::cli {

std::unique_ptr<Renderer> make_render_backend(const std::string& name) {
  if (name == "cpu") return std::make_unique<CpuRenderer>();
  if (name == "gl") {
#ifdef FUNCVOL_HAVE_GL
    return std::make_unique<gl::HeadlessRenderer>();
#else
    throw Error("--backend gl: this funcvol was built without OpenGL (FUNCVOL_GL=OFF)");
#endif
  }
  throw Error("--backend " + name + ": unknown backend (cpu or gl)");
}

}  // namespace funcvol::cli

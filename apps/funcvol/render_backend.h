// The renderer behind `render`, `bench-render` (and the viewer's screenshots): the CPU reference
// renderer or the OpenGL one (headless EGL), behind one call, so the commands do not care which.
#pragma once
#include <memory>
#include <string>

#include "funcvol/render/cpu/cpu_renderer.h"

namespace funcvol::cli {

class RenderBackend {
 public:
  virtual ~RenderBackend() = default;
  // Makes `field` the one drawn next (the GL backend uploads its textures; timed apart).
  virtual void set_field(const RenderField& field) = 0;
  // Draws the field last set (it must still live). `stats`: the CPU renderer's counts; the GL
  // backend fills only `seconds`, the draw until glFinish, without the read-back.
  virtual Image render(const Scene& scene, const RenderOptions& options, RenderStats* stats) = 0;
  // "cpu (reference renderer)" / "gl: llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 …".
  virtual std::string description() const = 0;
};

// "cpu" or "gl"; throws Error for gl in a build without it, or when no GL 4.5 context opens.
std::unique_ptr<RenderBackend> make_render_backend(const std::string& name);

}  // namespace funcvol::cli

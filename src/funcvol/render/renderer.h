// render/renderer: the one interface of a volume renderer, which the CPU reference renderer
// (render/cpu) and the OpenGL renderer (render/gl) implement and the CLI, the viewer and the
// benchmarks call, so that none of them cares which one draws. A renderer draws one step's
// RenderField (render_field.h) as a Scene's camera sees it.
#pragma once
#include <string>

#include "funcvol/render/image.h"
#include "funcvol/render/render_field.h"
#include "funcvol/render/render_options.h"
#include "funcvol/render/scene.h"

namespace funcvol {

class Renderer {
 public:
  virtual ~Renderer() = default;
  // Makes `field` the one drawn next. The CPU renderer keeps a reference (the field must outlive
  // the draws); the GL renderer uploads its textures, after which the field may go.
  virtual void set_field(const RenderField& field) = 0;
  // Draws the field last set. `stats`: the CPU renderer fills every count; the GL renderer only
  // `seconds`, the draw until glFinish without the read-back. Throws Error on bad options.
  virtual Image render(const Scene& scene, const RenderOptions& options,
                       RenderStats* stats = nullptr) = 0;
  // "cpu (reference renderer)" / "gl: llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 …".
  virtual std::string description() const = 0;
};

}  // namespace funcvol

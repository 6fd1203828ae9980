// render/gl/gl_renderer: the OpenGL 4.5 volume renderer (paper §4.2–4.3, Fig. 3) — ray casting in
// a fragment shader, and view-aligned slicing as one proxy polygon per plane blended front to
// back — over the same RenderField and Scene as the CPU reference renderer, which it matches:
// the field's packed functions go into a buffer texture (4 RGBA texels per function: μ and s·λ,
// 1/(2σ²), the support box); the hierarchy's index grid (paper Fig. 6: 2^L_max voxels per side)
// into a 3D texture whose texel gives the voxel's list — the functions of its BSP/octree leaf
// that reach it — in a buffer texture of indices, and the bounds of their sum; a P-frame's cached
// f(t − 1) is a 3D float texture sampled trilinearly, and only the P-frame's own functions are
// evaluated on top. The cache itself is kept by render/'s PFrameCache (exact double sums) and
// uploaded when it changes, so both renderers draw the same f(t − 1).
// Transparent index voxels are skipped as the CPU renderer does. Needs a current 4.5 context
// (gl_context.h headless, or the viewer's window). No files.
#pragma once
#include <memory>
#include <string>

#include "funcvol/render/image.h"
#include "funcvol/render/render_field.h"
#include "funcvol/render/render_options.h"
#include "funcvol/render/renderer.h"
#include "funcvol/render/scene.h"

namespace funcvol::gl {

struct GlRenderStats {
  double upload_seconds = 0;  // textures of the last upload()
  double seconds = 0;         // the draw, finished (glFinish), without the read-back
};

class GlRenderer final : public Renderer {
 public:
  GlRenderer();  // compiles the shaders; throws Error
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // Uploads a step's field (functions, index, cache texture). The field may go away afterwards.
  void upload(const RenderField& field);
  void set_field(const RenderField& field) override { upload(field); }
  // Draws the uploaded field into an offscreen framebuffer of options.width × height and leaves
  // it bound for reading (the viewer blits it); throws Error on bad options or before upload().
  void draw(const Scene& scene, const RenderOptions& options, GlRenderStats* stats = nullptr);
  // draw() and read the pixels back (row 0 at the top, like the CPU renderer); stats->seconds is
  // the draw's.
  Image render(const Scene& scene, const RenderOptions& options,
               RenderStats* stats = nullptr) override;
  // "gl: RENDERER, OpenGL VERSION" of the current context.
  std::string description() const override;
  // The colour texture draw() wrote (RGBA32F), for the viewer.
  unsigned colour_texture() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace funcvol::gl

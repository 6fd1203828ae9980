// viewer/presenter: puts the renderer's picture on the window — its RGBA32F colour texture drawn
// over the whole default framebuffer with bilinear filtering (a reduced interactive drawing is
// stretched to the window). Slicing leaves premultiplied colour and opacity without the
// background (GlRenderer::render composites it on read-back); the presenter composites it the
// same way, so the window shows what a screenshot writes. Needs the window's context current.
#pragma once
#include "funcvol/render/gl/gl_objects.h"
#include "funcvol/render/transfer_function.h"

namespace funcvol::viewer {

class Presenter {
 public:
  Presenter();  // compiles its program; throws Error
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  // Draws `texture` into the default framebuffer of width × height; `premultiplied`: composite
  // over `background` (slicing).
  // Into the window's x..x + width columns (the panels' strip left of them in the background).
  void draw(unsigned texture, bool premultiplied, Rgb background, int x, int width, int height);

  // Keeps a copy of a texture_width × texture_height picture, to be shown while the renderer's
  // own texture is being redrawn band by band (refine.h).
  void hold(unsigned texture, int texture_width, int texture_height, bool premultiplied);
  void draw_held(Rgb background, int x, int width, int height);

 private:
  gl::Program program_;
  gl::VertexArray vao_;
  unsigned sampler_ = 0;
  gl::Texture held_;
  int held_width_ = 0, held_height_ = 0;
  bool held_premultiplied_ = false;
};

}  // namespace funcvol::viewer

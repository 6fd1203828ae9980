// render/gl/gl_context: an OpenGL 4.5 core context without a window — EGL on Mesa's surfaceless
// platform (llvmpipe on a machine without a GPU), or the first EGL device (the NVIDIA driver), or
// the default display — made current on the calling thread. The GL renderer draws into its own
// framebuffer objects, so no surface is needed. The viewer makes its own (GLFW) context instead;
// everything else in render/gl only needs *a* current 4.5 context. The only place besides the
// renderer that includes EGL. Throws Error when no 4.5 core context can be had.
#pragma once
#include <string>

namespace funcvol::gl {

class HeadlessContext {
 public:
  HeadlessContext();
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  void make_current();
  // GL_RENDERER and GL_VERSION of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }
  // True for Mesa's software rasterisers (llvmpipe, softpipe): no GPU.
  bool software() const;

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string renderer_, version_;
};

// GL_RENDERER and GL_VERSION of the current context (for reports).
std::string current_renderer();
std::string current_version();

}  // namespace funcvol::gl

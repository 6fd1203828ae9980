#include "funcvol/render/gl/gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <vector>

#include "funcvol/core/error.h"
#include "funcvol/render/gl/gl_api.h"

namespace funcvol::gl {

namespace {

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", unsigned(eglGetError()));
  return std::string("OpenGL (EGL): ") + what + " failed (EGL error " + code + ")";
}

// Displays to try, best first: Mesa's surfaceless platform, each EGL device, the default display.
std::vector<EGLDisplay> candidate_displays() {
  std::vector<EGLDisplay> out;
  auto platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  const char* extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const std::string ext = extensions ? extensions : "";
  if (platform_display && ext.find("EGL_MESA_platform_surfaceless") != std::string::npos) {
    EGLDisplay d = platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) out.push_back(d);
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (platform_display && query_devices &&
      ext.find("EGL_EXT_platform_device") != std::string::npos) {
    EGLDeviceEXT devices[8];
    EGLint count = 0;
    if (query_devices(8, devices, &count))
      for (EGLint i = 0; i < count; ++i) {
        EGLDisplay d = platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (d != EGL_NO_DISPLAY) out.push_back(d);
      }
  }
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY) out.push_back(d);
  return out;
}

}  // namespace

HeadlessContext::HeadlessContext() {
  std::string problem = "no EGL display";
  for (EGLDisplay display : candidate_displays()) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) {
      problem = egl_error("eglInitialize");
      continue;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      problem = egl_error("eglBindAPI(OpenGL)");
      continue;
    }
    const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    eglChooseConfig(display, config_attributes, &config, 1, &configs);
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         4,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         5,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    EGLContext context = eglCreateContext(display, configs ? config : EGLConfig(nullptr),
                                          EGL_NO_CONTEXT, context_attributes);
    if (context == EGL_NO_CONTEXT) {
      problem = egl_error("creating an OpenGL 4.5 core context");
      continue;
    }
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      problem = egl_error("eglMakeCurrent without a surface");
      eglDestroyContext(display, context);
      continue;
    }
    display_ = display;
    context_ = context;
    renderer_ = current_renderer();
    version_ = current_version();
    return;
  }
  throw Error(problem + " — the GL backend needs OpenGL 4.5 (Mesa's llvmpipe or a GPU driver)");
}

HeadlessContext::~HeadlessContext() {
  if (!display_) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  // The display stays initialised: EGL displays are shared per process, and terminating one
  // would pull it from under any other context on it.
}

void HeadlessContext::make_current() {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw Error(egl_error("eglMakeCurrent"));
}

bool HeadlessContext::software() const {
  return renderer_.find("llvmpipe") != std::string::npos ||
         renderer_.find("softpipe") != std::string::npos;
}

std::string current_renderer() {
  const GLubyte* r = glGetString(GL_RENDERER);
  return r ? reinterpret_cast<const char*>(r) : "unknown";
}

std::string current_version() {
  const GLubyte* v = glGetString(GL_VERSION);
  return v ? reinterpret_cast<const char*>(v) : "";
}

}  // namespace funcvol::gl

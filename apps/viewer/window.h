// viewer/window: the viewer's window — GLFW with an OpenGL 4.5 core, forward-compatible context
// (what render/gl needs current), and Dear ImGui on top of it (its GLFW and OpenGL3 backends,
// compiled from Debian's libimgui-dev sources). One per process; RAII, so an Error anywhere
// closes the window on its way out. The only place that sees GLFW besides the viewer's input.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

struct GLFWwindow;

namespace funcvol::viewer {

class Window {
 public:
  // Throws Error when there is no display or no 4.5 core context ("run under xvfb-run").
  Window(int width, int height, const std::string& title, bool visible);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  bool should_close() const;
  void close();
  // Waits up to `timeout` seconds for an event (an idle viewer sleeps), or only polls.
  void wait_events(double timeout);
  void poll_events();
  void begin_frame();  // ImGui's new frame, after the events
  void draw_ui();      // draws ImGui over what is in the default framebuffer
  void swap();
  // The default framebuffer as drawn so far (panels included), 8-bit RGB, row 0 at the top.
  std::vector<std::uint8_t> read_back(int& width, int& height) const;
  void framebuffer_size(int& width, int& height) const;
  // True once per press of a GLFW key code, while ImGui does not want the keyboard.
  bool key_pressed(int key);
  double time() const;
  // "llvmpipe (LLVM 15.0.6, 256 bits)": GL_RENDERER of the window's context.
  const std::string& renderer() const { return renderer_; }

 private:
  void release();  // ImGui, then the window and GLFW (a constructor that fails calls it too)

  GLFWwindow* window_ = nullptr;
  bool imgui_glfw_ = false, imgui_gl_ = false;
  std::array<bool, 512> down_{};
  std::string renderer_;
};

}  // namespace funcvol::viewer

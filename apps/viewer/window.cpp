#include "window.h"

#include "funcvol/render/gl/gl_api.h"  // before GLFW, which then adds no GL header of its own
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cstdlib>

#include "funcvol/core/error.h"

namespace funcvol::viewer {

namespace {

std::string& last_glfw_error() {
  static std::string message;
  return message;
}

void on_glfw_error(int, const char* description) {
  last_glfw_error() = description ? description : "";
}

std::string glfw_problem() {
  return last_glfw_error().empty() ? std::string() : " (" + last_glfw_error() + ")";
}

}  // namespace

Window::Window(int width, int height, const std::string& title, bool visible) {
  glfwSetErrorCallback(on_glfw_error);
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((!display || !*display) && (!wayland || !*wayland))
    throw Error(
        "view: no display to open a window on (DISPLAY is not set); on a machine "
        "without one, run it under xvfb-run");
  if (!glfwInit()) throw Error("view: cannot initialise GLFW" + glfw_problem());
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  // The volume is drawn into the renderer's own framebuffer; the window needs no depth buffer.
  glfwWindowHint(GLFW_DEPTH_BITS, 0);
  glfwWindowHint(GLFW_STENCIL_BITS, 0);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string problem = glfw_problem();
    glfwTerminate();
    throw Error("view: cannot open a " + std::to_string(width) + "x" + std::to_string(height) +
                " window with an OpenGL 4.5 core context" + problem);
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);  // a fast GPU need not spin faster than the display
  if (const auto* r = glGetString(GL_RENDERER)) renderer_ = reinterpret_cast<const char*>(r);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's directory
  ImGui::StyleColorsDark();
  ImGui::GetStyle().Alpha = 0.92f;
  imgui_glfw_ = ImGui_ImplGlfw_InitForOpenGL(window_, true);
  imgui_gl_ = imgui_glfw_ && ImGui_ImplOpenGL3_Init("#version 450");
  if (!imgui_gl_) {
    release();
    throw Error("view: Dear ImGui could not start on this OpenGL context");
  }
}

Window::~Window() { release(); }

void Window::release() {
  if (imgui_gl_) ImGui_ImplOpenGL3_Shutdown();
  if (imgui_glfw_) ImGui_ImplGlfw_Shutdown();
  if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
  imgui_gl_ = imgui_glfw_ = false;
  if (window_) {
    glfwDestroyWindow(window_);
    window_ = nullptr;
    glfwTerminate();
  }
}

bool Window::should_close() const { return glfwWindowShouldClose(window_); }
void Window::close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::wait_events(double timeout) { glfwWaitEventsTimeout(timeout); }
void Window::poll_events() { glfwPollEvents(); }
double Window::time() const { return glfwGetTime(); }

void Window::begin_frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void Window::draw_ui() {
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void Window::swap() { glfwSwapBuffers(window_); }

std::vector<std::uint8_t> Window::read_back(int& width, int& height) const {
  framebuffer_size(width, height);
  std::vector<std::uint8_t> rgb(std::size_t(width) * std::size_t(height) * 3);
  std::vector<std::uint8_t> rows(rgb.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  const std::size_t row = std::size_t(width) * 3;
  for (int y = 0; y < height; ++y)  // GL's rows run bottom-up
    std::copy_n(rows.data() + std::size_t(height - 1 - y) * row, row,
                rgb.data() + std::size_t(y) * row);
  return rgb;
}

void Window::framebuffer_size(int& width, int& height) const {
  glfwGetFramebufferSize(window_, &width, &height);
}

bool Window::key_pressed(int key) {
  if (key < 0 || key >= int(down_.size())) return false;
  const bool down = glfwGetKey(window_, key) == GLFW_PRESS;
  const bool pressed = down && !down_[std::size_t(key)];
  down_[std::size_t(key)] = down;
  return pressed && !ImGui::GetIO().WantCaptureKeyboard;
}

}  // namespace funcvol::viewer

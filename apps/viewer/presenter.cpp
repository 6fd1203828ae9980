#include "presenter.h"

namespace funcvol::viewer {

namespace {

// One triangle that covers the viewport; uv runs 0..1 over it (GL's rows bottom-up, as the
// renderer's texture).
const char* kVertex = R"(#version 450 core
out vec2 uv;
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  uv = p;
  gl_Position = vec4(2.0 * p - 1.0, 0.0, 1.0);
}
)";

const char* kFragment = R"(#version 450 core
in vec2 uv;
out vec4 colour;
layout(binding = 0) uniform sampler2D picture;
uniform bool premultiplied;
uniform vec3 background;
void main() {
  vec4 c = texture(picture, uv);
  colour = vec4(premultiplied ? c.rgb + (1.0 - c.a) * background : c.rgb, 1.0);
}
)";

}  // namespace

Presenter::Presenter()
    : program_(gl::link_program("viewer presenter", kVertex, kFragment)),
      vao_(gl::create_vertex_array()) {
  // A sampler object of our own: the texture belongs to the renderer, its state stays as it is.
  glCreateSamplers(1, &sampler_);
  glSamplerParameteri(sampler_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glSamplerParameteri(sampler_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glSamplerParameteri(sampler_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glSamplerParameteri(sampler_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

Presenter::~Presenter() {
  if (sampler_) glDeleteSamplers(1, &sampler_);
}

void Presenter::draw(unsigned texture, bool premultiplied, Rgb background, int x, int width,
                     int height) {
  const GLuint program = program_.get();
  glProgramUniform1i(program, glGetUniformLocation(program, "premultiplied"), premultiplied);
  glProgramUniform3f(program, glGetUniformLocation(program, "background"), background.r,
                     background.g, background.b);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(background.r, background.g, background.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);  // the panels' strip too
  glViewport(x, 0, width, height);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(program);
  glBindVertexArray(vao_.get());
  glBindTextureUnit(0, texture);
  glBindSampler(0, sampler_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindSampler(0, 0);  // ImGui samples its font through the texture's own state
}

void Presenter::hold(unsigned texture, int texture_width, int texture_height, bool premultiplied) {
  if (!held_ || held_width_ != texture_width || held_height_ != texture_height) {
    held_ = gl::create_texture(GL_TEXTURE_2D);
    glTextureStorage2D(held_.get(), 1, GL_RGBA32F, texture_width, texture_height);
    held_width_ = texture_width;
    held_height_ = texture_height;
  }
  glCopyImageSubData(texture, GL_TEXTURE_2D, 0, 0, 0, 0, held_.get(), GL_TEXTURE_2D, 0, 0, 0, 0,
                     texture_width, texture_height, 1);
  held_premultiplied_ = premultiplied;
}

void Presenter::draw_held(Rgb background, int x, int width, int height) {
  if (held_) draw(held_.get(), held_premultiplied_, background, x, width, height);
}

}  // namespace funcvol::viewer

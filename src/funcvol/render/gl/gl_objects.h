// render/gl/gl_objects: move-only owners of GL names (textures, buffers, framebuffers, vertex
// arrays, programs), so that no GL object outlives its use or leaks on an exception; and shader
// compilation that turns the driver's log into an Error. Need a current context.
#pragma once
#include <string>
#include <utility>

#include "funcvol/render/gl/gl_api.h"

namespace funcvol::gl {

// One GL name with its delete function.
template <void (*Delete)(GLuint)>
class Name {
 public:
  Name() = default;
  explicit Name(GLuint id) : id_(id) {}
  ~Name() { reset(); }
  Name(Name&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Name& operator=(Name&& o) noexcept {
    if (this != &o) reset(), id_ = std::exchange(o.id_, 0);
    return *this;
  }
  Name(const Name&) = delete;
  Name& operator=(const Name&) = delete;
  GLuint get() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

namespace detail {
inline void delete_texture(GLuint id) { glDeleteTextures(1, &id); }
inline void delete_buffer(GLuint id) { glDeleteBuffers(1, &id); }
inline void delete_framebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
inline void delete_vertex_array(GLuint id) { glDeleteVertexArrays(1, &id); }
inline void delete_program(GLuint id) { glDeleteProgram(id); }
}  // namespace detail

using Texture = Name<detail::delete_texture>;
using Buffer = Name<detail::delete_buffer>;
using Framebuffer = Name<detail::delete_framebuffer>;
using VertexArray = Name<detail::delete_vertex_array>;
using Program = Name<detail::delete_program>;

// glCreate* (direct state access, GL 4.5).
Texture create_texture(GLenum target);
Buffer create_buffer();
Framebuffer create_framebuffer();
VertexArray create_vertex_array();

// Compiles and links a vertex + fragment program; throws Error with the driver's log and the
// shader's name.
Program link_program(const std::string& name, const std::string& vertex_source,
                     const std::string& fragment_source);

// Throws Error "OpenGL: WHAT: error 0x…" if the GL error flag is set.
void check(const char* what);

}  // namespace funcvol::gl

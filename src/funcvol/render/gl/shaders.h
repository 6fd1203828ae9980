// render/gl/shaders: the GLSL sources of the GL renderer (ray casting and slicing fragment
// shaders over the packed functions, the hierarchy index and the P-frame cache texture).
#pragma once
#include <string>

namespace funcvol::gl {

const char* vertex_shader();        // a triangle over the viewport (ray casting)
const char* slice_vertex_shader();  // slicing's proxy polygons
std::string raycast_shader();
std::string slice_shader();

}  // namespace funcvol::gl

// The renderer behind `render` (and bench/bench_render): the CPU reference renderer or the OpenGL
// one (headless EGL), chosen by name, behind the library's one Renderer interface.
#pragma once
#include <memory>
#include <string>

#include "funcvol/render/renderer.h"

namespace funcvol::cli {

// "cpu" or "gl"; throws Error for gl in a build without it, or when no GL 4.5 context opens.
std::unique_ptr<Renderer> make_render_backend(const std::string& name);

}  // namespace funcvol::cli

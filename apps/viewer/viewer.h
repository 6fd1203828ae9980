// viewer: `funcvol view FILE` — an interactive window onto an encoded sequence (issue #6): the
// GL renderer's picture fills the window, ImGui panels on top steer time (play, loop, speed), the
// renderer (ray casting/slicing, global/BSP/octree, samples, cache) and the transfer function;
// the mouse orbits, zooms and pans. --screenshot renders one frame and exits, --script runs a
// list of commands (script.h). The CLI reads the file and parses the options; this is what runs
// after that. Needs a display (X11; Xvfb will do) and OpenGL 4.5 (Mesa's llvmpipe will do).
#pragma once
#include <filesystem>

#include "funcvol/codec/sequence.h"
#include "funcvol/render/cpu/cpu_renderer.h"
#include "funcvol/render/scene.h"
#include "funcvol/render/step_field.h"

namespace funcvol::viewer {

struct ViewerConfig {
  std::filesystem::path file;  // for the title and screenshot names
  Scene scene;                 // the start (and R-reset) camera, transfer function, background
  RenderOptions render;        // method, samples, termination; width × height: the window
  StepFieldOptions field;      // hierarchy and cache
  std::size_t step = 0;
  std::filesystem::path screenshot;  // non-empty: draw `step` once into this PNG and exit
  std::filesystem::path script;      // non-empty: run these commands (script.h)
  bool overwrite = false;            // --force: screenshots may replace existing files
  bool adaptive = true;              // reduced drawings while interacting (quality.h)
};

// Opens the window and runs until it is closed or the script quits; returns the exit code.
// Throws Error (one line, naming the file where there is one) before or after the window opened;
// the window is closed by then.
int run_viewer(const Sequence& sequence, const ViewerConfig& config);

}  // namespace funcvol::viewer

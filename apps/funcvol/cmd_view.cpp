// funcvol view FILE: the interactive viewer (apps/viewer, issue #6) — the GL renderer in a
// window with panels for time, rendering and the transfer function. --screenshot draws one step
// into a PNG and exits; --script runs a list of viewer commands (for tests and recordings). The
// file and the options are checked here, before any window opens. A build without GLFW/ImGui
// (FUNCVOL_VIEWER off) keeps the subcommand and says so.
#include <memory>
#include <optional>

#include "commands.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "render_setup.h"
#ifdef FUNCVOL_HAVE_VIEWER
#include "viewer.h"
#endif

namespace funcvol::cli {

void add_view(CLI::App& app, const Globals& globals) {
  struct Args {
    bool force = false;
    std::string file, screenshot, script;
    std::optional<std::size_t> step;
    bool fixed_quality = false;
    RenderArgs render;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "interactive viewer (GLFW + OpenGL 4.5): play the steps, orbit, change the "
      "renderer and edit the transfer function");
  sub->add_option("file", args->file, ".fvol file")->required();
  sub->add_option("--step", args->step,
                  "step shown first (and the one --screenshot draws; default: 0)");
  auto* shot = sub->add_option(
      "--screenshot", args->screenshot,
      "draw the step once at --size into this PNG and exit (default: none, the window)");
  sub->add_option("--script", args->script,
                  "run viewer commands from FILE (step T, method slice, hierarchy bsp, "
                  "screenshot out.png, quit, ...; see apps/viewer/script.h; default: none)")
      ->excludes(shot);
  sub->add_flag("--fixed-quality", args->fixed_quality,
                "always draw at full size and samples (default: reduced while interacting)");
  sub->add_flag("-f,--force", args->force,
                "screenshots and saved transfer functions may "
                "overwrite existing files");
  add_render_options(sub, args->render, true);
  // The viewer always draws with OpenGL in its window; --size is the window's size.
  sub->remove_option(sub->get_option("--backend"));
  sub->callback([args, &globals] {
#ifndef FUNCVOL_HAVE_VIEWER
    throw Error(
        "view: this funcvol was built without the viewer (it needs GLFW, Dear ImGui and "
        "OpenGL: install libglfw3-dev libimgui-dev, then reconfigure with "
        "-DFUNCVOL_VIEWER=ON)");
#else
    args->render.memory = globals.memory();
    check_render_args(args->render);
    check_outputs({args->screenshot}, {args->file}, args->force);
    const Sequence sequence = read_sequence(args->file);
    if (sequence.size() == 0) throw Error(args->file + ": holds no steps");
    const std::size_t step = args->step.value_or(0);
    if (step >= sequence.size())
      throw Error("--step " + std::to_string(step) + ": " + args->file + " has steps 0.." +
                  std::to_string(sequence.size() - 1));
    viewer::ViewerConfig config;
    config.file = args->file;
    // One colour scale for the whole sequence, as `render --steps 0:N-1` uses.
    config.scene = make_scene(args->render, sequence, 0, sequence.size() - 1);
    config.render = render_options(args->render);
    config.field = step_field_options(args->render);
    config.step = step;
    config.screenshot = args->screenshot;
    config.script = args->script;
    config.overwrite = args->force;
    config.adaptive = !args->fixed_quality;
    if (const int code = viewer::run_viewer(sequence, config); code != 0)
      throw Error("view: exited with code " + std::to_string(code));
#endif
  });
}

}  // namespace funcvol::cli

// What a script line does (script.h lists them), screenshots and the status line. A script
// command that fails is an Error naming the script's line; the viewer then closes and exits 1.
#include <cstdio>

#include "funcvol/core/error.h"
#include "funcvol/io/paraview_preset.h"
#include "funcvol/io/png_writer.h"
#include "viewer_app.h"

namespace funcvol::viewer {

void Viewer::run_script(double now) {
  // Commands run back to back within a frame, except that `wait` and `drag` hand the following
  // ones to later frames.
  while (quit_code_ < 0 && drag_frames_ == 0) {
    const ScriptCommand* command = script_.next(now);
    if (!command) return;
    try {
      apply(*command, now);
    } catch (const Error& e) {
      throw Error(config_.script.string() + ":" + std::to_string(command->line) + ": " + e.what());
    }
  }
}

void Viewer::apply(const ScriptCommand& c, double now) {
  const std::string& v = c.verb;
  const std::string word = c.words.empty() ? std::string() : c.words[0];
  const auto number = [&](std::size_t i) { return c.numbers.at(i); };
  Camera camera = orbit_.camera();
  if (v == "step") {
    set_step(std::size_t(number(0)));
  } else if (v == "method") {
    set_method(parse_render_method(word));
  } else if (v == "hierarchy") {
    if (word == "none")
      field_options_.hierarchy.reset();
    else
      field_options_.hierarchy = parse_hierarchy_type(word);
  } else if (v == "samples") {
    render_options_.samples = int(number(0));
    redraw_ = true;
  } else if (v == "cache") {
    field_options_.use_cache = word != "off";
    if (!c.numbers.empty()) field_options_.cache.resolution = int(number(0));
  } else if (v == "tf") {
    if (word.ends_with(".json"))
      tf_.load(word);
    else
      tf_.set_preset(word);
  } else if (v == "range") {
    if (c.numbers.empty())
      tf_.set_range(config_.scene.transfer_function.lo(), config_.scene.transfer_function.hi());
    else
      tf_.set_range(number(0), number(1));
  } else if (v == "azimuth" || v == "elevation" || v == "distance") {
    (v == "azimuth"     ? camera.azimuth
     : v == "elevation" ? camera.elevation
                        : camera.distance) = number(0);
    orbit_.set_camera(camera);
    redraw_ = true;
  } else if (v == "orbit") {
    orbit_.orbit(number(0), number(1));
    redraw_ = true;
  } else if (v == "pan") {
    orbit_.pan(number(0), number(1), std::max(1, height_));
    redraw_ = true;
  } else if (v == "zoom") {
    orbit_.zoom(number(0));
    redraw_ = true;
  } else if (v == "drag") {
    drag_frames_ = int(number(0));
    drag_dx_ = number(1) / drag_frames_;
    drag_dy_ = number(2) / drag_frames_;
  } else if (v == "reset") {
    orbit_.reset();
    redraw_ = true;
  } else if (v == "play") {
    if (const auto start = playback_.play(step_.step())) set_step(*start);
  } else if (v == "pause") {
    playback_.pause();
  } else if (v == "loop") {
    playback_.loop = word == "on";
  } else if (v == "speed") {
    playback_.speed = number(0);
  } else if (v == "adaptive") {
    quality_.options().adaptive = word == "on";
  } else if (v == "wait") {
    script_.wait_until(now + number(0));
  } else if (v == "status") {
    std::printf("%s\n", status_line().c_str());
    std::fflush(stdout);
  } else if (v == "screenshot") {
    screenshot(word, config_.overwrite);
  } else if (v == "panels") {
    show_panels_ = word != "off";
    open_all_panels_ = word == "all";
  } else if (v == "window-shot") {
    window_shot_ = word;
  } else if (v == "save-tf") {
    save_paraview_preset(tf_.function(), word, config_.overwrite);
  } else if (v == "quit") {
    quit_code_ = 0;
  } else {
    throw Error("unknown command '" + v + "'");  // parse_script lets none through
  }
}

void Viewer::screenshot(const std::filesystem::path& file, bool overwrite) {
  apply_changes();
  // The render size: the window's framebuffer (the --screenshot window is --size exactly).
  int width = config_.render.width, height = config_.render.height;
  if (config_.screenshot.empty()) {
    window_.framebuffer_size(width, height);
    width = std::max(1, width - strip());
  }
  RenderOptions options = render_options_;
  options.width = width;
  options.height = height;
  RenderStats stats;
  const Image image = renderer_.render(scene_, options, &stats);
  write_png(file, image.width, image.height, image.to_rgb8(), overwrite);
  // The texture now holds the full picture: show it, and it needs no refinement.
  refine_.cancel();
  quality_.settle();
  showing_held_ = false;
  drawn_ = {width, height, options.samples, 1, true};
  drawn_method_ = options.method;
  draw_seconds_ = stats.seconds;
  width_ = width;
  height_ = height;
  redraw_ = false;
  message_ = "wrote " + file.string();
  if (script_.active() || !config_.screenshot.empty()) {
    std::printf("%s: %dx%d, step %zu, %s\n", file.string().c_str(), width, height, step_.step(),
                to_string(options.method));
    std::fflush(stdout);
  }
}

std::filesystem::path Viewer::next_screenshot_name() const {
  // tornado_t0003.png, then tornado_t0003_2.png, …: a key press never replaces a file.
  const std::string stem = config_.file.stem().string();
  for (int n = 1;; ++n) {
    char name[64];
    std::snprintf(name, sizeof name, n == 1 ? "_t%04zu.png" : "_t%04zu_%d.png", step_.step(), n);
    std::filesystem::path p = stem;
    p += name;
    if (!std::filesystem::exists(p)) return p;
  }
}

std::string Viewer::status_line() const {
  const Frame& f = step_.frame();
  const StepField& s = step_.field();
  char line[512];
  std::snprintf(line, sizeof line,
                "step %zu/%zu %s mode %d, %zu functions, e_max %.4f e_rms %.4f, %s %s, "
                "drawn %dx%d x %d%s in %.4f s, %.1f fps, %.1f drawings/s",
                step_.step(), step_.steps() - 1, s.type == FrameType::I ? "I" : "P", int(f.mode),
                s.functions, f.stats.e_max_curr, f.stats.e_rms_curr, to_string(drawn_method_),
                step_.options().hierarchy ? to_string(*step_.options().hierarchy) : "global",
                drawn_.width, drawn_.height, drawn_.samples, drawn_.full ? "" : " (reduced)",
                draw_seconds_, fps_, draws_per_second_);
  std::string text = line;
  const Camera& camera = orbit_.camera();
  std::snprintf(line, sizeof line, ", camera azimuth %.1f elevation %.1f distance %.3f",
                camera.azimuth, camera.elevation, camera.distance);
  text += line;
  if (playback_.playing()) {
    std::snprintf(line, sizeof line, ", playing at %.1f steps/s", playback_.achieved_speed());
    text += line;
  }
  return text;
}

}  // namespace funcvol::viewer

// The viewer's frame loop: events, ImGui panels, mouse and keys, the script, playback; then the
// volume is drawn when something changed (at the size quality.h picks) and presented, and ImGui
// goes on top. An idle viewer waits for events instead of spinning.
#include <imgui.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>

#include "funcvol/core/error.h"
#include "funcvol/io/png_writer.h"
#include "viewer_app.h"

namespace funcvol::viewer {

namespace {

QualityOptions quality_options(bool adaptive) {
  QualityOptions o;
  o.adaptive = adaptive;
  return o;
}

ScriptRunner load_script(const ViewerConfig& config, std::size_t steps) {
  if (config.script.empty()) return {};
  return ScriptRunner(parse_script(config.script, steps));
}

std::string title(const ViewerConfig& config) {
  return "funcvol view — " + config.file.filename().string();
}

}  // namespace

Viewer::Viewer(const Sequence& sequence, const ViewerConfig& config)
    : sequence_(sequence),
      config_(config),
      step_(sequence, config.field, config.step),
      script_(load_script(config, sequence.size())),
      orbit_(config.scene.camera),
      playback_(sequence.size()),
      quality_(quality_options(config.adaptive)),
      tf_(config.scene.transfer_function),
      field_options_(config.field),
      render_options_(config.render),
      // --screenshot draws one frame and leaves: no need to show the window for it.
      // The volume at --size beside a strip for the panels, so that they cover none of it.
      window_(config.render.width + (config.screenshot.empty() ? kPanelStrip : 0),
              config.render.height, title(config), config.screenshot.empty()),
      scene_(config.scene) {
  render_options_.validate();
}

int Viewer::run() {
  if (!config_.screenshot.empty()) {
    screenshot(config_.screenshot, config_.overwrite);
    return 0;
  }
  last_time_ = window_start_ = window_.time();
  while (quit_code_ < 0 && !window_.should_close()) frame();
  return std::max(quit_code_, 0);
}

void Viewer::frame() {
  const bool busy = redraw_ || playback_.playing() || quality_.refine_pending() ||
                    refine_.active() || drag_frames_ > 0 || (script_.active() && !script_.done());
  busy_ = busy;
  if (busy)
    window_.poll_events();
  else
    window_.wait_events(0.25);  // sleep until the user does something
  const double now = window_.time();
  const double seconds = now - last_time_;
  last_time_ = now;
  frame_drawing_ = 0;

  window_.begin_frame();
  bool interacting = handle_input();
  if (show_panels_) panels();
  interacting = interacting || ImGui::IsAnyItemActive() || playback_.playing();
  run_script(now);
  if (drag_frames_ > 0) {
    orbit_.orbit(drag_dx_, drag_dy_);
    --drag_frames_;
    redraw_ = interacting = true;
  }
  if (const auto next = playback_.advance(seconds, step_.step())) set_step(*next);
  apply_changes();

  int width = 0, height = 0;
  window_.framebuffer_size(width, height);
  width -= strip();
  if (width != width_ || height != height_) redraw_ = true;
  if (width > 0 && height > 0) {  // 0 × 0: minimised
    draw(width, height, interacting, now);
    overlay(width, height);
  }
  window_.draw_ui();
  // What the frame cost besides the volume (panels, playback, presenting; not the swap, which may
  // wait for the display): the next interactive drawing gets the rest of the frame budget.
  if (busy) quality_.record_frame(window_.time() - now, frame_drawing_);
  if (!window_shot_.empty()) {  // the window as the user sees it, panels and all
    int w = 0, h = 0;
    const std::vector<std::uint8_t> rgb = window_.read_back(w, h);
    write_png(window_shot_, w, h, rgb, config_.overwrite);
    window_shot_.clear();
  }
  window_.swap();
  count_frame(now);
}

bool Viewer::handle_input() {
  const ImGuiIO& io = ImGui::GetIO();
  // A drag starts where a button went down over the volume (not over a panel) and follows the
  // mouse from there: motion before the press is not part of it, even when a slow frame delivers
  // the motion and the press together, and the motion that comes with the release still counts.
  const bool pressed = io.MouseClicked[0] || io.MouseClicked[1] || io.MouseClicked[2];
  if (pressed && !io.WantCaptureMouse && !drag_.active) {
    drag_.active = true;
    drag_.pan = !io.MouseClicked[0] || io.KeyShift;  // right or middle button, or shift
    drag_.x = io.MousePos.x;
    drag_.y = io.MousePos.y;
  } else if (drag_.active) {
    const double dx = io.MousePos.x - drag_.x, dy = io.MousePos.y - drag_.y;
    drag_.x = io.MousePos.x;
    drag_.y = io.MousePos.y;
    if (dx != 0 || dy != 0) {
      if (drag_.pan)
        orbit_.pan(dx, dy, int(io.DisplaySize.y));
      else
        orbit_.orbit(dx, dy);
      redraw_ = true;
    }
    if (!io.MouseDown[0] && !io.MouseDown[1] && !io.MouseDown[2]) drag_.active = false;
  }
  bool dragging = drag_.active;
  if (io.MouseWheel != 0 && !io.WantCaptureMouse) {
    orbit_.zoom(io.MouseWheel);
    redraw_ = dragging = true;
  }
  if (window_.key_pressed(GLFW_KEY_R)) {
    orbit_.reset();
    redraw_ = true;
  }
  if (window_.key_pressed(GLFW_KEY_S)) {
    try {
      screenshot(next_screenshot_name(), false);
    } catch (const Error& e) {
      message_ = e.what();
    }
  }
  if (window_.key_pressed(GLFW_KEY_SPACE)) {
    if (playback_.playing())
      playback_.pause();
    else if (const auto start = playback_.play(step_.step()))
      set_step(*start);
  }
  if (window_.key_pressed(GLFW_KEY_H)) show_panels_ = !show_panels_;
  if (window_.key_pressed(GLFW_KEY_RIGHT) && step_.step() + 1 < step_.steps())
    set_step(step_.step() + 1);
  if (window_.key_pressed(GLFW_KEY_LEFT) && step_.step() > 0) set_step(step_.step() - 1);
  return dragging;
}

void Viewer::set_step(std::size_t t) {
  if (t >= step_.steps()) return;
  step_.show(t);  // StepFieldBuilder: t + 1 extends the P-frame cache, a jump rebuilds it
}

void Viewer::set_method(RenderMethod method) {
  if (render_options_.method == method) return;
  render_options_.method = method;
  redraw_ = true;
}

void Viewer::apply_changes() {
  if (!same_field_options(field_options_, step_.options())) {
    try {
      step_.set_options(field_options_);
    } catch (const Error& e) {
      if (script_.active()) throw;
      message_ = e.what();
      field_options_ = step_.options();
    }
  }
  if (step_.generation() != uploaded_) {
    renderer_.upload(step_.field().field);
    uploaded_ = step_.generation();
    redraw_ = true;
  }
  if (tf_.revision() != tf_revision_) {
    scene_.transfer_function = tf_.function();
    tf_revision_ = tf_.revision();
    redraw_ = true;
  }
  scene_.camera = orbit_.camera();
}

void Viewer::draw(int width, int height, bool interacting, double now) {
  const int key = cost_key();
  const int samples = render_options_.samples;
  if (const auto size = quality_.plan(now, redraw_, interacting, width, height, samples, key)) {
    refine_.cancel();
    showing_held_ = false;
    const double predicted = quality_.predict(width, height, samples, key);
    if (size->full && quality_.options().adaptive && drawn_.width > 0 &&
        (predicted < 0 || predicted > quality_.budget())) {
      // Too slow for one frame: keep showing the reduced picture while bands replace it.
      presenter_.hold(renderer_.colour_texture(), drawn_.width, drawn_.height,
                      drawn_method_ == RenderMethod::Slice);
      showing_held_ = true;
      RenderOptions options = render_options_;
      options.width = width;
      options.height = height;
      refine_.start(options, predicted > 0 ? predicted / height : -1.0);
    } else {
      draw_volume(*size, key);
    }
    width_ = width;
    height_ = height;
    redraw_ = false;
  }
  if (refine_.active()) {
    double seconds = 0;
    int rows = 0;
    const bool done = refine_.step(renderer_, scene_, quality_.budget(), &seconds, &rows);
    if (rows > 0) quality_.record({width, rows, samples, 1, true}, seconds, key);
    frame_drawing_ += seconds;
    if (done) {
      showing_held_ = false;
      drawn_ = {width, height, samples, 1, true};
      drawn_method_ = render_options_.method;
      draw_seconds_ = refine_.total_seconds();
      ++window_draws_;
    }
  }
  if (showing_held_)
    presenter_.draw_held(scene_.background, strip(), width, height);
  else
    presenter_.draw(renderer_.colour_texture(), drawn_method_ == RenderMethod::Slice,
                    scene_.background, strip(), width, height);
}

int Viewer::cost_key() const {
  return int(step_.field().type) * 4 + int(render_options_.method) * 2 +
         (step_.options().hierarchy ? 1 : 0);
}

void Viewer::draw_volume(const DrawSize& size, int key) {
  RenderOptions options = render_options_;
  options.width = size.width;
  options.height = size.height;
  options.samples = size.samples;
  gl::GlRenderStats stats;
  renderer_.draw(scene_, options, &stats);
  quality_.record(size, stats.seconds, key);
  frame_drawing_ += stats.seconds;
  drawn_ = size;
  drawn_method_ = options.method;
  draw_seconds_ = stats.seconds;
  ++window_draws_;
}

void Viewer::count_frame(double now) {
  ++window_frames_;
  const double elapsed = now - window_start_;
  if (elapsed >= 1.0) {
    fps_ = window_frames_ / elapsed;
    draws_per_second_ = window_draws_ / elapsed;
    window_start_ = now;
    window_frames_ = window_draws_ = 0;
  }
}

int run_viewer(const Sequence& sequence, const ViewerConfig& config) {
  Viewer viewer(sequence, config);
  return viewer.run();
}

}  // namespace funcvol::viewer

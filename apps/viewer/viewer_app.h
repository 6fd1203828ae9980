// viewer/viewer_app: the viewer's state and its frame loop, shared by viewer.cpp (loop, input,
// drawing), viewer_script.cpp (script commands, screenshots, status line), panels.cpp and
// tf_editor.cpp (ImGui). Internal to apps/viewer.
#pragma once
#include <optional>
#include <string>

#include "funcvol/render/gl/gl_renderer.h"
#include "histogram.h"
#include "orbit.h"
#include "playback.h"
#include "presenter.h"
#include "quality.h"
#include "refine.h"
#include "script.h"
#include "step_view.h"
#include "tf_model.h"
#include "viewer.h"
#include "window.h"

namespace funcvol::viewer {

class Viewer {
 public:
  Viewer(const Sequence& sequence, const ViewerConfig& config);
  int run();

 private:
  // viewer.cpp
  void frame();
  bool handle_input();  // true while the user drags
  void apply_changes();
  void draw(int width, int height, bool interacting, double now);
  void draw_volume(const DrawSize& size, int key);
  int cost_key() const;  // what makes drawings cost alike: frame type, method, hierarchy
  void count_frame(double now);
  // viewer_script.cpp
  void run_script(double now);
  void apply(const ScriptCommand& command, double now);
  void screenshot(const std::filesystem::path& file, bool overwrite);
  std::filesystem::path next_screenshot_name() const;
  std::string status_line() const;
  // panels.cpp, tf_editor.cpp
  void panels();
  // The title (file, step, time, frame kind) and the transfer function's colour bar (range and
  // field name) over the volume's width x height, as `render` annotates its pictures.
  void overlay(int width, int height);
  // Pixels left of the volume for the panels: kPanelStrip while they show (none for
  // --screenshot, which draws the volume alone).
  static constexpr int kPanelStrip = 356;
  int strip() const { return show_panels_ && config_.screenshot.empty() ? kPanelStrip : 0; }
  void time_panel();
  void render_panel();
  void tf_panel();
  void opacity_curve();
  void update_histogram();

  void set_step(std::size_t t);
  void set_method(RenderMethod method);

  const Sequence& sequence_;
  ViewerConfig config_;
  StepView step_;        // built before the window opens: bad data fails without one
  ScriptRunner script_;  // parsed before the window opens, likewise
  OrbitControl orbit_;
  Playback playback_;
  QualityControl quality_;
  TfModel tf_;
  StepFieldOptions field_options_;  // what the panels ask for; step_ follows in apply_changes
  RenderOptions render_options_;    // method, samples, termination (size from the window)

  Window window_;  // its context must outlive the renderer and presenter
  gl::GlRenderer renderer_;
  Presenter presenter_;

  BandedRefine refine_;
  bool showing_held_ = false;  // the presenter shows its copy while bands are drawn

  Scene scene_;
  std::uint64_t uploaded_ = 0;     // StepView generation on the GPU
  std::uint64_t tf_revision_ = 0;  // TfModel revision in scene_
  bool redraw_ = true;             // the picture is out of date
  int width_ = 0, height_ = 0;     // the framebuffer at the last drawing
  DrawSize drawn_;                 // what the renderer's texture holds
  RenderMethod drawn_method_ = RenderMethod::RayCast;
  double draw_seconds_ = 0;
  double frame_drawing_ = 0;  // seconds of volume drawing in this frame
  bool show_panels_ = true;
  bool open_all_panels_ = false;  // open every panel section in the next frame
  bool busy_ = true;              // polling (not waiting for events): fps means something
  int dragged_point_ = -1;        // the opacity point under the mouse button

  struct MouseDrag {
    bool active = false, pan = false;
    double x = 0, y = 0;  // where the mouse was at the last frame of the drag
  } drag_;
  // A scripted drag: `drag N DX DY` spreads (DX, DY) over N frames.
  int drag_frames_ = 0;
  double drag_dx_ = 0, drag_dy_ = 0;

  // fps over the last second
  double last_time_ = 0, window_start_ = 0;
  int window_frames_ = 0, window_draws_ = 0;
  double fps_ = 0, draws_per_second_ = 0;

  Histogram histogram_;
  std::vector<double> histogram_values_;
  std::size_t histogram_step_ = std::size_t(-1);
  double histogram_lo_ = 0, histogram_hi_ = 0;
  double histogram_time_ = -1e300;  // when its values were last evaluated

  std::filesystem::path window_shot_;  // `window-shot FILE`: written at the end of this frame
  std::string message_;  // the last screenshot written, or a problem with a panel's input
  char tf_path_[512] = "transfer_function.json";
  int quit_code_ = -1;  // ≥ 0: leave run() with this code
};

}  // namespace funcvol::viewer

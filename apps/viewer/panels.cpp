// The ImGui panels in their strip left of the volume: time (slider, play/pause, loop, speed, what
// the step is) and rendering (method, hierarchy, samples, cache, adaptive quality, screenshot);
// and the overlay on the volume (title, colour bar). Widgets change the viewer's wanted state;
// apply_changes() makes it so before the next drawing.
#include <imgui.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "funcvol/codec/function_list.h"
#include "funcvol/core/error.h"
#include "funcvol/render/annotation.h"
#include "viewer_app.h"

namespace funcvol::viewer {

void Viewer::panels() {
  // A fixed width inside the strip (kPanelStrip), and a height that follows the open sections.
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(340, 0), ImVec2(340, 1e6f));
  ImGui::SetNextWindowBgAlpha(0.78f);
  ImGui::Begin("funcvol", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  // `panels all` in a script opens every section (for a window-shot of the whole interface).
  const auto header = [&](const char* name, ImGuiTreeNodeFlags flags) {
    if (open_all_panels_) ImGui::SetNextItemOpen(true);
    return ImGui::CollapsingHeader(name, flags);
  };
  if (header("Time", ImGuiTreeNodeFlags_DefaultOpen)) time_panel();
  if (header("Rendering", 0)) render_panel();
  if (header("Transfer function", 0)) tf_panel();
  open_all_panels_ = false;
  if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
  ImGui::End();
}

void Viewer::overlay(int width, int height) {
  ImDrawList* draw = ImGui::GetBackgroundDrawList();  // over the volume, under the panels
  const ImU32 ink = IM_COL32(235, 235, 235, 255);
  const float x0 = float(strip()) + 12, x1 = float(strip() + width) - 12;
  const float line = ImGui::GetTextLineHeight();
  const Frame& f = step_.frame();
  const std::string title =
      fmt::format("{}: step {} (time {:g}), {}-frame {}", config_.file.filename().string(),
                  step_.step(), f.time, f.type == FrameType::I ? "I" : "P", frame_kind(f));
  draw->AddText(ImVec2(x0, 6), ink, title.c_str());
  // The colour bar: the transfer function's colours across its range, the ends' values under it
  // and the field's name between them.
  const TransferFunction& tf = tf_.function();
  const float y0 = float(height) - 2 * line - 18, y1 = y0 + 10;
  if (x1 - x0 < 40 || y0 < 2 * line + 12) return;  // no room in a tiny window
  constexpr int kSegments = 128;
  for (int k = 0; k < kSegments; ++k) {
    const Rgba c = tf.lookup(tf.lo() + (k + 0.5) / kSegments * (tf.hi() - tf.lo()));
    auto byte = [](float v) { return int(std::lround(255 * std::clamp(v, 0.f, 1.f))); };
    const float a = x0 + (x1 - x0) * float(k) / kSegments;
    const float b = x0 + (x1 - x0) * float(k + 1) / kSegments;
    draw->AddRectFilled(ImVec2(a, y0), ImVec2(b + 0.5f, y1),
                        IM_COL32(byte(c.r), byte(c.g), byte(c.b), 255));
  }
  const std::string lo = label_number(tf.lo()), hi = label_number(tf.hi());
  const std::string& field = step_.sequence().info.field;
  const std::string label =
      (field.empty() ? std::string("value") : field) + " (transfer function " + tf.name() + ")";
  draw->AddText(ImVec2(x0, y1 + 3), ink, lo.c_str());
  draw->AddText(ImVec2(x1 - ImGui::CalcTextSize(hi.c_str()).x, y1 + 3), ink, hi.c_str());
  const float w = ImGui::CalcTextSize(label.c_str()).x;
  const bool below =
      ImGui::CalcTextSize(lo.c_str()).x + w + ImGui::CalcTextSize(hi.c_str()).x + 24 > x1 - x0;
  draw->AddText(ImVec2((x0 + x1 - w) / 2, y1 + 3 + (below ? line + 2 : 0)), ink, label.c_str());
}

void Viewer::time_panel() {
  const int last = int(step_.steps()) - 1;
  int t = int(step_.step());
  ImGui::SetNextItemWidth(-60);
  if (ImGui::SliderInt("step", &t, 0, std::max(last, 0))) set_step(std::size_t(t));
  if (ImGui::Button(playback_.playing() ? "Pause" : "Play", ImVec2(60, 0))) {
    if (playback_.playing())
      playback_.pause();
    else if (const auto start = playback_.play(step_.step()))
      set_step(*start);
  }
  ImGui::SameLine();
  if (ImGui::ArrowButton("back", ImGuiDir_Left) && t > 0) set_step(std::size_t(t - 1));
  ImGui::SameLine();
  if (ImGui::ArrowButton("forward", ImGuiDir_Right) && t < last) set_step(std::size_t(t + 1));
  ImGui::SameLine();
  ImGui::Checkbox("loop", &playback_.loop);
  float speed = float(playback_.speed);
  ImGui::SetNextItemWidth(-60);
  if (ImGui::SliderFloat("steps/s", &speed, 0.5f, 60.0f, "%.1f", ImGuiSliderFlags_Logarithmic))
    playback_.speed = std::clamp(double(speed), 0.5, 60.0);

  const Frame& f = step_.frame();
  const StepField& s = step_.field();
  ImGui::Text("step %zu of %zu, time %g", step_.step(), step_.steps(), f.time);
  ImGui::Text("%s-frame, mode %d (%s)", s.type == FrameType::I ? "I" : "P", int(f.mode),
              frame_kind(f));
  ImGui::Text("functions evaluated %zu (this frame: %zu)", s.functions, f.functions.size());
  ImGui::Text("e_max %.4f  e_RMS %.4f%s", f.stats.e_max_curr, f.stats.e_rms_curr,
              f.stats.met_threshold ? "" : "  (above e_th)");
  if (s.type == FrameType::P && step_.options().use_cache)
    ImGui::TextWrapped("cache %s", s.cache.brief().c_str());
  ImGui::Text("field built in %.3f s", s.seconds);
  ImGui::Text("drawn %dx%d x %d in %.1f ms%s", drawn_.width, drawn_.height, drawn_.samples,
              1e3 * draw_seconds_, drawn_.full ? "" : " (reduced)");
  if (refine_.active()) ImGui::Text("refining: %.0f %%", 100 * refine_.progress());
  if (busy_ || playback_.playing())
    ImGui::Text("%.1f fps, %.1f drawings/s", fps_, draws_per_second_);
  else
    ImGui::TextDisabled("idle (redraws when something changes)");
  if (playback_.playing()) ImGui::Text("playing at %.1f steps/s", playback_.achieved_speed());
}

void Viewer::render_panel() {
  int method = int(render_options_.method);
  ImGui::RadioButton("ray casting", &method, int(RenderMethod::RayCast));
  ImGui::SameLine();
  ImGui::RadioButton("slicing", &method, int(RenderMethod::Slice));
  set_method(RenderMethod(method));

  // 0 global, 1 BSP, 2 octree
  int hierarchy = !field_options_.hierarchy                         ? 0
                  : *field_options_.hierarchy == HierarchyType::Bsp ? 1
                                                                    : 2;
  const int before = hierarchy;
  ImGui::RadioButton("global", &hierarchy, 0);
  ImGui::SameLine();
  ImGui::RadioButton("BSP", &hierarchy, 1);
  ImGui::SameLine();
  ImGui::RadioButton("octree", &hierarchy, 2);
  if (hierarchy != before) {
    if (hierarchy == 0)
      field_options_.hierarchy.reset();
    else
      field_options_.hierarchy = hierarchy == 1 ? HierarchyType::Bsp : HierarchyType::Octree;
  }

  ImGui::SetNextItemWidth(-110);
  if (ImGui::SliderInt(render_options_.method == RenderMethod::Slice ? "slices" : "samples",
                       &render_options_.samples, 8, 1024, "%d", ImGuiSliderFlags_Logarithmic)) {
    render_options_.samples = std::clamp(render_options_.samples, 1, 65536);
    redraw_ = true;
  }
  // Rebuilding the cache or the tree while a slider moves would stall every frame: these apply
  // when the slider is let go.
  ImGui::Checkbox("P-frame cache of f(t-1)", &field_options_.use_cache);
  int resolution = field_options_.cache.resolution;
  ImGui::SetNextItemWidth(-110);
  ImGui::SliderInt("cache grid", &resolution, 0, 256, resolution == 0 ? "input's" : "%d");
  if (ImGui::IsItemDeactivatedAfterEdit())
    field_options_.cache.resolution = resolution == 1 ? 2 : resolution;
  int per_cell = field_options_.max_per_cell, level = field_options_.max_level;
  ImGui::SetNextItemWidth(-110);
  ImGui::SliderInt("M_max per cell", &per_cell, 1, 256);
  if (ImGui::IsItemDeactivatedAfterEdit()) field_options_.max_per_cell = per_cell;
  ImGui::SetNextItemWidth(-110);
  ImGui::SliderInt("L_max levels", &level, 1, 8);
  if (ImGui::IsItemDeactivatedAfterEdit()) field_options_.max_level = level;

  ImGui::Checkbox("reduce while interacting", &quality_.options().adaptive);
  float target = float(quality_.options().target_fps);
  ImGui::SetNextItemWidth(-110);
  if (ImGui::SliderFloat("target fps", &target, 5, 60, "%.0f"))
    quality_.options().target_fps = target;
  if (ImGui::Button("Screenshot (S)")) {
    try {
      screenshot(next_screenshot_name(), false);
    } catch (const Error& e) {
      message_ = e.what();
    }
  }
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped(
      "drag: orbit, shift/right drag: pan, wheel: zoom; R: reset the view, "
      "S: screenshot, space: play, arrows: step, H: hide the panels");
  ImGui::TextWrapped("%s", window_.renderer().c_str());
  ImGui::PopStyleColor();
}

}  // namespace funcvol::viewer

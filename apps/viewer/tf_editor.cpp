// The transfer function panel: presets, the value range, the opacity curve over a histogram of
// the step's values, and ParaView JSON save/load. The curve is drawn with sqrt(α) upwards: the
// presets' useful opacities per reference step are small (0.02–0.35), and on a linear axis the
// points that matter would sit on the floor.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "funcvol/core/error.h"
#include "funcvol/io/paraview_preset.h"
#include "viewer_app.h"

namespace funcvol::viewer {

namespace {

constexpr int kBins = 64;
constexpr float kCurveHeight = 130, kStripHeight = 10, kGrab = 7;

ImU32 rgba(const Rgba& c, float alpha = 1) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, alpha));
}

}  // namespace

void Viewer::update_histogram() {
  // Evaluating the coarse lattice costs a few milliseconds: while playing, at most twice a second.
  const double now = window_.time();
  const bool stale_values = histogram_step_ != step_.step();
  if (stale_values && (!playback_.playing() || now - histogram_time_ > 0.5)) {
    histogram_values_ = coarse_values(sequence_, step_.step(), 32);
    histogram_step_ = step_.step();
    histogram_time_ = now;
    histogram_lo_ = histogram_hi_ = 0;  // rebin below
  }
  const TransferFunction& tf = tf_.function();
  if (histogram_lo_ != tf.lo() || histogram_hi_ != tf.hi()) {
    histogram_ = make_histogram(histogram_values_, tf.lo(), tf.hi(), kBins);
    histogram_lo_ = tf.lo();
    histogram_hi_ = tf.hi();
  }
}

void Viewer::tf_panel() {
  const TransferFunction& tf = tf_.function();
  const std::string current = tf.name();
  ImGui::SetNextItemWidth(-60);
  if (ImGui::BeginCombo("preset", current.c_str())) {
    for (std::string_view name : TransferFunction::preset_names()) {
      const std::string n(name);
      if (ImGui::Selectable(n.c_str(), n == current)) tf_.set_preset(n);
    }
    ImGui::EndCombo();
  }

  float range[2] = {float(tf.lo()), float(tf.hi())};
  const float speed = std::max(1e-6f, (range[1] - range[0]) / 300);
  ImGui::SetNextItemWidth(-60);
  if (ImGui::DragFloat2("range", range, speed, 0, 0, "%.4g") && range[1] > range[0]) {
    try {
      tf_.set_range(range[0], range[1]);
    } catch (const Error& e) {
      message_ = e.what();
    }
  }
  if (ImGui::Button("encoded range"))
    tf_.set_range(config_.scene.transfer_function.lo(), config_.scene.transfer_function.hi());
  ImGui::SameLine();
  update_histogram();
  if (ImGui::Button("fit this step") && !histogram_values_.empty()) {
    const auto [lo, hi] = std::minmax_element(histogram_values_.begin(), histogram_values_.end());
    if (*hi > *lo) tf_.set_range(*lo, *hi);
  }
  opacity_curve();

  ImGui::SetNextItemWidth(-110);
  ImGui::InputText("##file", tf_path_, sizeof tf_path_);
  ImGui::SameLine();
  if (ImGui::Button("Save")) {
    try {
      save_paraview_preset(tf_.function(), tf_path_, config_.overwrite);
      message_ = std::string("saved ") + tf_path_;
    } catch (const Error& e) {
      message_ = e.what();
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Load")) {
    try {
      tf_.load(tf_path_);
      message_ = std::string("loaded ") + tf_path_;
    } catch (const Error& e) {
      message_ = e.what();
    }
  }
}

void Viewer::opacity_curve() {
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 size(std::max(100.0f, ImGui::GetContentRegionAvail().x), kCurveHeight);
  ImGui::InvisibleButton("opacity", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 end(origin.x + size.x, origin.y + size.y);
  draw->AddRectFilled(origin, end, IM_COL32(20, 22, 26, 255));

  // The histogram, log-scaled: the background flow outnumbers the features by orders.
  const double top = std::log1p(double(histogram_.max_count()));
  const float bin_width = size.x / kBins;
  for (int b = 0; b < int(histogram_.counts.size()) && top > 0; ++b) {
    const float h = float(std::log1p(double(histogram_.counts[std::size_t(b)])) / top) * size.y;
    draw->AddRectFilled(ImVec2(origin.x + b * bin_width, end.y - h),
                        ImVec2(origin.x + (b + 1) * bin_width, end.y), IM_COL32(70, 74, 84, 255));
  }

  const auto screen = [&](const OpacityPoint& p) {
    return ImVec2(origin.x + float(p.x) * size.x, end.y - float(std::sqrt(p.alpha)) * size.y);
  };
  const auto curve = [&](ImVec2 m) {
    const double x = std::clamp((m.x - origin.x) / size.x, 0.0f, 1.0f);
    const double y = std::clamp((end.y - m.y) / size.y, 0.0f, 1.0f);
    return OpacityPoint{x, y * y};
  };
  const std::vector<OpacityPoint>& points = tf_.points();
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  int nearest = -1;
  float nearest_distance = kGrab;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ImVec2 s = screen(points[i]);
    const float d = std::hypot(s.x - mouse.x, s.y - mouse.y);
    if (d < nearest_distance) nearest = int(i), nearest_distance = d;
  }
  if (!hovered && dragged_point_ < 0) nearest = -1;
  // Left: grab the point under the mouse, or add one there; right: remove the point.
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    const OpacityPoint p = curve(mouse);
    dragged_point_ = nearest >= 0 ? nearest : int(tf_.add_point(p.x, p.alpha));
  }
  if (dragged_point_ >= 0 && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    const OpacityPoint p = curve(mouse);
    const OpacityPoint& q = points[std::size_t(dragged_point_)];
    if (p.x != q.x || p.alpha != q.alpha) tf_.move_point(std::size_t(dragged_point_), p.x, p.alpha);
  } else {
    dragged_point_ = -1;
  }
  if (hovered && nearest >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Right))
    tf_.remove_point(std::size_t(nearest));

  const std::vector<OpacityPoint>& now = tf_.points();
  for (std::size_t i = 0; i + 1 < now.size(); ++i)
    draw->AddLine(screen(now[i]), screen(now[i + 1]), IM_COL32(235, 235, 235, 255), 1.5f);
  const TransferFunction& tf = tf_.function();
  for (std::size_t i = 0; i < now.size(); ++i) {
    const Rgba c = tf.lookup(tf.lo() + now[i].x * (tf.hi() - tf.lo()));
    draw->AddCircleFilled(screen(now[i]), 4.5f, rgba(c));
    draw->AddCircle(screen(now[i]), 4.5f,
                    int(i) == nearest || int(i) == dragged_point_ ? IM_COL32(255, 255, 255, 255)
                                                                  : IM_COL32(0, 0, 0, 255));
  }
  const int shown = dragged_point_ >= 0 ? dragged_point_ : nearest;
  if (shown >= 0 && std::size_t(shown) < now.size()) {
    const OpacityPoint& p = now[std::size_t(shown)];
    ImGui::SetTooltip("value %.4g, opacity %.3f", tf.lo() + p.x * (tf.hi() - tf.lo()), p.alpha);
  }

  // The colours under the curve, as a strip.
  const ImVec2 strip = ImGui::GetCursorScreenPos();
  const auto table = tf.table();
  const float entry = size.x / float(table.size());
  for (std::size_t i = 0; i < table.size(); ++i)
    draw->AddRectFilled(ImVec2(strip.x + i * entry, strip.y),
                        ImVec2(strip.x + (i + 1) * entry + 1, strip.y + kStripHeight),
                        rgba(table[i]));
  ImGui::Dummy(ImVec2(size.x, kStripHeight));
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("click: add or drag a point; right click: remove it");
  ImGui::PopStyleColor();
}

}  // namespace funcvol::viewer

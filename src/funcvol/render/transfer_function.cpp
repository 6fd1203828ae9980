#include "funcvol/render/transfer_function.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "funcvol/core/error.h"
#include "funcvol/render/colormap.h"

namespace funcvol {

namespace {

constexpr std::string_view kPresets[] = {"tornado", "grayscale", "cool-warm", "viridis", "magma"};

// Moreland's "diverging color maps for scientific visualization" cool-warm (ParaView's default),
// sampled at s = 0, 1/8, …, 1 so that RGB interpolation stays close to his Msh path.
constexpr double kCoolWarm[9][3] = {{59, 76, 192},   {98, 130, 234},  {141, 176, 254},
                                    {184, 208, 249}, {221, 221, 221}, {245, 196, 173},
                                    {244, 154, 123}, {222, 96, 77},   {180, 4, 38}};

// One colour of a map at t ∈ [0, 1] (its 8-bit entry), for control points.
Rgb map_colour(Colormap map, double t) {
  const auto c = colour(map, t);
  return {c[0] / 255.f, c[1] / 255.f, c[2] / 255.f};
}

// matplotlib's 256 entries, each at the centre of its bin (the ends held to 0 and 1): linear
// interpolation between them stays within 1/255 of matplotlib's own lookup.
std::vector<ColourPoint> from_colormap(Colormap map) {
  std::vector<ColourPoint> points;
  for (int i = 0; i < 256; ++i) {
    const auto c = table_entry(map, i);
    if (i == 0) points.push_back({0.0, {c[0], c[1], c[2]}});
    points.push_back({(i + 0.5) / 256, {c[0], c[1], c[2]}});
    if (i == 255) points.push_back({1.0, {c[0], c[1], c[2]}});
  }
  return points;
}

double interpolate_alpha(std::span<const OpacityPoint> p, double x) {
  if (x <= p.front().x) return p.front().alpha;
  if (x >= p.back().x) return p.back().alpha;
  std::size_t i = 1;
  while (p[i].x < x) ++i;
  const double w = p[i].x > p[i - 1].x ? (x - p[i - 1].x) / (p[i].x - p[i - 1].x) : 1.0;
  return (1 - w) * p[i - 1].alpha + w * p[i].alpha;
}

Rgb interpolate_colour(std::span<const ColourPoint> p, double x) {
  if (x <= p.front().x) return p.front().colour;
  if (x >= p.back().x) return p.back().colour;
  std::size_t i = 1;
  while (p[i].x < x) ++i;
  const double w = p[i].x > p[i - 1].x ? (x - p[i - 1].x) / (p[i].x - p[i - 1].x) : 1.0;
  const Rgb a = p[i - 1].colour, b = p[i].colour;
  return {float((1 - w) * a.r + w * b.r), float((1 - w) * a.g + w * b.g),
          float((1 - w) * a.b + w * b.b)};
}

void check_range(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo))
    throw Error(fmt::format(
        "transfer function: value range [{:g}, {:g}] must be finite with lo < hi", lo, hi));
}

}  // namespace

std::vector<OpacityPoint> TransferFunction::default_opacity() {
  return {{0.0, 0.0}, {0.2, 0.0}, {0.6, 0.02}, {1.0, 0.2}};
}

TransferFunction::TransferFunction() : TransferFunction(preset("grayscale", 0, 1)) {}

TransferFunction::TransferFunction(std::string name, std::span<const ColourPoint> colour,
                                   std::span<const OpacityPoint> opacity, double lo, double hi,
                                   int table_size)
    : name_(std::move(name)),
      colour_(colour.begin(), colour.end()),
      opacity_(opacity.begin(), opacity.end()),
      size_(table_size) {
  if (colour_.empty() || opacity_.empty())
    throw Error("transfer function " + name_ + ": needs at least one colour and opacity point");
  if (table_size < 2 || table_size > 65536)
    throw Error("transfer function " + name_ + ": table size " + std::to_string(table_size) +
                " out of range (2..65536)");
  auto bad_x = [](double x, double prev) {
    return !std::isfinite(x) || x < 0 || x > 1 || x < prev;
  };
  double prev = 0;
  for (const ColourPoint& p : colour_) {
    if (bad_x(p.x, prev))
      throw Error("transfer function " + name_ + ": colour positions must ascend within [0, 1]");
    for (float c : {p.colour.r, p.colour.g, p.colour.b})
      if (!(c >= 0 && c <= 1))
        throw Error("transfer function " + name_ + ": colour component outside [0, 1]");
    prev = p.x;
  }
  prev = 0;
  for (const OpacityPoint& p : opacity_) {
    if (bad_x(p.x, prev))
      throw Error("transfer function " + name_ + ": opacity positions must ascend within [0, 1]");
    if (!(p.alpha >= 0 && p.alpha <= 1))
      throw Error("transfer function " + name_ + ": opacity outside [0, 1]");
    prev = p.x;
  }
  check_range(lo, hi);
  lo_ = lo;
  hi_ = hi;
  build();
}

void TransferFunction::build() {
  table_.resize(std::size_t(size_));
  opaque_before_.assign(std::size_t(size_) + 1, 0);
  for (int i = 0; i < size_; ++i) {
    const double x = double(i) / (size_ - 1);
    const Rgb c = interpolate_colour(colour_, x);
    table_[std::size_t(i)] = {c.r, c.g, c.b, float(interpolate_alpha(opacity_, x))};
    opaque_before_[std::size_t(i) + 1] =
        opaque_before_[std::size_t(i)] + (table_[std::size_t(i)].a > 0);
  }
}

void TransferFunction::set_range(double lo, double hi) {
  check_range(lo, hi);
  lo_ = lo;
  hi_ = hi;
}

double TransferFunction::table_position(double value) const {
  const double t = (value - lo_) / (hi_ - lo_) * (size_ - 1);
  return std::isfinite(t) ? std::clamp(t, 0.0, double(size_ - 1)) : 0.0;
}

Rgba TransferFunction::lookup(double value) const {
  const double t = table_position(value);
  const int i = std::min(size_ - 2, int(t));
  const float w = float(t - i);
  const Rgba a = table_[std::size_t(i)], b = table_[std::size_t(i) + 1];
  return {a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b),
          a.a + w * (b.a - a.a)};
}

bool TransferFunction::transparent(double v0, double v1) const {
  if (v1 < v0) std::swap(v0, v1);
  const int i0 = int(std::floor(table_position(v0)));
  const int i1 = std::min(size_ - 1, int(std::ceil(table_position(v1))));
  return opaque_before_[std::size_t(i1) + 1] == opaque_before_[std::size_t(i0)];
}

std::span<const std::string_view> TransferFunction::preset_names() { return kPresets; }

TransferFunction TransferFunction::from_distribution(std::span<const double> values, double lo,
                                                     double hi) {
  if (!(lo < hi)) throw Error(fmt::format("transfer function range [{}, {}] is empty", lo, hi));
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  std::array<double, 3> at{0.5, 0.9, 0.99};  // of the range; the quantiles replace them
  if (!v.empty()) {
    const double q[3] = {0.5, 0.9, 0.99};
    for (int i = 0; i < 3; ++i) {
      const auto k = std::ptrdiff_t(std::floor(q[i] * double(v.size() - 1)));
      std::nth_element(v.begin(), v.begin() + k, v.end());
      at[std::size_t(i)] = std::clamp((v[std::size_t(k)] - lo) / (hi - lo), 0.0, 1.0);
    }
  }
  // Strictly increasing and below 1, so the rise has room on a field with a constant top too.
  constexpr double kGap = 0.01;
  for (int i = 0; i < 3; ++i)
    at[std::size_t(i)] = std::clamp(
        at[std::size_t(i)], i == 0 ? 0.0 : at[std::size_t(i) - 1] + kGap, 1.0 - kGap * (3 - i));
  const double alpha[3] = {0.0, 0.04, 0.15}, shade[3] = {0.3, 0.55, 0.8};
  std::vector<ColourPoint> colour;
  std::vector<OpacityPoint> opacity;
  auto magma = [](double t) { return map_colour(Colormap::Magma, t); };
  if (at[0] > 0) {
    colour.push_back({0.0, magma(0.25)});
    opacity.push_back({0.0, 0.0});
  }
  for (int i = 0; i < 3; ++i) {
    colour.push_back({at[std::size_t(i)], magma(shade[i])});
    opacity.push_back({at[std::size_t(i)], alpha[i]});
  }
  colour.push_back({1.0, magma(0.98)});
  opacity.push_back({1.0, 0.35});
  return TransferFunction("auto", colour, opacity, lo, hi);
}

TransferFunction TransferFunction::preset(std::string_view name, double lo, double hi) {
  std::vector<ColourPoint> colour;
  std::vector<OpacityPoint> opacity = default_opacity();
  if (name == "grayscale") {
    colour = {{0, {0, 0, 0}}, {1, {1, 1, 1}}};
  } else if (name == "cool-warm") {
    for (int i = 0; i < 9; ++i)
      colour.push_back({i / 8.0,
                        {float(kCoolWarm[i][0] / 255), float(kCoolWarm[i][1] / 255),
                         float(kCoolWarm[i][2] / 255)}});
  } else if (name == "viridis") {
    colour = from_colormap(Colormap::Viridis);
  } else if (name == "magma") {
    colour = from_colormap(Colormap::Magma);
  } else if (name == "tornado") {
    // The funnel is where the wind is fast: leave the slow flow around it clear (below 45 % of
    // the range; about a quarter of the volume is faster), wrap the funnel in a thin purple
    // haze and let its core glow through magma's red and orange to the pale yellow of the
    // fastest wind at the rim; the steep rise at the top keeps the twist readable, not a fog.
    constexpr double kAt[7] = {0.45, 0.55, 0.65, 0.75, 0.85, 0.93, 1.0};
    for (int k = 0; k < 7; ++k) {
      colour.push_back({kAt[k], map_colour(Colormap::Magma, (k + 2) / 8.0)});  // purple on
    }
    opacity = {{0.0, 0.0}, {0.45, 0.0}, {0.6, 0.02}, {0.8, 0.08}, {1.0, 0.35}};
  } else {
    std::string known;
    for (std::string_view n : kPresets) known += (known.empty() ? "" : ", ") + std::string(n);
    throw Error("unknown transfer function preset '" + std::string(name) + "' (presets: " + known +
                "; or a ParaView colormap .json file)");
  }
  return TransferFunction(std::string(name), colour, opacity, lo, hi);
}

}  // namespace funcvol

#include "funcvol/io/paraview_preset.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "funcvol/core/error.h"
#include "funcvol/io/atomic_file.h"

namespace funcvol {

namespace {

using nlohmann::json;

std::vector<double> numbers(const json& preset, const char* key, std::size_t group,
                            const std::string& where) {
  const json& a = preset.at(key);
  if (!a.is_array()) throw Error(where + ": \"" + key + "\" must be an array of numbers");
  std::vector<double> v;
  for (const json& x : a) {
    if (!x.is_number()) throw Error(where + ": \"" + key + "\" must be an array of numbers");
    v.push_back(x.get<double>());
    if (!std::isfinite(v.back()))
      throw Error(where + ": \"" + key + "\" holds a non-finite number");
  }
  if (v.empty() || v.size() % group != 0)
    throw Error(where + ": \"" + key + "\" holds " + std::to_string(v.size()) +
                " numbers, expected a non-empty list of " + std::to_string(group) + "-tuples");
  for (std::size_t i = group; i < v.size(); i += group)
    if (v[i] < v[i - group])
      throw Error(fmt::format("{}: \"{}\" positions must not decrease ({:g} then {:g})", where, key,
                              v[i - group], v[i]));
  return v;
}

}  // namespace

TransferFunction load_paraview_preset(const std::filesystem::path& file, double lo, double hi,
                                      std::string_view name) {
  const std::string where = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(where + ": cannot open the transfer function file");
  json doc = json::parse(in, nullptr, false);
  if (doc.is_discarded()) throw Error(where + ": not valid JSON");
  if (doc.is_object()) doc = json::array({doc});  // one preset saved on its own
  if (!doc.is_array() || doc.empty())
    throw Error(where + ": expected a JSON array of ParaView colormap presets");
  const json* chosen = nullptr;
  std::string names;
  for (const json& p : doc) {
    if (!p.is_object()) throw Error(where + ": expected a JSON array of ParaView colormap presets");
    const std::string n =
        p.contains("Name") && p["Name"].is_string() ? p["Name"].get<std::string>() : std::string();
    names += (names.empty() ? "" : ", ") + (n.empty() ? std::string("(unnamed)") : n);
    if (!chosen && (name.empty() || n == name)) chosen = &p;
  }
  if (!chosen)
    throw Error(where + ": no preset named '" + std::string(name) + "' (has: " + names + ")");
  const json& preset = *chosen;
  const std::string label = preset.contains("Name") && preset["Name"].is_string()
                                ? preset["Name"].get<std::string>()
                                : file.stem().string();
  if (!preset.contains("RGBPoints"))
    throw Error(where + ": preset '" + label + "' has no \"RGBPoints\"");
  const std::vector<double> rgb = numbers(preset, "RGBPoints", 4, where);
  // ParaView applies a preset by stretching its own range onto the data's: do the same.
  const double x0 = rgb.front(), x1 = rgb[rgb.size() - 4];
  auto normalise = [&](double x) {
    return x1 > x0 ? std::clamp((x - x0) / (x1 - x0), 0.0, 1.0) : 0.0;
  };
  std::vector<ColourPoint> colour;
  for (std::size_t i = 0; i < rgb.size(); i += 4) {
    for (std::size_t c = 1; c <= 3; ++c)
      if (rgb[i + c] < 0 || rgb[i + c] > 1)
        throw Error(fmt::format("{}: \"RGBPoints\" colour component {:g} outside [0, 1]", where,
                                rgb[i + c]));
    colour.push_back(
        {normalise(rgb[i]), {float(rgb[i + 1]), float(rgb[i + 2]), float(rgb[i + 3])}});
  }
  std::vector<OpacityPoint> opacity = TransferFunction::default_opacity();
  if (preset.contains("Points")) {
    const std::vector<double> points = numbers(preset, "Points", 4, where);
    opacity.clear();
    for (std::size_t i = 0; i < points.size(); i += 4) {
      if (points[i + 1] < 0 || points[i + 1] > 1)
        throw Error(
            fmt::format("{}: \"Points\" opacity {:g} outside [0, 1]", where, points[i + 1]));
      opacity.push_back({normalise(points[i]), points[i + 1]});
    }
  }
  return TransferFunction(label, colour, opacity, lo, hi);
}

void save_paraview_preset(const TransferFunction& tf, const std::filesystem::path& file,
                          bool overwrite) {
  const auto data = [&](double x) { return tf.lo() + x * (tf.hi() - tf.lo()); };
  // load_paraview_preset maps the RGBPoints' first and last positions onto [lo, hi]: pin them
  // there, or a preset whose colours start inside the range (tornado: at 45 %) would come back
  // stretched.
  std::vector<ColourPoint> colour(tf.colour_points().begin(), tf.colour_points().end());
  if (colour.front().x > 0) colour.insert(colour.begin(), {0.0, colour.front().colour});
  if (colour.back().x < 1) colour.push_back({1.0, colour.back().colour});
  json rgb = json::array(), points = json::array();
  for (const ColourPoint& p : colour)
    for (double v : {data(p.x), double(p.colour.r), double(p.colour.g), double(p.colour.b)})
      rgb.push_back(v);
  // ParaView's midpoint 0.5 and sharpness 0 are its linear ramp, which is what we interpolate.
  for (const OpacityPoint& p : tf.opacity_points())
    for (double v : {data(p.x), p.alpha, 0.5, 0.0}) points.push_back(v);
  const json doc = json::array(
      {{{"Name", tf.name()}, {"ColorSpace", "RGB"}, {"RGBPoints", rgb}, {"Points", points}}});
  const std::string text = doc.dump(1) + "\n";
  AtomicFile out(file, overwrite);
  out.write({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  out.commit();
}

TransferFunction transfer_function_from_argument(const std::string& argument, double lo,
                                                 double hi) {
  const std::filesystem::path p(argument);
  if (p.extension() == ".json") return load_paraview_preset(p, lo, hi);
  return TransferFunction::preset(argument, lo, hi);
}

}  // namespace funcvol

// render/transfer_function: a 1D RGBA table over a value range, the map from a sample's value to
// its colour and opacity in volume rendering (paper §4, Figs. 15–17). Built from control points
// (the presets here, or ParaView's colormap presets via io/paraview_preset); the table is what the
// CPU renderer reads and what a GL renderer would upload as a 1D texture. Opacity is per *reference
// step* — a segment of 1/kReferenceSamples of the rendered box's diagonal — so a renderer corrects
// it for its own step length (1 − (1 − α)^(Δ/Δ_ref)) and a picture does not change with the sample
// count. No rendering and no I/O here.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace funcvol {

struct Rgb {
  float r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};
struct Rgba {
  float r = 0, g = 0, b = 0, a = 0;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

// Opacity is defined per segment of diagonal / kReferenceSamples (the paper renders 256 samples).
inline constexpr int kReferenceSamples = 256;

// A control point at normalised position x ∈ [0, 1] of the value range.
struct ColourPoint {
  double x = 0;
  Rgb colour;
};
struct OpacityPoint {
  double x = 0;
  double alpha = 0;
};

class TransferFunction {
 public:
  static constexpr int kDefaultTableSize = 256;

  // Grayscale with the default opacity ramp over [0, 1].
  TransferFunction();
  // Piecewise-linear colour and opacity through the points (x ascending in [0, 1]; the first and
  // last value extend to the ends), sampled into `table_size` entries over [lo, hi]. Throws Error.
  TransferFunction(std::string name, std::span<const ColourPoint> colour,
                   std::span<const OpacityPoint> opacity, double lo, double hi,
                   int table_size = kDefaultTableSize);

  // "grayscale", "cool-warm", "viridis", "magma", "tornado" (the default: magma-like colours
  // on a ramp that hides the slow background flow). Throws Error naming the known presets.
  static TransferFunction preset(std::string_view name, double lo, double hi);
  static std::span<const std::string_view> preset_names();
  // "auto", the renderers' default: opacity and colour placed by the distribution of `values`
  // (a sample of the step, e.g. a coarse lattice): transparent up to the median — the half of
  // the volume most alike, the background of any field —, then rising through the 90th and
  // 99th percentiles to the top, with magma's colours spread over that rise, so the structure
  // shows whatever the field's offset, range or skew (a room at 300–313 K with a small plume as
  // well as the tornado). No values: the presets' ramp. Throws Error when !(lo < hi).
  static TransferFunction from_distribution(std::span<const double> values, double lo, double hi);
  // The opacity ramp of the presets: transparent below 20 % of the range, then rising.
  static std::vector<OpacityPoint> default_opacity();

  const std::string& name() const { return name_; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  std::span<const Rgba> table() const { return table_; }
  // The control points it was built from (what an editor shows and changes).
  std::span<const ColourPoint> colour_points() const { return colour_; }
  std::span<const OpacityPoint> opacity_points() const { return opacity_; }
  int table_size() const { return size_; }
  // Same control points over a new value range.
  void set_range(double lo, double hi);

  // Linear interpolation between table entries; values outside [lo, hi] take the end entries.
  Rgba lookup(double value) const;
  // True when every value in [v0, v1] has opacity exactly 0 (lookup() interpolates only between
  // entries the range touches, so this is exact, not a guess): a renderer may skip such samples
  // without changing a single pixel.
  bool transparent(double v0, double v1) const;
  // Position of a value in table units: 0 at lo, size − 1 at hi, clamped.
  double table_position(double value) const;

 private:
  void build();

  std::string name_;
  std::vector<ColourPoint> colour_;
  std::vector<OpacityPoint> opacity_;
  double lo_ = 0, hi_ = 1;
  int size_ = kDefaultTableSize;
  std::vector<Rgba> table_;
  std::vector<std::uint32_t> opaque_before_;  // entries with α > 0 among [0, i), i ≤ size
};

}  // namespace funcvol

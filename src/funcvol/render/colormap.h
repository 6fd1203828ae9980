// render/colormap: scalar → RGB colour maps for pictures — matplotlib's viridis and magma, from
// its own tables (colormap_tables.h), and grayscale — and a helper that lays several equally
// sized scalar images side by side into one RGB image. No I/O.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace funcvol {

enum class Colormap { Viridis, Grayscale, Magma };

// t in [0,1] (clamped; NaN → 0) → 8-bit RGB: matplotlib's colour at t, rounded.
std::array<std::uint8_t, 3> colour(Colormap map, double t);
// Entry i (0..255) of matplotlib's table of `map`, RGB in [0, 1]: the colour of the bin
// [i/256, (i + 1)/256). Grayscale: i/255.
std::array<float, 3> table_entry(Colormap map, int i);

struct ScalarImage {
  int width = 0, height = 0;
  std::vector<double> values;  // row-major, row 0 at the top
  double lo = 0, hi = 1;       // value range mapped to the colour map
  Colormap map = Colormap::Viridis;
};

// Panels left to right with a `gap`-pixel dark border; returns width·height·3 bytes.
std::vector<std::uint8_t> compose_panels(std::span<const ScalarImage> panels, int gap, int* width,
                                         int* height);

}  // namespace funcvol

// render/colormap: scalar → RGB colour maps for pictures (viridis, grayscale), and a helper that
// lays several equally sized scalar images side by side into one RGB image. No I/O.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace funcvol {

enum class Colormap { Viridis, Grayscale, Magma };

// t in [0,1] (clamped) → 8-bit RGB.
std::array<std::uint8_t, 3> colour(Colormap map, double t);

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

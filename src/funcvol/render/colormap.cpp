#include "funcvol/render/colormap.h"

#include <algorithm>
#include <cmath>

#include "funcvol/render/colormap_tables.h"

namespace funcvol {

std::array<std::uint8_t, 3> colour(Colormap map, double t) {
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  if (map == Colormap::Grayscale) {
    auto g = std::uint8_t(std::lround(255 * t));
    return {g, g, g};
  }
  // matplotlib's lookup: bin floor(256·t), t = 1 in the last (Colormap.__call__).
  const auto& table = map == Colormap::Viridis ? kViridisTable : kMagmaTable;
  const int i = std::min(255, int(t * 256));
  std::array<std::uint8_t, 3> rgb;
  for (int c = 0; c < 3; ++c) rgb[c] = std::uint8_t(std::lround(255 * double(table[i][c])));
  return rgb;
}

std::array<float, 3> table_entry(Colormap map, int i) {
  i = std::clamp(i, 0, 255);
  if (map == Colormap::Grayscale) return {i / 255.f, i / 255.f, i / 255.f};
  const auto& table = map == Colormap::Viridis ? kViridisTable : kMagmaTable;
  return {table[i][0], table[i][1], table[i][2]};
}

std::vector<std::uint8_t> compose_panels(std::span<const ScalarImage> panels, int gap, int* width,
                                         int* height) {
  int w = gap, h = 0;
  for (const ScalarImage& p : panels) {
    w += p.width + gap;
    h = std::max(h, p.height);
  }
  h += 2 * gap;
  std::vector<std::uint8_t> rgb(std::size_t(w) * h * 3, 24);
  int x0 = gap;
  for (const ScalarImage& p : panels) {
    const double span = p.hi > p.lo ? p.hi - p.lo : 1.0;
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x) {
        const auto c = colour(p.map, (p.values[std::size_t(y) * p.width + x] - p.lo) / span);
        std::uint8_t* out = &rgb[(std::size_t(y + gap) * w + x0 + x) * 3];
        out[0] = c[0];
        out[1] = c[1];
        out[2] = c[2];
      }
    x0 += p.width + gap;
  }
  *width = w;
  *height = h;
  return rgb;
}

}  // namespace funcvol

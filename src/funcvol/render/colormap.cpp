#include "funcvol/render/colormap.h"

#include <algorithm>
#include <cmath>

namespace funcvol {

namespace {
// Samples of matplotlib's viridis and magma at t = 0, 1/8, …, 1 (interpolated linearly between).
constexpr double kViridis[9][3] = {
    {0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530},
    {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
    {0.135, 0.659, 0.518}, {0.478, 0.821, 0.318}, {0.993, 0.906, 0.144}};
constexpr double kMagma[9][3] = {
    {0.001, 0.000, 0.014}, {0.113, 0.065, 0.277}, {0.317, 0.072, 0.485},
    {0.513, 0.148, 0.508}, {0.716, 0.215, 0.475}, {0.904, 0.310, 0.388},
    {0.986, 0.536, 0.382}, {0.996, 0.772, 0.531}, {0.987, 0.991, 0.750}};
}  // namespace

std::array<std::uint8_t, 3> colour(Colormap map, double t) {
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  if (map == Colormap::Grayscale) {
    auto g = std::uint8_t(std::lround(255 * t));
    return {g, g, g};
  }
  const auto& table = map == Colormap::Viridis ? kViridis : kMagma;
  const double x = t * 8;
  const int i = std::min(7, int(x));
  const double f = x - i;
  std::array<std::uint8_t, 3> rgb;
  for (int c = 0; c < 3; ++c)
    rgb[c] = std::uint8_t(std::lround(255 * ((1 - f) * table[i][c] + f * table[i + 1][c])));
  return rgb;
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

#include "funcvol/render/image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "funcvol/core/error.h"

namespace funcvol {

namespace {
void require_same_size(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw Error("images differ in size: " + std::to_string(a.width) + "x" +
                std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                std::to_string(b.height));
}
}  // namespace

Image::Image(int w, int h, Rgb fill) : width(w), height(h) {
  if (w <= 0 || h <= 0)
    throw Error("image size " + std::to_string(w) + "x" + std::to_string(h) + " is empty");
  pixels.assign(std::size_t(w) * std::size_t(h), fill);
}

std::vector<std::uint8_t> Image::to_rgb8() const {
  std::vector<std::uint8_t> out(pixels.size() * 3);
  auto byte = [](float c) {
    return std::uint8_t(std::lround(255.0f * std::clamp(std::isfinite(c) ? c : 0.0f, 0.0f, 1.0f)));
  };
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    out[3 * i] = byte(pixels[i].r);
    out[3 * i + 1] = byte(pixels[i].g);
    out[3 * i + 2] = byte(pixels[i].b);
  }
  return out;
}

double psnr(const Image& a, const Image& b) {
  require_same_size(a, b);
  double sum = 0;
  auto c = [](float v) { return double(std::clamp(v, 0.0f, 1.0f)); };
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const Rgb p = a.pixels[i], q = b.pixels[i];
    const double dr = c(p.r) - c(q.r), dg = c(p.g) - c(q.g), db = c(p.b) - c(q.b);
    sum += dr * dr + dg * dg + db * db;
  }
  const double mse = sum / (3.0 * double(a.pixels.size()));
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return -10.0 * std::log10(mse);
}

double max_difference(const Image& a, const Image& b) {
  require_same_size(a, b);
  double m = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const Rgb p = a.pixels[i], q = b.pixels[i];
    m = std::max(
        {m, std::abs(double(p.r) - q.r), std::abs(double(p.g) - q.g), std::abs(double(p.b) - q.b)});
  }
  return m;
}

}  // namespace funcvol

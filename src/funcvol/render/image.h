// render/image: what a renderer produces — linear RGB in floats, row 0 at the top — and the
// conversions and comparisons around it (8-bit RGB for PNG, PSNR for "renderer A equals renderer
// B within N dB"). A plain value; writing the PNG is io/png_writer's job.
#pragma once
#include <cstdint>
#include <vector>

#include "funcvol/render/transfer_function.h"

namespace funcvol {

struct Image {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;  // width·height, row-major

  Image() = default;
  Image(int w, int h, Rgb fill = {});
  Rgb& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  const Rgb& at(int x, int y) const {
    return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
  }
  // width·height·3 bytes, each channel clamped to [0, 1] and rounded (what write_png takes).
  std::vector<std::uint8_t> to_rgb8() const;
};

// Peak signal-to-noise ratio in dB of b against a over all channels, peak 1 (channels are clamped
// to [0, 1] first, as in the PNG); +infinity when they are equal. Throws Error on a size mismatch.
double psnr(const Image& a, const Image& b);
// Largest |a − b| over all channels (unclamped).
double max_difference(const Image& a, const Image& b);

}  // namespace funcvol

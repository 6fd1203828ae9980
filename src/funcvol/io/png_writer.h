// io/png_writer: 8-bit RGB images (renders, slices) as PNG via libpng, written atomically.
// Knows nothing of rendering.
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>

namespace funcvol {

// rgb: width·height·3 bytes, rows top to bottom, R G B per pixel. Throws Error on a size mismatch,
// on a libpng failure, or when path exists and !overwrite.
void write_png(const std::filesystem::path& path, int width, int height,
               std::span<const std::uint8_t> rgb, bool overwrite = true);

}  // namespace funcvol

#include "funcvol/io/png_writer.h"

#include <png.h>

#include <string>

#include "funcvol/core/error.h"
#include "funcvol/io/atomic_path.h"

namespace funcvol {

void write_png(const std::filesystem::path& path, int width, int height,
               std::span<const std::uint8_t> rgb, bool overwrite) {
  const std::string where = path.string();
  if (width <= 0 || height <= 0)
    throw Error(where + ": image size " + std::to_string(width) + "x" + std::to_string(height) +
                " is empty");
  const std::size_t expected = std::size_t(width) * std::size_t(height) * 3;
  if (rgb.size() != expected)
    throw Error(where + ": " + std::to_string(rgb.size()) + " bytes of RGB, expected " +
                std::to_string(expected) + " for " + std::to_string(width) + "x" +
                std::to_string(height));
  AtomicPath output(path, overwrite);
  // libpng's simplified API reports errors through the struct instead of longjmp.
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  const int ok = png_image_write_to_file(&image, output.temp_path().c_str(), 0, rgb.data(),
                                         width * 3, nullptr);
  const std::string message = image.message;
  png_image_free(&image);
  if (!ok) throw Error(where + ": PNG write failed: " + message);
  output.commit();
}

}  // namespace funcvol

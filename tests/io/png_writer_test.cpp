// write_png, read back with libpng's own reader.
#include "funcvol/io/png_writer.h"

#include <gtest/gtest.h>
#include <png.h>

#include "io_test_support.h"

namespace funcvol::test {
namespace {

std::vector<std::uint8_t> read_png_rgb(const fs::path& file, int& width, int& height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, file.c_str())) {
    ADD_FAILURE() << image.message;
    return {};
  }
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr))
    ADD_FAILURE() << image.message;
  width = int(image.width);
  height = int(image.height);
  png_image_free(&image);
  return rgb;
}

TEST(PngWriter, WrittenImageReadsBackIdentically) {
  TempDir dir;
  const int width = 7, height = 5;
  std::vector<std::uint8_t> rgb;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      rgb.insert(rgb.end(), {std::uint8_t(x * 30), std::uint8_t(y * 50), std::uint8_t(x ^ y)});
  write_png(dir / "a.png", width, height, rgb);
  int w = 0, h = 0;
  EXPECT_EQ(read_png_rgb(dir / "a.png", w, h), rgb);
  EXPECT_EQ(w, width);
  EXPECT_EQ(h, height);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(PngWriter, WrongSizesAndUnwritablePathsAreErrors) {
  TempDir dir;
  EXPECT_EQ(error_of([&] { write_png(dir / "a.png", 2, 2, std::vector<std::uint8_t>(11)); }),
            dir.str("a.png") + ": 11 bytes of RGB, expected 12 for 2x2");
  EXPECT_NE(error_of([&] { write_png(dir / "a.png", 0, 2, {}); }).find("is empty"),
            std::string::npos);
  write_text(dir / "file", "x");
  EXPECT_NE(error_of([&] {
              write_png(dir / "file" / "a.png", 1, 1, std::vector<std::uint8_t>(3));
            }).find(dir.str("file")),
            std::string::npos);
  write_png(dir / "b.png", 1, 1, std::vector<std::uint8_t>(3));
  EXPECT_NE(error_of([&] {
              write_png(dir / "b.png", 1, 1, std::vector<std::uint8_t>(3), false);
            }).find("exists; use --force to overwrite"),
            std::string::npos);
}

}  // namespace
}  // namespace funcvol::test

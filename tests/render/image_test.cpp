// Image: 8-bit conversion and PSNR against hand-computed values.
#include "funcvol/render/image.h"

#include <gtest/gtest.h>

#include <cmath>

#include "funcvol/core/error.h"

namespace funcvol {
namespace {

TEST(Image, ToRgb8ClampsAndRoundsEachChannel) {
  Image img(2, 1);
  img.at(0, 0) = {-0.5f, 0.5f, 2.0f};
  img.at(1, 0) = {1.0f / 255 * 7.4f, 1.0f / 255 * 7.6f, 1.0f};
  const auto rgb = img.to_rgb8();
  ASSERT_EQ(rgb.size(), 6u);
  EXPECT_EQ(rgb[0], 0);
  EXPECT_EQ(rgb[1], 128);  // 127.5 rounds away from zero
  EXPECT_EQ(rgb[2], 255);
  EXPECT_EQ(rgb[3], 7);
  EXPECT_EQ(rgb[4], 8);
  EXPECT_EQ(rgb[5], 255);
}

TEST(Image, PsnrOfAUniformOffsetIsMinusTwentyLogOfIt) {
  Image a(4, 3, {0.2f, 0.4f, 0.6f}), b = a;
  EXPECT_TRUE(std::isinf(psnr(a, b)));
  for (Rgb& p : b.pixels) p = {p.r + 0.01f, p.g - 0.01f, p.b + 0.01f};
  EXPECT_NEAR(psnr(a, b), 40.0, 1e-3);  // mse = 1e-4 → 40 dB
  EXPECT_NEAR(max_difference(a, b), 0.01, 1e-6);
  EXPECT_THROW(psnr(a, Image(3, 4)), Error);
  EXPECT_THROW(Image(0, 4), Error);
}

}  // namespace
}  // namespace funcvol

// render/annotation: text is the font table's coverage, projection inverts Camera::ray, the
// colour bar shows the map's colours across its width, the outline touches only the box's edges,
// and `render`/`slice` pictures carry them (and are the plain rendering with --no-annotations).
#include "funcvol/render/annotation.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <random>

#include "cli/cli_support.h"
#include "funcvol/render/colormap.h"
#include "funcvol/render/font_table.h"

namespace funcvol {
namespace {

TEST(Annotation, TextIsTheFontsCoverage) {
  Picture p(3 * kGlyphWidth, kGlyphHeight, {0, 0, 0});
  draw_text(p, 0, 0, "Ag~", {255, 255, 255});
  for (int n = 0; n < 3; ++n) {
    const int g = std::string("Ag~")[std::size_t(n)] - 32;
    for (int j = 0; j < kGlyphHeight; ++j)
      for (int i = 0; i < kGlyphWidth; ++i)
        ASSERT_EQ(p.at(n * kGlyphWidth + i, j)[0], kGlyphs[g][j][i]) << n << " " << i << "," << j;
  }
  EXPECT_EQ(text_width("abc"), 3 * kGlyphWidth);
  EXPECT_EQ(drawable("|error| ≤ 0.5, 32³ − 1"), "|error| <= 0.5, 32^3 - 1");
  EXPECT_EQ(drawable("Δt \x01"), "?t ?");
  EXPECT_EQ(drawable("caf\xE9.vtu"), "caf?.vtu");  // Latin-1: one byte, not the ASCII after it
  EXPECT_EQ(text_width("≤"), 2 * kGlyphWidth);
  // A byte outside printable ASCII is drawn as '?'; text off the picture is clipped.
  Picture q(kGlyphWidth, kGlyphHeight, {0, 0, 0}), r(kGlyphWidth, kGlyphHeight, {0, 0, 0});
  draw_text(q, 0, 0, "\xC3", {255, 255, 255});
  draw_text(r, 0, 0, "?", {255, 255, 255});
  EXPECT_EQ(q.rgb, r.rgb);
  draw_text(q, -1000, 5000, "clipped", {255, 0, 0});
  EXPECT_EQ(q.rgb, r.rgb);
}

TEST(Annotation, ProjectionInvertsTheCameraRay) {
  const Camera camera = Camera::framing(Box3{{0, 0, 0}, {2, 1, 0.5}}, 40, 25);
  std::mt19937 rng(3);
  for (int k = 0; k < 200; ++k) {
    const int px = int(rng() % 320), py = int(rng() % 240);
    const Ray ray = camera.ray(px, py, 320, 240);
    const auto back = project(camera, ray.origin + 2.5 * ray.direction, 320, 240);
    ASSERT_TRUE(back);
    EXPECT_NEAR((*back)[0], px, 1e-9);
    EXPECT_NEAR((*back)[1], py, 1e-9);
  }
  EXPECT_FALSE(project(camera, camera.eye() - 1.0 * camera.basis().forward, 320, 240));
}

TEST(Annotation, TheColourBarShowsTheMapAcrossItsWidth) {
  const Picture bar = colour_bar(200, [](double t) { return colour(Colormap::Viridis, t); }, 300,
                                 313, "T", {9, 9, 9});
  ASSERT_EQ(bar.height, kBarHeight);
  const int x0 = 8, x1 = 192;
  for (int x = x0; x < x1; x += 7)
    EXPECT_EQ(bar.at(x, 6), colour(Colormap::Viridis, (x - x0 + 0.5) / (x1 - x0))) << x;
  EXPECT_EQ(bar.at(2, 6), (Rgb8{9, 9, 9}));  // the margin is background
  // The end values are written below the bar, at its ends: ink where the glyphs are.
  Picture left(200, kBarHeight, {9, 9, 9});
  draw_text(left, x0, 14, "300", {230, 230, 230});
  for (int y = 14; y < 14 + kGlyphHeight; ++y)
    for (int x = x0; x < x0 + text_width("300"); ++x) EXPECT_EQ(bar.at(x, y), left.at(x, y));
}

// A label that does not fit between the end values goes on a line of its own, whole.
TEST(Annotation, ALongLabelGoesBelowTheEndValuesNotOverThem) {
  const auto map = [](double t) { return colour(Colormap::Magma, t); };
  const std::string label = "temperature (transfer function auto)";
  const Picture bar = colour_bar(200, map, 20, 24.41, label, {9, 9, 9});
  ASSERT_EQ(bar.height, kBarHeight + kGlyphHeight + 2);
  Picture expected(200, bar.height, {9, 9, 9});
  draw_text(expected, (200 - text_width(label)) / 2, 16 + kGlyphHeight, label, {230, 230, 230});
  for (int y = 16 + kGlyphHeight; y < bar.height; ++y)
    for (int x = 0; x < 200; ++x) ASSERT_EQ(bar.at(x, y), expected.at(x, y)) << x << "," << y;
  // Between the end values, on their line, nothing is written.
  for (int y = 14; y < 14 + kGlyphHeight; ++y)
    for (int x = 8 + text_width("20") + 2; x < 192 - text_width("24.41") - 2; ++x)
      ASSERT_EQ(bar.at(x, y), (Rgb8{9, 9, 9})) << x << "," << y;
  EXPECT_EQ(colour_bar(400, map, 20, 24.41, label, {9, 9, 9}).height, kBarHeight);  // it fits
}

TEST(Annotation, TheOutlineTouchesOnlyTheBoxEdges) {
  const Box3 box{{0, 0, 0}, {1, 1, 1}};
  const Camera camera = Camera::framing(box, 30, 20);
  Picture p(200, 160, {0, 0, 0});
  draw_box_outline(p, camera, box);
  // Every lit pixel lies within 1.5 pixels of a projected edge or is part of an axis letter.
  auto corner = [&](int m) { return Vec3{double(m & 1), double((m >> 1) & 1), double(m >> 2)}; };
  std::vector<std::array<std::array<double, 2>, 2>> edges;
  for (int m = 0; m < 8; ++m)
    for (int a = 0; a < 3; ++a)
      if (!(m & (1 << a)))
        edges.push_back({*project(camera, corner(m), 200, 160),
                         *project(camera, corner(m | (1 << a)), 200, 160)});
  int lit = 0, near_edges = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      if (p.at(x, y)[0] == 0) continue;
      ++lit;
      double best = 1e9;
      for (const auto& e : edges) {
        const double dx = e[1][0] - e[0][0], dy = e[1][1] - e[0][1];
        const double t =
            std::clamp(((x - e[0][0]) * dx + (y - e[0][1]) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
        best = std::min(best, std::hypot(x - e[0][0] - t * dx, y - e[0][1] - t * dy));
      }
      near_edges += best <= 1.5;
    }
  EXPECT_GT(lit, 300);
  EXPECT_GT(near_edges, 0.9 * lit) << near_edges << " of " << lit;  // the rest: x, y, z labels
}

std::vector<std::uint8_t> read_png(const std::string& path, int& width, int& height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_file(&image, path.c_str())) << path;
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
  png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr);
  width = int(image.width);
  height = int(image.height);
  png_image_free(&image);
  return rgb;
}

class AnnotatedPictures : public testing::TempDirTest {
 protected:
  testing::Result run(const std::string& args) {
    return run_command(std::string(FUNCVOL_CLI) + " " + args);
  }
};

TEST_F(AnnotatedPictures, RenderAndSliceCarryTitleAndColourBar) {
  ASSERT_EQ(run("gen tornado --size 12 --steps 2 -o " + p("t")).code, 0);
  ASSERT_EQ(run("encode " + p("t") + " -o " + p("t.fvol")).code, 0);
  ASSERT_EQ(run("render " + p("t.fvol") + " --step 1 --size 160 -o " + p("a.png")).code, 0);
  ASSERT_EQ(
      run("render " + p("t.fvol") + " --step 1 --size 160 --no-annotations -o " + p("plain.png"))
          .code,
      0);
  int w = 0, h = 0, pw = 0, ph = 0;
  const auto annotated = read_png(p("a.png"), w, h);
  const auto plain = read_png(p("plain.png"), pw, ph);
  EXPECT_EQ(pw, 160);
  EXPECT_EQ(ph, 160);
  EXPECT_GE(w, 160);
  // Two title lines and one bar, whose label ("magnitude (transfer function auto)", 238 pixels)
  // takes a line of its own under a 160-pixel picture.
  EXPECT_EQ(h, 160 + 2 * (kGlyphHeight + 3) + 4 + kBarHeight + kGlyphHeight + 2);
  // The rendering sits in the middle, unchanged but for the outline's pixels.
  const int x0 = (w - 160) / 2, y0 = 2 * (kGlyphHeight + 3) + 4;
  int same = 0;
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 160; ++x) {
      const std::size_t a = (std::size_t(y + y0) * w + std::size_t(x + x0)) * 3;
      const std::size_t b = (std::size_t(y) * 160 + std::size_t(x)) * 3;
      same += annotated[a] == plain[b] && annotated[a + 1] == plain[b + 1] &&
              annotated[a + 2] == plain[b + 2];
    }
  EXPECT_GT(same, 0.85 * 160 * 160);
  EXPECT_LT(same, 160 * 160);  // the outline is there
  // The title strip has text in it (pixels brighter than the background).
  int ink = 0;
  for (int y = 0; y < y0; ++y)
    for (int x = 0; x < w; ++x) ink += annotated[(std::size_t(y) * w + std::size_t(x)) * 3] > 150;
  EXPECT_GT(ink, 100);
  const testing::Result s =
      run("slice " + p("t.fvol") + " --input " + p("t") + " --step 1 -o " + p("s.png"));
  ASSERT_EQ(s.code, 0) << s.err;
  ASSERT_EQ(run("slice " + p("t.fvol") + " --input " + p("t") + " --step 1 --no-annotations -o " +
                p("sp.png"))
                .code,
            0);
  int sw = 0, sh = 0, qw = 0, qh = 0;
  (void)read_png(p("s.png"), sw, sh);
  (void)read_png(p("sp.png"), qw, qh);
  EXPECT_EQ(sw, qw);
  EXPECT_EQ(sh, qh + (kGlyphHeight + 3) + 4 + (kGlyphHeight + 4) + kBarHeight);
}

}  // namespace
}  // namespace funcvol

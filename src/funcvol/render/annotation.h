// render/annotation: what makes a picture explain itself without the command line that made it —
// a title line, a colour bar with the value range and the field's name, and for volume renderings
// the data box's outline with its axes — drawn into 8-bit RGB pictures (what write_png takes).
// Text is drawn in a 7×13 cell font of printable ASCII (font_table.h, from matplotlib's DejaVu
// Sans Mono); other characters are spelt in ASCII where we use them, else '?'. No I/O.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "funcvol/core/vec3.h"
#include "funcvol/render/camera.h"
#include "funcvol/render/transfer_function.h"

namespace funcvol {

using Rgb8 = std::array<std::uint8_t, 3>;

struct Picture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width·height·3, row 0 at the top

  Picture() = default;
  Picture(int w, int h, Rgb8 fill);
  // A picture of these width·height·3 bytes.
  static Picture of(int w, int h, std::vector<std::uint8_t> pixels);
  Rgb8 at(int x, int y) const;
  void set(int x, int y, Rgb8 c);           // clipped
  void blend(int x, int y, Rgb8 c, int a);  // a in 0..255 of c over the pixel, clipped
  // `other` copied with its top-left corner at (x, y), clipped.
  void paste(const Picture& other, int x, int y);
};

// UTF-8 text as the font can draw it: printable ASCII kept, a few symbols our messages use spelt
// in ASCII (≤ "<=", ≥ ">=", − and – and — "-", × "x", ² "^2", ³ "^3", · "*", …), any other
// character "?".
std::string drawable(std::string_view text);
int text_width(std::string_view text);  // of drawable(text)
// Text with its cell's top-left at (x, y), each glyph's coverage blended in colour c.
void draw_text(Picture& picture, int x, int y, std::string_view text, Rgb8 c);

// Where `world` appears in a width × height rendering by `camera` (pixel coordinates, centre of
// pixel (0, 0) at (0, 0)); none when it lies behind the eye. The inverse of Camera::ray.
std::optional<std::array<double, 2>> project(const Camera& camera, Vec3 world, int width,
                                             int height);

// The twelve edges of `box` as seen by `camera`, in a light grey, and the axes' names at the far
// ends of the three edges from box.lo.
void draw_box_outline(Picture& picture, const Camera& camera, const Box3& box);

// A horizontal colour bar of `width` pixels: the colours of `map(t)` for t across [0, 1], its
// two end values and a label ("density", "|error| / range") beneath, between them, or a line
// further down where it does not fit between them. Height: kBarHeight, or kBarHeight +
// kGlyphHeight + 2 with the label on its own line.
inline constexpr int kBarHeight = 34;
template <class Map>
Picture colour_bar(int width, Map&& map, double lo, double hi, const std::string& label,
                   Rgb8 background);
// The transfer function's colours over its value range.
Picture colour_bar(int width, const TransferFunction& tf, const std::string& label,
                   Rgb8 background);

// `picture` with a title strip above (one line per entry) and `below` (e.g. a colour bar) under
// it, on the same background.
Picture framed(const Picture& picture, const std::vector<std::string>& title, const Picture& below,
               Rgb8 background);

// A colour bar's height for these texts, and its end values and label drawn into `bar`.
int colour_bar_height(int width, double lo, double hi, const std::string& label);
void draw_colour_bar_text(Picture& bar, double lo, double hi, const std::string& label, Rgb8 ink);

// Number text for labels: 4 significant digits, no trailing zeros ("312.5", "0.05", "1.2e+06").
std::string label_number(double v);

template <class Map>
Picture colour_bar(int width, Map&& map, double lo, double hi, const std::string& label,
                   Rgb8 background) {
  constexpr Rgb8 kInk{230, 230, 230};
  const int x0 = 8, x1 = width - 8;
  Picture bar(width, colour_bar_height(width, lo, hi, label), background);
  for (int x = x0; x < x1; ++x) {
    const Rgb8 c = map((x - x0 + 0.5) / double(x1 - x0));
    for (int y = 2; y < 12; ++y) bar.set(x, y, c);
  }
  draw_colour_bar_text(bar, lo, hi, label, kInk);
  return bar;
}

}  // namespace funcvol

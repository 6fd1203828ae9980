#include "funcvol/render/annotation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "funcvol/render/font_table.h"

namespace funcvol {

Picture::Picture(int w, int h, Rgb8 fill) : width(w), height(h) {
  rgb.resize(std::size_t(std::max(w, 0)) * std::size_t(std::max(h, 0)) * 3);
  for (std::size_t i = 0; i < rgb.size(); i += 3)
    rgb[i] = fill[0], rgb[i + 1] = fill[1], rgb[i + 2] = fill[2];
}

Picture Picture::of(int w, int h, std::vector<std::uint8_t> pixels) {
  Picture p;
  p.width = w;
  p.height = h;
  p.rgb = std::move(pixels);
  return p;
}

Rgb8 Picture::at(int x, int y) const {
  const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Picture::set(int x, int y, Rgb8 c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
  rgb[i] = c[0], rgb[i + 1] = c[1], rgb[i + 2] = c[2];
}

void Picture::blend(int x, int y, Rgb8 c, int a) {
  if (x < 0 || y < 0 || x >= width || y >= height || a <= 0) return;
  const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
  for (int k = 0; k < 3; ++k)
    rgb[i + k] = std::uint8_t((c[k] * a + rgb[i + k] * (255 - a) + 127) / 255);
}

void Picture::paste(const Picture& other, int x, int y) {
  for (int j = 0; j < other.height; ++j)
    for (int i = 0; i < other.width; ++i) set(x + i, y + j, other.at(i, j));
}

std::string drawable(std::string_view text) {
  static constexpr std::pair<std::string_view, std::string_view> kSpelt[] = {
      {"≤", "<="}, {"≥", ">="}, {"−", "-"}, {"–", "-"},   {"—", "-"},  {"×", "x"},
      {"²", "^2"}, {"³", "^3"}, {"·", "*"}, {"…", "..."}, {"±", "+-"}, {"°", "deg"}};
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char ch = static_cast<unsigned char>(text[i]);
    if (ch < 0x80) {
      out += ch >= 32 && ch <= 126 ? char(ch) : '?';
      ++i;
      continue;
    }
    // One UTF-8 sequence (or one stray byte): spelt when we know it, else '?'.
    std::size_t n = ch >= 0xF0 ? 4 : ch >= 0xE0 ? 3 : ch >= 0xC0 ? 2 : 1;
    n = std::min(n, text.size() - i);
    for (std::size_t k = 1; k < n; ++k)  // a sequence cut short ends at its first non-continuation
      if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) {
        n = k;
        break;
      }
    const std::string_view sequence = text.substr(i, n);
    std::string_view spelt = "?";
    for (const auto& [symbol, ascii] : kSpelt)
      if (symbol == sequence) spelt = ascii;
    out += spelt;
    i += n;
  }
  return out;
}

int text_width(std::string_view text) { return int(drawable(text).size()) * kGlyphWidth; }

void draw_text(Picture& picture, int x, int y, std::string_view utf8, Rgb8 c) {
  const std::string text = drawable(utf8);
  for (std::size_t n = 0; n < text.size(); ++n) {
    const unsigned char ch = static_cast<unsigned char>(text[n]);
    const int g = ch >= 32 && ch <= 126 ? ch - 32 : '?' - 32;
    for (int j = 0; j < kGlyphHeight; ++j)
      for (int i = 0; i < kGlyphWidth; ++i)
        picture.blend(x + int(n) * kGlyphWidth + i, y + j, c, kGlyphs[g][j][i]);
  }
}

std::optional<std::array<double, 2>> project(const Camera& camera, Vec3 world, int width,
                                             int height) {
  const PixelRays rays(camera, width, height);
  const Vec3 d = world - rays.eye();
  const CameraBasis& b = rays.basis();
  const double z = dot(d, b.forward);
  if (!(z > 1e-12)) return std::nullopt;
  const double sx = dot(d, b.right) / z / rays.half_x(), sy = dot(d, b.up) / z / rays.half_y();
  return std::array<double, 2>{(sx + 1) * 0.5 * width - 0.5, (1 - sy) * 0.5 * height - 0.5};
}

namespace {

// Whether a projected point is near enough to the picture to be drawn with int coordinates.
bool drawable_at(const std::array<double, 2>& p) {
  return std::abs(p[0]) < 1e6 && std::abs(p[1]) < 1e6;
}

void draw_line(Picture& p, std::array<double, 2> a, std::array<double, 2> b, Rgb8 c) {
  if (!drawable_at(a) || !drawable_at(b)) return;  // an end next to the eye: nothing sensible
  const int n = int(std::ceil(std::max(std::abs(b[0] - a[0]), std::abs(b[1] - a[1])))) + 1;
  for (int k = 0; k <= n; ++k) {
    const double t = double(k) / n;
    p.blend(int(std::lround(a[0] + t * (b[0] - a[0]))), int(std::lround(a[1] + t * (b[1] - a[1]))),
            c, 160);
  }
}

}  // namespace

void draw_box_outline(Picture& picture, const Camera& camera, const Box3& box) {
  constexpr Rgb8 kEdge{200, 200, 200};
  auto corner = [&](int m) {
    return Vec3{m & 1 ? box.hi.x : box.lo.x, m & 2 ? box.hi.y : box.lo.y,
                m & 4 ? box.hi.z : box.lo.z};
  };
  for (int m = 0; m < 8; ++m)
    for (int axis = 0; axis < 3; ++axis) {
      const int other = m | (1 << axis);
      if (other == m) continue;
      const auto a = project(camera, corner(m), picture.width, picture.height);
      const auto b = project(camera, corner(other), picture.width, picture.height);
      if (a && b) draw_line(picture, *a, *b, kEdge);
    }
  static constexpr const char* kAxes[3] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis)
    if (const auto end = project(camera, corner(1 << axis), picture.width, picture.height);
        end && drawable_at(*end))
      draw_text(picture, int((*end)[0]) + 3, int((*end)[1]) - kGlyphHeight / 2, kAxes[axis], kEdge);
}

Picture colour_bar(int width, const TransferFunction& tf, const std::string& label,
                   Rgb8 background) {
  return colour_bar(
      width,
      [&](double t) {
        const Rgba c = tf.lookup(tf.lo() + t * (tf.hi() - tf.lo()));
        return Rgb8{std::uint8_t(std::lround(255 * std::clamp(c.r, 0.f, 1.f))),
                    std::uint8_t(std::lround(255 * std::clamp(c.g, 0.f, 1.f))),
                    std::uint8_t(std::lround(255 * std::clamp(c.b, 0.f, 1.f)))};
      },
      tf.lo(), tf.hi(), label, background);
}

Picture framed(const Picture& picture, const std::vector<std::string>& title, const Picture& below,
               Rgb8 background) {
  constexpr Rgb8 kInk{235, 235, 235};
  const int line = kGlyphHeight + 3, top = int(title.size()) * line + (title.empty() ? 0 : 4);
  int width = std::max(picture.width, below.width);
  for (const std::string& t : title) width = std::max(width, text_width(t) + 8);
  Picture out(width, top + picture.height + below.height, background);
  for (std::size_t k = 0; k < title.size(); ++k)
    draw_text(out, 4, 3 + int(k) * line, title[k], kInk);
  out.paste(picture, (width - picture.width) / 2, top);
  out.paste(below, (width - below.width) / 2, top + picture.height);
  return out;
}

namespace {

// Whether the label must go on a line of its own below the end values.
bool label_below(int width, double lo, double hi, const std::string& label) {
  return text_width(label_number(lo)) + text_width(label) + text_width(label_number(hi)) +
             2 * kGlyphWidth >
         width - 16;
}

}  // namespace

int colour_bar_height(int width, double lo, double hi, const std::string& label) {
  return kBarHeight + (label_below(width, lo, hi, label) ? kGlyphHeight + 2 : 0);
}

void draw_colour_bar_text(Picture& bar, double lo, double hi, const std::string& label, Rgb8 ink) {
  const std::string left = label_number(lo), right = label_number(hi);
  const int x0 = 8, x1 = bar.width - 8;
  draw_text(bar, x0, 14, left, ink);
  draw_text(bar, x1 - text_width(right), 14, right, ink);
  draw_text(bar, (bar.width - text_width(label)) / 2,
            label_below(bar.width, lo, hi, label) ? 16 + kGlyphHeight : 14, label, ink);
}

std::string label_number(double v) { return fmt::format("{:.4g}", v); }

}  // namespace funcvol

// funcvol slice FILE --step T [--input INPUT] -o OUT.png: a picture of one axis-aligned slice of
// the decoded field; with the gridded input beside it, also the original and |error| (scaled so
// that white-hot = e_th). Until the volume renderer lands, this is how a person looks at a file.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "funcvol/codec/encoder.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "funcvol/io/png_writer.h"
#include "funcvol/io/series_reader.h"
#include "funcvol/render/annotation.h"
#include "funcvol/render/colormap.h"
#include "funcvol/render/font_table.h"

namespace funcvol::cli {

namespace {

// The 2D grid of plane `index` across `axis` (u = first other axis, v = second), and the image of
// a grid-ordered value array on it (v grows upwards).
ScalarImage plane_image(const Grid& plane, int axis, std::span<const double> values, int scale) {
  const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
  const int nu = plane.dims[u], nv = plane.dims[v];
  ScalarImage img;
  img.width = nu * scale;
  img.height = nv * scale;
  img.values.resize(std::size_t(img.width) * img.height);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      int ijk[3] = {0, 0, 0};
      ijk[u] = x / scale;
      ijk[v] = nv - 1 - y / scale;
      img.values[std::size_t(y) * img.width + x] = values[plane.index(ijk[0], ijk[1], ijk[2])];
    }
  return img;
}

// The panels with what explains them: a title, each panel's name above it, and under the value
// panels their shared colour bar (viridis over the values' range), under the error panel its own
// (magma from 0 to e_th, in units of the step's value scale).
Picture annotated_panels(const std::vector<ScalarImage>& panels, int gap,
                         const std::vector<std::string>& names, const std::string& title,
                         const std::string& field) {
  constexpr Rgb8 kBackground{24, 24, 24}, kInk{235, 235, 235};
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgb = compose_panels(panels, gap, &w, &h);
  const Picture composite = Picture::of(w, h, std::move(rgb));
  const int label = kGlyphHeight + 4;
  // The value panels (all but an error panel) share one bar; the error panel has its own.
  const bool with_error = panels.size() == 3;
  const std::size_t values = with_error ? 2 : panels.size();
  int value_width = 0;
  for (std::size_t k = 0; k < values; ++k) value_width += panels[k].width + (k ? gap : 0);
  const ScalarImage& v = panels.front();
  const Picture value_bar = colour_bar(
      value_width, [&](double t) { return colour(v.map, t); }, v.lo, v.hi, field, kBackground);
  Picture error_bar;
  if (with_error) {
    const ScalarImage& e = panels[2];
    error_bar = colour_bar(
        e.width, [&](double t) { return colour(e.map, t); }, e.lo, e.hi, "|error| / scale",
        kBackground);
  }
  Picture body(w, label + h + std::max(value_bar.height, error_bar.height), kBackground);
  body.paste(composite, 0, label);
  int x = gap;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    draw_text(body, x + (panels[k].width - text_width(names[k])) / 2, 2, names[k], kInk);
    x += panels[k].width + gap;
  }
  body.paste(value_bar, gap, label + h);
  if (with_error) body.paste(error_bar, gap + value_width + gap, label + h);
  return framed(body, {title}, Picture(), kBackground);
}

}  // namespace

void add_slice(CLI::App& app, const Globals& globals) {
  struct Args {
    bool force = false, no_annotations = false;
    std::string file, input, out, axis = "z", field;
    std::size_t step = 0;
    double position = 0.5;
    int grid = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "slice", "PNG of an axis-aligned slice: [original | decoded | |error|] with --input");
  sub->add_option("file", args->file, ".fvol file")->required();
  sub->add_option("--step", args->step, "time step index")->capture_default_str();
  sub->add_option("--input", args->input,
                  "the gridded series it was encoded from, to compare (default: none, the "
                  "decoded panel alone)");
  sub->add_option("--field", args->field, "array of the input (default: the file's)");
  sub->add_option("--axis", args->axis, "slice across x, y or z")
      ->capture_default_str()
      ->check(CLI::IsMember({"x", "y", "z"}));
  sub->add_option("--position", args->position, "where along the axis, 0..1")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--grid", args->grid, "points along the longest axis (default: input grid)")
      ->check(CLI::Range(2, 2048));
  sub->add_option("-o,--output", args->out, "output .png")->required();
  sub->add_flag("-f,--force", args->force, "overwrite an existing output");
  sub->add_flag("--no-annotations", args->no_annotations,
                "the panels alone: no title, panel names or colour bars");
  sub->callback([args, &globals] {
    check_outputs({args->out}, {args->file, args->input}, args->force);
    const Sequence sequence = read_sequence_through(args->file, args->step);
    const int axis = args->axis[0] - 'x';
    const Grid volume = export_grid(sequence.info, args->grid);
    Grid plane = volume;
    const int k = int(std::lround(args->position * (volume.dims[axis] - 1)));
    plane.origin[axis] = volume.origin[axis] + k * volume.spacing[axis];
    plane.dims[axis] = 1;
    const int longest = std::max({plane.dims[0], plane.dims[1], plane.dims[2]});
    const int scale = std::max(1, 384 / longest);
    const std::vector<double> decoded = sequence.evaluate_grid(args->step, plane, globals.memory());
    std::vector<ScalarImage> panels;
    ScalarImage dec = plane_image(plane, axis, decoded, scale);
    double lo = *std::min_element(decoded.begin(), decoded.end());
    double hi = *std::max_element(decoded.begin(), decoded.end());
    if (!args->input.empty()) {
      auto series = open_series(
          args->input, ReadOptions{args->field.empty() ? sequence.info.field : args->field});
      Samples s = series->read_step(args->step);
      if (!s.points->grid || s.points->grid->dims != volume.dims)
        throw Error(args->input +
                    ": --input must be the gridded series the file was encoded "
                    "from (same grid) to show the original beside");
      std::vector<double> original(plane.point_count()), error(plane.point_count());
      const ValueScaling norm = value_scaling_of(s.values, sequence.info.settings.normalize);
      for (int j = 0; j < plane.dims[1]; ++j)
        for (int i = 0; i < plane.dims[0]; ++i)
          for (int kk = 0; kk < plane.dims[2]; ++kk) {
            int ijk[3] = {i, j, kk};
            ijk[axis] = k;
            const std::size_t p = plane.index(i, j, kk);
            original[p] = s.values[volume.index(ijk[0], ijk[1], ijk[2])];
            error[p] = std::abs(original[p] - decoded[p]) / norm.scale;
          }
      lo = std::min(lo, *std::min_element(original.begin(), original.end()));
      hi = std::max(hi, *std::max_element(original.begin(), original.end()));
      panels.push_back(plane_image(plane, axis, original, scale));
      panels.push_back(dec);
      ScalarImage err = plane_image(plane, axis, error, scale);
      err.lo = 0;
      err.hi = sequence.info.settings.e_th;
      err.map = Colormap::Magma;
      panels.push_back(err);
      panels[0].lo = panels[1].lo = lo;
      panels[0].hi = panels[1].hi = hi;
    } else {
      dec.lo = lo;
      dec.hi = hi;
      panels.push_back(dec);
    }
    int w = 0, h = 0;
    std::vector<std::uint8_t> rgb;
    if (args->no_annotations) {
      rgb = compose_panels(panels, 4, &w, &h);
    } else {
      const std::vector<std::string> names =
          args->input.empty() ? std::vector<std::string>{"decoded"}
                              : std::vector<std::string>{"original", "decoded", "|error|"};
      const Picture picture =
          annotated_panels(panels, 4, names,
                           fmt::format("{}: step {} (time {:g}), {} = {:.4g}, {}",
                                       std::filesystem::path(args->file).filename().string(),
                                       args->step, sequence.frames[args->step].time, args->axis,
                                       plane.origin[axis], sequence.info.settings.bound_text()),
                           sequence.info.field.empty() ? "value" : sequence.info.field);
      w = picture.width;
      h = picture.height;
      rgb = picture.rgb;
    }
    write_png(args->out, w, h, rgb);
    std::printf("%s: step %zu, %c = %g, %s (%d×%d), values %g..%g\n", args->out.c_str(), args->step,
                args->axis[0], plane.origin[axis],
                args->input.empty() ? "decoded" : "original | decoded | |error| (0..e_th)", w, h,
                lo, hi);
  });
}

}  // namespace funcvol::cli

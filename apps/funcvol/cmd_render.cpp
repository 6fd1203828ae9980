// funcvol render FILE --step T -o IMG.png: a volume rendering of one step (paper §4, Figs. 15–17)
// with the CPU reference renderer — ray casting or view-aligned slicing, global or through the
// BSP tree / octree, P-frames through the cache of f(t − 1) (§4.3). --steps A:B renders a run
// with one camera and one colour scale, stepping forward so the cache is extended, not rebuilt;
// -o is then a printf pattern (frames/t_%04d.png) or a directory (DIR/NAME_0016.png). --time T
// renders the field at any time between steps (codec/continuous_time.h).
#include <fmt/format.h>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <regex>

#include "commands.h"
#include "funcvol/codec/continuous_time.h"
#include "funcvol/codec/function_list.h"
#include "funcvol/core/error.h"
#include "funcvol/core/step_selection.h"
#include "funcvol/io/container.h"
#include "funcvol/io/interrupt_cleanup.h"
#include "funcvol/io/png_writer.h"
#include "funcvol/render/annotation.h"
#include "render_backend.h"
#include "render_setup.h"

namespace funcvol::cli {

namespace {

// Output path of step t: `pattern` with one %d / %0Nd, or DIR/STEM_%04d.png for a directory.
std::string output_for(const std::string& out, const std::string& input, std::size_t t) {
  static const std::regex directive(R"(%0?\d*d)");
  if (out.find('%') != std::string::npos) {
    const auto n = std::distance(std::sregex_iterator(out.begin(), out.end(), directive),
                                 std::sregex_iterator());
    if (n != 1 || std::count(out.begin(), out.end(), '%') != 1)
      throw Error("-o " + out + ": a --steps pattern needs exactly one %d or %0Nd (out_%04d.png)");
    // Checked above: one integer directive and no other '%', so this format is safe.
    char buffer[4096];
    const int length = std::snprintf(buffer, sizeof buffer, out.c_str(), int(t));
    if (length < 0 || std::size_t(length) >= sizeof buffer) throw Error("-o " + out + ": too long");
    return buffer;
  }
  const std::filesystem::path dir(out);
  if (!std::filesystem::is_directory(dir) && !out.ends_with('/'))
    throw Error("-o " + out + ": with --steps, give a pattern (out_%04d.png) or a directory");
  return (dir / fmt::format("{}_{:04d}.png", std::filesystem::path(input).stem().string(), t))
      .string();
}

// The rendering with what explains it: the data box's outline and axes over it, a title (file,
// step or time, frame kind, functions, the step's error) above and the transfer function's
// colour bar with the value range and the field's name below.
std::vector<std::uint8_t> annotated(const Image& image, const Scene& scene,
                                    const SequenceInfo& info, const std::vector<std::string>& title,
                                    int* width, int* height) {
  Picture picture = Picture::of(image.width, image.height, image.to_rgb8());
  draw_box_outline(picture, scene.camera, info.domain.view_box(info.world_bounds));
  auto byte = [](float c) { return std::uint8_t(std::lround(255 * std::clamp(c, 0.f, 1.f))); };
  const Rgb8 background{byte(scene.background.r), byte(scene.background.g),
                        byte(scene.background.b)};
  const std::string field = info.field.empty() ? "value" : info.field;
  const Picture out = framed(
      picture, title,
      colour_bar(image.width, scene.transfer_function,
                 field + " (transfer function " + scene.transfer_function.name() + ")", background),
      background);
  *width = out.width;
  *height = out.height;
  return out.rgb;
}

void write_picture(const std::string& out, const Image& image, const Scene& scene,
                   const SequenceInfo& info, const std::vector<std::string>& title, bool plain,
                   bool force) {
  if (plain) return write_png(out, image.width, image.height, image.to_rgb8(), force);
  int w = 0, h = 0;
  const auto rgb = annotated(image, scene, info, title, &w, &h);
  write_png(out, w, h, rgb, force);
}

std::string frame_line(const Sequence& sequence, std::size_t t) {
  const Frame& f = sequence.frames[t];
  return fmt::format("step {} (time {:g}), {}-frame {}, e_max {:.4g} ({})", t, f.time,
                     f.type == FrameType::I ? "I" : "P", frame_kind(f), f.stats.e_max_curr,
                     sequence.info.settings.bound_text());
}

}  // namespace

void add_render(CLI::App& app, const Globals& globals) {
  struct Args {
    bool force = false;
    std::string file, out, steps;
    std::optional<std::size_t> step;
    std::optional<double> time;
    bool quiet = false;
    bool no_annotations = false;
    RenderArgs render;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "render", "volume rendering of a step to PNG: ray casting or slicing, global or BSP/octree");
  sub->add_option("file", args->file, ".fvol file")->required();
  auto* step = sub->add_option("--step", args->step,
                               "time step index (one of --step, --steps, --time is required)");
  auto* steps =
      sub->add_option("--steps", args->steps,
                      "steps A, A:B, A:B:S or comma lists of them, numbered PNGs on one colour "
                      "scale (one of --step, --steps, --time is required)");
  steps->excludes(step);
  sub->add_option("--time", args->time,
                  "a time in the series' units, between steps too (as eval --time: moving "
                  "functions move; across an I-frame the steps blend); no P-frame cache; one of "
                  "--step, --steps, --time is required")
      ->excludes(step)
      ->excludes(steps);
  sub->add_option("-o,--output", args->out,
                  "output .png; with --steps a pattern (out_%04d.png) or a directory")
      ->required();
  sub->add_flag("-f,--force", args->force, "overwrite existing outputs");
  sub->add_flag("-q,--quiet", args->quiet, "no line per image");
  sub->add_flag("--no-annotations", args->no_annotations,
                "the rendering alone: no title, colour bar or box outline");
  add_render_options(sub, args->render, true);
  sub->callback([args, &globals] {
    args->render.memory = globals.memory();
    check_render_args(args->render);
    if (args->time) {
      // One image at a time between steps: the whole file (times and lists), one sum, no cache.
      const Sequence sequence = read_sequence(args->file);
      check_outputs({args->out}, {args->file}, args->force);
      StepFieldBuilder builder(step_field_options(args->render));
      StepField field;
      TimeSpan span;
      try {
        span = locate_time(sequence, *args->time);
        field = builder.build_at_time(sequence, *args->time);
      } catch (const Error& e) {
        throw Error(args->file + ": " + e.what());
      }
      // The colour scale of the steps it lies between (at a step's time, as --step draws it).
      const std::size_t next = span.s == 0 ? span.step : span.step + 1;
      const Scene scene = make_scene(args->render, sequence, span.step, next);
      const RenderOptions options = render_options(args->render);
      const auto backend = make_render_backend(args->render.backend);
      RenderStats stats;
      backend->set_field(field.field);
      const Image image = backend->render(scene, options, &stats);
      write_picture(
          args->out, image, scene, sequence.info,
          {std::filesystem::path(args->file).filename().string() + ": " +
               fmt::format("time {:g}: between steps {} and {} (s = {:.3g})", *args->time,
                           span.step, next, span.s),
           fmt::format("{} functions, {}", field.functions, sequence.info.settings.bound_text())},
          args->no_annotations, args->force);
      if (!args->quiet)
        std::printf("%s: time %g (step %zu + %.3g), %zu functions, %s %s %dx%d x %d, %.3f s\n",
                    args->out.c_str(), *args->time, span.step, span.s, field.functions,
                    to_string(options.method), args->render.hierarchy.c_str(), options.width,
                    options.height, options.samples, stats.seconds);
      return;
    }
    std::vector<std::size_t> steps;
    if (!args->steps.empty()) {
      steps = parse_steps(args->steps, ContainerReader(args->file).frame_count());
    } else if (args->step) {
      steps = {*args->step};
    } else {
      throw Error("render: give --step T, --steps A:B or --time T");
    }
    // Everything that can fail on the user's input fails here, before any file is written; the
    // steps first (they bound the loop below), from the file.
    const Sequence sequence = read_steps(args->file, steps.front(), steps.back());
    std::vector<std::string> outputs;
    for (std::size_t t : steps)
      outputs.push_back(args->steps.empty() ? args->out : output_for(args->out, args->file, t));
    check_outputs(outputs, {args->file}, args->force);
    const Scene scene = make_scene(args->render, sequence, steps.front(), steps.back());
    const RenderOptions options = render_options(args->render);
    StepFieldBuilder builder(step_field_options(args->render));
    const auto backend = make_render_backend(args->render.backend);
    std::vector<std::string> written;
    std::vector<RemoveOnInterrupt> run_so_far;  // a run stopped by a signal leaves no images
    try {
      for (std::size_t k = 0; k < steps.size(); ++k) {
        const std::size_t t = steps[k];
        const StepField step_field = builder.build(sequence, t);
        RenderStats stats;
        backend->set_field(step_field.field);
        const Image image = backend->render(scene, options, &stats);
        const std::string& out = outputs[k];
        write_picture(
            out, image, scene, sequence.info,
            {std::filesystem::path(args->file).filename().string() + ": " + frame_line(sequence, t),
             fmt::format("{} functions evaluated", sequence.frames[t].stats.evaluated)},
            args->no_annotations, args->force);
        written.push_back(out);
        run_so_far.emplace_back(out);
        if (!args->quiet) {
          const bool cached = step_field.type == FrameType::P && !args->render.no_cache;
          std::printf("%s: step %zu %s, %zu functions%s, %s %s %dx%d x %d, %.3f s\n", out.c_str(),
                      t, step_field.type == FrameType::I ? "I" : "P", step_field.functions,
                      cached ? (", cache " + step_field.cache.brief()).c_str() : "",
                      to_string(options.method), args->render.hierarchy.c_str(), options.width,
                      options.height, options.samples, stats.seconds);
        }
      }
    } catch (...) {
      // All or nothing: a run that fails half-way removes the images it wrote.
      for (const std::string& w : written) std::filesystem::remove(w);
      throw;
    }
    for (RemoveOnInterrupt& r : run_so_far) r.release();
  });
}

}  // namespace funcvol::cli

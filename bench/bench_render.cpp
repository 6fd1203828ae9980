// bench_render FILE [--steps 16,69] [--ie IE.fvol]: the paper's Table 3 for this
// machine — per step its frame type, the functions evaluated (DE: the step's own P-frame with
// the cache, or its I-frame; IE: the independently encoded step) and frames per second of
// GR-DE / HR-DE slicing and ray casting and HR-IE slicing — beside the paper's tornado rows
// (GeForce GTX 295). Timings, never assertions: a loaded machine prints lower numbers.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/core/size_limits.h"
#include "funcvol/io/container.h"
#include "render_backend.h"  // apps/funcvol: the renderer by name, and the options of `render`
#include "render_setup.h"

namespace funcvol::cli {

namespace {

// Paper Table 3, tornado: frame type, functions DE / IE, fps GR-DE slice, HR-DE slice,
// GR-DE ray casting, HR-DE ray casting, HR-IE slice.
struct PaperRow {
  std::size_t step;
  const char* type;
  int de, ie;
  double fps[5];
};
constexpr PaperRow kPaper[] = {{16, "P", 38, 330, {5.3, 21.7, 7.2, 32.5, 5.8}},
                               {69, "I", 251, 251, {1.5, 5.6, 1.8, 5.6, 5.6}}};

// The 1-minute load average: on a shared machine, the context every fps figure needs.
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one.empty() ? "unknown" : one;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

struct Timing {
  double fps = 0;
  int runs = 0;
  RenderStats stats;  // of the last run
};

// Renders until `min_seconds` have passed (at least once); fps = runs / time.
Timing time_render(Renderer& backend, const Scene& scene, const RenderField& field,
                   const RenderOptions& options, double min_seconds) {
  Timing t;
  double total = 0;
  backend.set_field(field);  // GL: the upload is not timed (it happens once per step)
  backend.render(scene, options, &t.stats);  // warm-up: GL compiles and caches lazily
  do {
    backend.render(scene, options, &t.stats);
    total += t.stats.seconds;
    ++t.runs;
  } while (total < min_seconds);
  t.fps = t.runs / total;
  return t;
}

struct Args {
  std::string file, ie;
  std::vector<std::size_t> steps{16, 69};
  double min_seconds = 1.0;
  int threads = 0;
  std::string max_memory;  // as funcvol's --max-memory; empty: half the machine's memory
  RenderArgs render;
};

void add_options(CLI::App* sub, Args* args) {
  sub->add_option("file", args->file, ".fvol file (time-dependent encoding, DE)")->required();
  sub->add_option("--steps", args->steps, "steps to measure, comma separated")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--ie", args->ie, "the same data encoded with --temporal ie, for HR-IE");
  sub->add_option("--min-seconds", args->min_seconds,
                  "render each configuration at least this long")
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();
  sub->add_option("--threads", args->threads,
                  "threads to use (0: OMP_NUM_THREADS if set, else all cores)")
      ->check(CLI::Range(0, 1024));
  sub->add_option("--max-memory", args->max_memory,
                  "largest image or cache a step may allocate (8G, 512M; default: half the "
                  "machine's memory)");
  add_render_options(sub, args->render, false);
}

void run(Args* args) {
  if (args->threads > 0) set_default_threads(args->threads);
  args->render.memory.source = "--max-memory";
  if (!args->max_memory.empty()) {
    const auto bytes = parse_byte_size(args->max_memory);
    if (!bytes) throw Error("--max-memory " + args->max_memory + ": expected a size such as 8G");
    args->render.memory.limit_bytes = *bytes;
  }
  check_render_args(args->render);
  std::size_t first = args->steps.empty() ? 0 : args->steps.front(), last = first;
  for (std::size_t t : args->steps) {
    first = std::min(first, t);
    last = std::max(last, t);
  }
  const Sequence de = read_steps(args->file, first, last);
  std::optional<Sequence> ie;
  if (!args->ie.empty()) ie = read_steps(args->ie, first, last);
  const RenderArgs& ra = args->render;
  RenderOptions slice = render_options(ra), ray = slice;
  slice.method = RenderMethod::Slice;
  ray.method = RenderMethod::RayCast;
  StepFieldOptions hr = step_field_options(ra), gr = hr;
  if (!hr.hierarchy) hr.hierarchy = HierarchyType::Bsp;  // HR needs a hierarchy
  gr.hierarchy = std::nullopt;
  StepFieldBuilder hr_de(hr), gr_de(gr), hr_ie(hr);
  const auto backend = make_render_backend(ra.backend);

  std::printf("bench_render: %s%s%s\n", args->file.c_str(), ie ? ", IE " : "", args->ie.c_str());
  std::printf("backend: %s; CPU: %d threads, %s (%u hardware threads)\n",
              backend->description().c_str(), default_threads(), cpu_model().c_str(),
              std::thread::hardware_concurrency());
  std::printf(
      "viewport %dx%d, %d slices / %d ray samples, hierarchy %s (M_max %d, L_max %d), "
      "P-frame cache %s, tf %s, early termination at %.2f\n",
      slice.width, slice.height, slice.samples, ray.samples, to_string(*hr.hierarchy),
      hr.max_per_cell, hr.max_level, hr.use_cache ? "on" : "off", ra.tf.c_str(),
      slice.termination_opacity);
  std::printf("paper: GeForce GTX 295, 600x600, 256 slices / 256 ray samples\n");
  std::printf("load average at start: %s (fps fall when other work shares the cores)\n\n",
              load_average().c_str());
  const std::string header = fmt::format(
      "{:<6} {:>5} {:>4} {:>6} {:>6} {:>11} {:>11} {:>11} {:>11} {:>11}\n", "", "step", "type",
      "fn DE", "fn IE", "GR-DE slc", "HR-DE slc", "GR-DE ray", "HR-DE ray", "HR-IE slc");
  std::string table = header, details;
  for (std::size_t t : args->steps) {
    const Scene scene = make_scene(ra, de, t, t);
    const StepField g = gr_de.build(de, t), h = hr_de.build(de, t);
    const Timing gs = time_render(*backend, scene, g.field, slice, args->min_seconds);
    const Timing hs = time_render(*backend, scene, h.field, slice, args->min_seconds);
    const Timing gray = time_render(*backend, scene, g.field, ray, args->min_seconds);
    const Timing hray = time_render(*backend, scene, h.field, ray, args->min_seconds);
    std::string ie_functions = "-", ie_fps = "-";
    std::optional<Timing> is;
    if (ie) {
      const StepField i = hr_ie.build(*ie, t);
      is = time_render(*backend, scene, i.field, slice, args->min_seconds);
      ie_functions = std::to_string(i.functions);
      ie_fps = fmt::format("{:.2f}", is->fps);
    }
    table += fmt::format(
        "{:<6} {:>5} {:>4} {:>6} {:>6} {:>11.2f} {:>11.2f} {:>11.2f} {:>11.2f} {:>11}\n", "ours", t,
        h.type == FrameType::I ? "I" : "P", h.functions, ie_functions, gs.fps, hs.fps, gray.fps,
        hray.fps, ie_fps);
    for (const PaperRow& p : kPaper)
      if (p.step == t)
        table += fmt::format(
            "{:<6} {:>5} {:>4} {:>6} {:>6} {:>11.1f} {:>11.1f} {:>11.1f} {:>11.1f} {:>11.1f}\n",
            "paper", p.step, p.type, p.de, p.ie, p.fps[0], p.fps[1], p.fps[2], p.fps[3], p.fps[4]);
    details += fmt::format(
        "step {}: HR/GR speed-up slice {:.1f}x, ray casting {:.1f}x; "
        "field build GR {:.3f} s, HR {:.3f} s (cache: {}; voxel lists "
        "{:.1f} functions per voxel)\n",
        t, hs.fps / gs.fps, hray.fps / gray.fps, g.seconds, h.seconds,
        h.type == FrameType::P ? h.cache.brief() : "not needed",
        double(h.field.voxel_list_entries()) / std::pow(double(h.field.index_size()), 3));
    auto line = [&](const char* name, const Timing& x) {
      // The GL backend counts nothing per sample: only its draw time is known.
      const std::string what =
          ra.backend == "gl" ? fmt::format("s={:.4f}", x.stats.seconds) : x.stats.brief();
      details += fmt::format("  {:<14} {:>3} runs  {}\n", name, x.runs, what);
    };
    line("GR-DE slice", gs);
    line("HR-DE slice", hs);
    line("GR-DE raycast", gray);
    line("HR-DE raycast", hray);
    if (is) line("HR-IE slice", *is);
  }
  std::printf("%s\n%s", table.c_str(), details.c_str());
  std::printf("load average at end: %s\n", load_average().c_str());
}

}  // namespace
}  // namespace funcvol::cli

int main(int argc, char** argv) {
  using namespace funcvol;
  CLI::App app{
      "frames per second of slicing and ray casting, global and hierarchical (paper "
      "Table 3), beside the paper's tornado rows; prints figures, asserts nothing"};
  cli::Args args;
  cli::add_options(&app, &args);
  try {
    app.parse(argc, argv);
    cli::run(&args);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 1;
  }
  return 0;
}

// funcvol gen tornado|gaussians|turbulence|heating --size N --steps T -o DIR [--format raw|vti]
// [--seed S] [--time-scale S]
#include <fmt/format.h>

#include <cstdio>

#include <memory>

#include "commands.h"
#include "funcvol/data/generators.h"
#include "funcvol/io/raw_series.h"
#include "funcvol/io/vtk_writer.h"
#include "progress.h"

namespace funcvol::cli {

void add_gen(CLI::App& app, const Globals& globals) {
  struct Args {
    bool force = false;
    std::string which, out, format = "raw";
    int size = 32, steps = 100;
    std::uint64_t seed = 1;
    double time_scale = 1;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "gen",
      "write a built-in data set: the paper's tornado, synthetic turbulence (vorticity "
      "magnitude of random Fourier modes, Kolmogorov spectrum), moving Gaussians with known "
      "parameters, or a room heating up (slowly varying temperature)");
  sub->add_option("dataset", args->which, "tornado | turbulence | gaussians | heating")
      ->required()
      ->check(CLI::IsMember({"tornado", "turbulence", "gaussians", "heating"}));
  sub->add_option("--size", args->size, "grid points per axis (n³ points on [0,1]³)")
      ->capture_default_str()
      ->check(CLI::Range(2, 2048));
  sub->add_option("--steps", args->steps, "time steps t = 0 … steps−1")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  sub->add_option("--seed", args->seed, "random modes of the turbulence (same seed, same data)")
      ->capture_default_str();
  sub->add_option("--time-scale", args->time_scale,
                  "tornado and heating: step i is the formula at time i·S (0.1: ten times slower; "
                  "0: still)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  sub->add_option("-o,--output", args->out, "output directory")->required();
  sub->add_option("--format", args->format, "raw (series.json + float32) or vti (.vti + .pvd)")
      ->capture_default_str()
      ->check(CLI::IsMember({"raw", "vti"}));
  sub->add_flag("-f,--force", args->force, "overwrite an existing output");
  sub->callback([args, &globals] {
    const Generator which = args->which == "tornado"      ? Generator::Tornado
                            : args->which == "turbulence" ? Generator::Turbulence
                            : args->which == "heating"    ? Generator::Heating
                                                          : Generator::Gaussians;
    if (args->time_scale != 1 && which != Generator::Tornado && which != Generator::Heating)
      throw OptionError("time_scale", "applies to tornado and heating only");
    // One step in memory: positions, values, gradients and the generator's own arrays.
    const std::uint64_t n = std::uint64_t(args->size);
    globals.memory().require(checked_mul(n * n * n, 48),
                             fmt::format("gen {} --size {}", args->which, args->size));
    auto series = generated_series(which, args->size, args->steps, args->seed, args->time_scale);
    const std::string field = series->field_name();
    Progress progress("gen", series->step_count());
    if (args->format == "raw") {
      Samples first = series->read_step(0);
      RawSeriesWriter writer(args->out, field, first.points, args->force);
      for (std::size_t t = 0; t < series->step_count(); ++t) {
        Samples s = t == 0 ? first : series->read_step(t);
        writer.write_step(s.time, s.values);
        progress.update(t + 1);
      }
      writer.finish();
    } else {
      const std::filesystem::path dir(args->out);
      PvdExport writer(dir / (args->which + ".pvd"), args->force);
      for (std::size_t t = 0; t < series->step_count(); ++t) {
        Samples s = series->read_step(t);
        writer.add_step(s.time, *s.points->grid, s.values, field);
        progress.update(t + 1);
      }
      writer.finish();
    }
    progress.done();
    const std::uint64_t points = n * n * n;
    std::printf("%s: %s, %zu steps of %llu points (%d³ on [0,1]³), field %s, %s\n",
                args->out.c_str(), args->which.c_str(), series->step_count(),
                static_cast<unsigned long long>(points), args->size, field.c_str(),
                args->format == "raw" ? "raw series (series.json + float32)"
                                      : (args->which + ".pvd + .vti").c_str());
  });
}

}  // namespace funcvol::cli

// funcvol eval FILE --step T | --time T --points P -o OUT (.f32, .npy, .csv): values of
// f(t, x) in the data's own units at arbitrary points (world coordinates), at a step or at any
// time between the first step's and the last's (codec/continuous_time.h).
#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "funcvol/codec/continuous_time.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "funcvol/io/point_files.h"

namespace funcvol::cli {

void add_eval(CLI::App& app, const Globals& /*globals*/) {
  struct Args {
    bool force = false;
    std::string file, points, out;
    std::size_t step = 0;
    double time = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("eval", "evaluate an encoding at arbitrary points");
  sub->add_option("file", args->file, ".fvol file")->required();
  CLI::Option* step =
      sub->add_option("--step", args->step, "time step index (one of --step, --time is required)");
  CLI::Option* time =
      sub->add_option("--time", args->time,
                      "a time in the series' units (the steps' time values), between steps too: "
                      "moving functions move, new ones fade in, removed ones out; across an "
                      "I-frame the two steps blend (one of --step, --time is required)");
  step->excludes(time);
  time->excludes(step);
  sub->add_option("--points", args->points,
                  "points (world coordinates): N×3 float32 (.f32), an (N, 3) float32/float64 "
                  ".npy, CSV with columns x, y, z in any order (as encode reads it), or a VTK "
                  "file's points")
      ->required();
  sub->add_option("-o,--output", args->out,
                  "values: N float32 (.f32), N float64 (.npy) or CSV x,y,z,value (.csv, "
                  "full precision)")
      ->required();
  sub->add_flag("-f,--force", args->force, "overwrite an existing output");
  sub->callback([args, step, time] {
    if (step->count() + time->count() != 1) throw Error("eval: give --step or --time");
    check_outputs({args->out}, {args->file, args->points}, args->force);
    // The file first (a bad step or time is named before the points are read).
    const Sequence sequence =
        time->count() ? read_sequence(args->file) : read_sequence_through(args->file, args->step);
    if (time->count()) {
      try {
        (void)locate_time(sequence, args->time);
      } catch (const Error& e) {
        throw Error(args->file + ": " + e.what());
      }
    }
    const std::vector<Vec3> points = read_points(args->points);
    const std::vector<double> values = time->count()
                                           ? evaluate_at_time(sequence, args->time, points)
                                           : sequence.evaluate(args->step, points);
    write_point_values(args->out, points, values, args->force);
  });
}

}  // namespace funcvol::cli

// funcvol export FILE --grid 64 -o OUT.pvd: the decoded field on a regular grid, one .vti per
// step and a .pvd that ParaView opens as a time series.
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "commands.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "funcvol/io/step_cursor.h"
#include "funcvol/io/vtk_writer.h"
#include "progress.h"

namespace funcvol::cli {

Grid export_grid(const SequenceInfo& info, int points_longest_axis) {
  if (points_longest_axis <= 0 && !info.grids.empty()) return info.grids.front();
  const int n = points_longest_axis > 0 ? points_longest_axis : 64;
  const Box3& b = info.world_bounds;
  const Vec3 e = b.extent();
  const double longest = std::max({e.x, e.y, e.z});
  Grid g;
  g.origin = b.lo;
  for (int a = 0; a < 3; ++a) {
    g.dims[a] = longest > 0 ? std::max(2, int(std::lround((n - 1) * e[a] / longest)) + 1) : 2;
    g.spacing[a] = e[a] > 0 ? e[a] / (g.dims[a] - 1) : 1.0;
  }
  return g;
}

void add_export(CLI::App& app, const Globals& globals) {
  struct Args {
    bool force = false;
    std::string file, out;
    int grid = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("export", "write the decoded field as .vti files + .pvd");
  sub->add_option("file", args->file, ".fvol file")->required();
  sub->add_option("--grid", args->grid,
                  "points along the longest axis (default: the input's grid, else 64)")
      ->check(CLI::Range(2, 2048));
  sub->add_option("-o,--output", args->out, "output .pvd")->required();
  sub->add_flag("-f,--force", args->force, "overwrite existing outputs");
  sub->callback([args, &globals] {
    check_outputs({args->out}, {args->file}, args->force);
    StepCursor cursor(args->file);
    const Grid grid = export_grid(cursor.info(), args->grid);
    // evaluate_grid's doubles, their float copy and VTK's array: 24 bytes per node.
    const MemoryBudget memory = globals.memory();
    memory.require(checked_mul(grid_node_count(grid.dims, args->file + ": grid"), 24),
                   args->file + ": exporting a " + std::to_string(grid.dims[0]) + "×" +
                       std::to_string(grid.dims[1]) + "×" + std::to_string(grid.dims[2]) + " grid");
    const std::string field = cursor.info().field.empty() ? "value" : cursor.info().field;
    PvdExport writer(args->out, args->force);
    Progress progress("export", cursor.steps());
    for (std::size_t t = 0; t < cursor.steps(); ++t) {
      const Sequence& sequence = cursor.advance(t);
      const auto values = sequence.evaluate_grid(t, grid, memory);
      const std::vector<float> as_float(values.begin(), values.end());
      writer.add_step(sequence.frames[t].time, grid, as_float, field);
      progress.update(t + 1);
    }
    writer.finish();
  });
}

}  // namespace funcvol::cli

// funcvol export FILE -o OUT.pvd: the decoded field for ParaView, one file per step in OUT/ and a
// .pvd that opens as a time series. On a regular grid (--grid, default the input's grid, else 64
// along the longest axis) as .vti; or on the user's own mesh (--mesh INPUT: the VTK files or the
// series the file was encoded from), each step written with the step's points and cells in the
// mesh file's own type, the decoded array named after the field, and with --error-of INPUT the
// signed error decoded − input at every point.
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "commands.h"
#include "funcvol/core/error.h"
#include "funcvol/core/step_selection.h"
#include "funcvol/io/container.h"
#include "funcvol/io/series_reader.h"
#include "funcvol/io/step_cursor.h"
#include "funcvol/io/vtk_writer.h"
#include "progress.h"

namespace funcvol::cli {

Grid export_grid(const SequenceInfo& info, int points_longest_axis) {
  if (points_longest_axis <= 0 && !info.grids.empty()) return info.grids.front();
  return proportional_grid(info.world_bounds, info.domain,
                           points_longest_axis > 0 ? points_longest_axis : 64);
}

namespace {

struct Args {
  bool force = false;
  std::string file, out, mesh, error_of, field, steps;
  int grid = 0;
};

// The steps of the mesh (or error) input that go with the file's steps: one step for all, or
// as many as the file has.
std::size_t input_step(const Series& series, const std::string& spec, std::size_t file_steps,
                       std::size_t t) {
  if (series.step_count() == 1) return 0;
  if (series.step_count() != file_steps)
    throw Error(spec + ": " + std::to_string(series.step_count()) + " steps, the file has " +
                std::to_string(file_steps) + " (give one mesh for every step, or the series)");
  return t;
}

struct MeshReport {
  double max_error = 0, max_relative = 0;  // |decoded − input|, in data units and of the range
};

void export_command(const Args& args, const Globals& globals) {
  if (!args.out.ends_with(".pvd"))
    throw Error("-o " + args.out +
                ": export writes a .pvd and one file per step in a folder "
                "beside it; name the output " +
                std::filesystem::path(args.out).replace_extension(".pvd").filename().string());
  const std::string mesh_spec = args.mesh.empty() ? args.error_of : args.mesh;
  std::vector<std::string> inputs{args.file};
  if (!mesh_spec.empty()) inputs.push_back(mesh_spec);
  if (!args.error_of.empty()) inputs.push_back(args.error_of);
  check_outputs({args.out}, inputs, args.force);
  StepCursor cursor(args.file);
  const std::vector<std::size_t> steps =
      args.steps.empty() ? parse_steps("0:" + std::to_string(cursor.steps() - 1), cursor.steps())
                         : parse_steps(args.steps, cursor.steps());
  const std::string field = cursor.info().field.empty() ? "value" : cursor.info().field;
  const std::string read_field = args.field.empty() ? cursor.info().field : args.field;
  const MemoryBudget memory = globals.memory();
  PvdExport writer(args.out, args.force);
  Progress progress("export", steps.size());
  std::string kind = ".vti";

  if (mesh_spec.empty()) {
    const Grid grid = export_grid(cursor.info(), args.grid);
    // evaluate_grid's doubles, their float copy and VTK's array: 24 bytes per node.
    memory.require(checked_mul(grid_node_count(grid.dims, args.file + ": grid"), 24),
                   args.file + ": exporting a " + std::to_string(grid.dims[0]) + "×" +
                       std::to_string(grid.dims[1]) + "×" + std::to_string(grid.dims[2]) + " grid");
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const std::size_t t = steps[k];
      const Sequence& sequence = cursor.advance(t);
      const auto values = sequence.evaluate_grid(t, grid, memory);
      const std::vector<float> as_float(values.begin(), values.end());
      writer.add_step(sequence.frames[t].time, grid, as_float, field);
      progress.update(k + 1);
    }
  } else {
    // The mesh's values are needed only where it is also the input the error is measured on.
    ReadOptions mesh_options{read_field};
    mesh_options.points_only = mesh_spec != args.error_of;
    auto mesh = open_series(mesh_spec, mesh_options);
    std::unique_ptr<Series> truth;
    if (!args.error_of.empty())
      truth = args.error_of == mesh_spec ? nullptr
                                         : open_series(args.error_of, ReadOptions{read_field});
    MeshReport report;
    kind.clear();
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const std::size_t t = steps[k];
      const Sequence& sequence = cursor.advance(t);
      const Samples at = mesh->read_step(input_step(*mesh, mesh_spec, cursor.steps(), t));
      const std::vector<double> decoded = sequence.evaluate(t, at.points->positions);
      std::vector<float> error;
      if (!args.error_of.empty()) {
        // The data of step t: one step of input serves a file of one step only.
        const Series& source = truth ? *truth : *mesh;
        if (source.step_count() != cursor.steps())
          throw Error(args.error_of + ": " + std::to_string(source.step_count()) +
                      " steps, the file has " + std::to_string(cursor.steps()) +
                      " (--error-of needs the series the file was encoded from)");
        const Samples given = truth ? truth->read_step(t) : at;
        if (given.size() != decoded.size())
          throw Error(args.error_of + ": step " + std::to_string(t) + " has " +
                      std::to_string(given.size()) + " values for the mesh's " +
                      std::to_string(decoded.size()) + " points");
        if (truth && given.points->positions != at.points->positions)
          throw Error(args.error_of + ": step " + std::to_string(t) +
                      ": its points are not the mesh's (same count, other places or order); "
                      "give the series the mesh came from");
        float lo = given.values.empty() ? 0.f : given.values.front(), hi = lo;
        for (float v : given.values) lo = std::min(lo, v), hi = std::max(hi, v);
        error.resize(decoded.size());
        double worst = 0;
        for (std::size_t i = 0; i < decoded.size(); ++i) {
          const double e = decoded[i] - double(given.values[i]);
          error[i] = float(e);
          worst = std::max(worst, std::abs(e));
        }
        report.max_error = std::max(report.max_error, worst);
        if (hi > lo) report.max_relative = std::max(report.max_relative, worst / double(hi - lo));
      }
      const std::vector<float> as_float(decoded.begin(), decoded.end());
      MeshValues values;
      values.mesh_file = at.mesh_file;
      values.cell_data = at.cell_data;
      values.positions = at.points->positions;
      values.decoded = as_float;
      values.error = error;
      values.name = field;
      const std::string written = writer.add_mesh_step(sequence.frames[t].time, values);
      const std::string extension = std::filesystem::path(written).extension().string();
      if (kind.find(extension) == std::string::npos) kind += (kind.empty() ? "" : "/") + extension;
      progress.update(k + 1);
    }
    writer.finish();
    progress.done();
    std::printf("%s: %zu steps on the mesh of %s (%s in %s/), array %s%s\n", args.out.c_str(),
                steps.size(), mesh_spec.c_str(), kind.c_str(), writer.folder().string().c_str(),
                field.c_str(),
                args.error_of.empty()
                    ? ""
                    : fmt::format(" and {}_error: max |error| {:.6g} ({:.4g} of the step's range)",
                                  field, report.max_error, report.max_relative)
                          .c_str());
    return;
  }
  writer.finish();
  progress.done();
  std::printf("%s: %zu steps on a grid (%s in %s/), array %s\n", args.out.c_str(), steps.size(),
              kind.c_str(), writer.folder().string().c_str(), field.c_str());
}

}  // namespace

void add_export(CLI::App& app, const Globals& globals) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "write the decoded field for ParaView: a .pvd and one .vti per step (a grid), or "
      "the user's own mesh with the decoded field (--mesh)");
  sub->add_option("file", args->file, ".fvol file")->required();
  auto* grid = sub->add_option("--grid", args->grid,
                               "points along the longest axis (default: the input's grid, else 64)")
                   ->check(CLI::Range(2, 2048));
  sub->add_option("--mesh", args->mesh,
                  "write each step on this mesh instead of a grid: a VTK file (.vtu .vtp .vts .vtr "
                  ".vti .vtk; used for every step) or the series the file was encoded from "
                  "(.pvd, directory, glob: step t on step t's file; raw or CSV: a point cloud; "
                  "default: none, a grid)")
      ->excludes(grid);
  sub->add_option("--error-of", args->error_of,
                  "also write NAME_error = decoded − input at every point, the input read from "
                  "this series (the data the file was encoded from; without --mesh, also the mesh; "
                  "default: none)")
      ->excludes(grid);
  sub->add_option("--field", args->field,
                  "the input's array to read with --mesh / --error-of (default: the file's field)");
  sub->add_option("--steps", args->steps,
                  "steps to write: A, A:B, A:B:S or comma lists of them (default: all)");
  sub->add_option("-o,--output", args->out, "output .pvd (the steps go into a folder beside it)")
      ->required();
  sub->add_flag("-f,--force", args->force, "overwrite existing outputs");
  sub->callback([args, &globals] { export_command(*args, globals); });
}

}  // namespace funcvol::cli

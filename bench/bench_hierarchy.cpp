// Paper §4.1–4.2: evaluation through the spatial hierarchy against brute force, per step of an
// .fvol file. Prints build time, cells, functions stored, and points evaluated per second for
// brute force (every function's support tested), the octree and the BSP tree, over the points of
// a lattice covering the domain (--lattice n per longest side), one point at a time and as a
// lattice (Hierarchy::evaluate_lattice, the path of `export` and the P-frame cache).
//
//   bench_hierarchy FILE.fvol [--steps 0,16,69] [--lattice 64] [--max-per-cell 32]
//                   [--max-level 6] [--threads N] [--evaluated]
//
// --evaluated: the hierarchy over all functions needed for the step (I-frame + P-frames) instead
// of the frame's own. Prints figures; asserts nothing on time. Checks that every path gives
// bit-identical values (exit 1 if not).
#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <string>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/io/container.h"
#include "funcvol/spatial/hierarchy.h"

using namespace funcvol;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
template <class F>
double timed(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return seconds_since(t0);
}
}  // namespace

int main(int argc, char** argv) try {
  std::string file, steps_arg = "0";
  int lattice = 64, threads = 0;
  bool evaluated = false;
  HierarchyOptions options;
  for (int i = 1; i < argc; ++i) {
    auto value = [&] {
      if (i + 1 >= argc) throw Error(std::string(argv[i]) + " needs a value");
      return std::string(argv[++i]);
    };
    if (!std::strcmp(argv[i], "--steps"))
      steps_arg = value();
    else if (!std::strcmp(argv[i], "--lattice"))
      lattice = std::stoi(value());
    else if (!std::strcmp(argv[i], "--max-per-cell"))
      options.max_per_cell = std::stoi(value());
    else if (!std::strcmp(argv[i], "--max-level"))
      options.max_level = std::stoi(value());
    else if (!std::strcmp(argv[i], "--threads"))
      threads = std::stoi(value());
    else if (!std::strcmp(argv[i], "--evaluated"))
      evaluated = true;
    else if (argv[i][0] == '-')
      throw Error(std::string("unknown option ") + argv[i]);
    else
      file = argv[i];
  }
  if (file.empty()) throw Error("usage: bench_hierarchy FILE.fvol [--steps 0,16] [--lattice 64]");
  set_default_threads(threads);
  const Sequence seq = read_sequence(file);
  options.cutoff = seq.info.settings.cutoff;
  Box3 domain;
  domain.expand(seq.info.domain.unit_from_world(seq.info.world_bounds.lo));
  domain.expand(seq.info.domain.unit_from_world(seq.info.world_bounds.hi));
  const Vec3 e = domain.extent();
  const double h = std::max({e.x, e.y, e.z}) / (lattice - 1);
  const std::array<int, 3> dims{int(e.x / h) + 1, int(e.y / h) + 1, int(e.z / h) + 1};
  std::vector<Vec3> points;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) points.push_back(domain.lo + Vec3{i * h, j * h, k * h});
  fmt::print("{}: {} points per evaluation ({}×{}×{} lattice), {} threads, M_max {}, L_max {}\n",
             file, points.size(), dims[0], dims[1], dims[2], resolve_threads(threads),
             options.max_per_cell, options.max_level);
  fmt::print(
      "{:>5} {:>2} {:>9} | {:>7} {:>7} {:>9} {:>8} | {:>7} {:>7} {:>9} {:>8} | {:>8} {:>8}"
      " {:>8} {:>8}\n",
      "step", "IP", "functions", "oct_cells", "oct_ms", "oct_store", "oct_Mpt/s", "bsp_cells",
      "bsp_ms", "bsp_store", "bsp_Mpt/s", "brute", "lattice", "bsp/brute", "lat/brute");
  int mismatches = 0;
  std::size_t start = 0;
  while (start <= steps_arg.size()) {
    std::size_t end = steps_arg.find(',', start);
    if (end == std::string::npos) end = steps_arg.size();
    const std::size_t t = std::stoul(steps_arg.substr(start, end - start));
    start = end + 1;
    if (t >= seq.size()) throw Error(fmt::format("{}: step {} out of range", file, t));
    const std::vector<Gaussian> functions =
        evaluated ? seq.functions_for(t) : seq.frames[t].functions;
    std::vector<double> brute(points.size()), lattice_values;
    const double brute_s = timed([&] {
      parallel_blocks(points.size(), [&](std::size_t b0, std::size_t b1, std::size_t) {
        for (std::size_t i = b0; i < b1; ++i)
          brute[i] = evaluate_sum(functions, points[i], options.cutoff);
      });
    });
    std::array<std::vector<double>, 3> axes;
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < dims[a]; ++i) axes[a].push_back(domain.lo[a] + i * h);
    const double lattice_s = timed(
        [&] { lattice_values = Hierarchy(functions, domain, options).evaluate_lattice(axes); });
    mismatches += lattice_values != brute;
    struct Row {
      HierarchyStats stats;
      double build_s, eval_s;
    };
    auto run = [&](HierarchyType type) {
      HierarchyOptions o = options;
      o.type = type;
      Row row{};
      std::optional<Hierarchy> hier;
      row.build_s = timed([&] { hier.emplace(functions, domain, o); });
      std::vector<double> values(points.size());
      row.eval_s = timed([&] { hier->evaluate(points, values); });
      row.stats = hier->stats();
      mismatches += values != brute;
      return row;
    };
    const Row oct = run(HierarchyType::Octree), bsp = run(HierarchyType::Bsp);
    const double n = double(points.size()) / 1e6;
    fmt::print(
        "{:>5} {:>2} {:>9} | {:>9} {:>7.2f} {:>9} {:>9.2f} | {:>9} {:>7.2f} {:>9} {:>9.2f} |"
        " {:>8.2f} {:>8.2f} {:>8.1f}× {:>7.2f}×\n",
        t, seq.frames[t].type == FrameType::I ? "I" : "P", functions.size(), oct.stats.cells,
        oct.build_s * 1e3, oct.stats.functions_stored, n / oct.eval_s, bsp.stats.cells,
        bsp.build_s * 1e3, bsp.stats.functions_stored, n / bsp.eval_s, n / brute_s, n / lattice_s,
        brute_s / bsp.eval_s, brute_s / lattice_s);
  }
  fmt::print(
      "(Mpt/s = million points evaluated per second; oct_ms/bsp_ms = build; lattice = BSP "
      "evaluate_lattice incl. build, Mpt/s)\n");
  if (mismatches) {
    fmt::print(stderr, "bench_hierarchy: {} evaluations differ from brute force\n", mismatches);
    return 1;
  }
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "bench_hierarchy: {}\n", e.what());
  return 1;
}

// funcvol hierarchy FILE [--step T | --all] [--type bsp|octree] [--max-per-cell M] [--max-level L]
// [--json]: the spatial hierarchy the renderer builds per step (paper §4.1–4.2, Table 2): cells,
// functions stored with duplicates, max and mean per cell, packed texture bytes.
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "funcvol/io/step_cursor.h"
#include "funcvol/spatial/hierarchy.h"

namespace funcvol::cli {

void add_hierarchy(CLI::App& app, const Globals& globals) {
  struct Args {
    std::string file;
    std::optional<std::size_t> step;
    bool all = false;
    bool evaluated = false;
    std::string type = "bsp";
    HierarchyOptions options;
    int texture_width = 4096;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "hierarchy", "BSP tree / octree over each step's function supports (paper Table 2)");
  sub->add_option("file", args->file, ".fvol file")->required();
  auto* step = sub->add_option("--step", args->step, "one step (default: all steps)");
  sub->add_flag("--all", args->all, "every step, and the sums over steps (the default)")
      ->excludes(step);
  sub->add_option("--type", args->type, "bsp (paper) or octree (Jang et al. 2004)")
      ->capture_default_str()
      ->check(CLI::IsMember(choices<HierarchyType>()));
  sub->add_option("--max-per-cell", args->options.max_per_cell,
                  "M_max: split cells listing more functions")
      ->capture_default_str();
  sub->add_option("--max-level", args->options.max_level,
                  "L_max: at most this many splits per axis; index grid 2^L_max per side")
      ->capture_default_str();
  sub->add_option("--texture-width", args->texture_width, "T_max of the parameter textures")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  sub->add_flag("--evaluated", args->evaluated,
                "over all functions that evaluate the step (I-frame + P-frames), not only the "
                "frame's own (what is drawn with the P-frame cache)");
  sub->add_flag("--json", args->json, "one JSON object instead of a table");
  sub->callback([args, &globals] {
    args->options.type = parse_hierarchy_type(args->type);
    args->options.validate();
    StepCursor cursor(args->file);
    const SequenceInfo& info = cursor.info();
    args->options.cutoff = info.settings.cutoff;
    args->options.memory = globals.memory();
    const std::size_t steps = cursor.steps();
    if (args->step && *args->step >= steps)
      throw Error(fmt::format("{}: --step {} out of range ({})", args->file, *args->step,
                              steps_held_text(steps)));
    Box3 domain;
    domain.expand(info.domain.unit_from_world(info.world_bounds.lo));
    domain.expand(info.domain.unit_from_world(info.world_bounds.hi));

    std::string table =
        fmt::format("{:>5} {:>2} {:>9} {:>7} {:>9} {:>6} {:>8} {:>5} {:>11}\n", "step", "IP",
                    "functions", "cells", "stored", "max", "mean", "depth", "texture_KB");
    nlohmann::json rows = nlohmann::json::array();
    HierarchyStats total;
    const std::size_t first = args->step ? *args->step : 0;
    const std::size_t last = args->step ? *args->step : steps - 1;
    for (std::size_t t = first; steps && t <= last; ++t) {
      const Sequence& sequence = cursor.advance(t);
      const Frame& frame = sequence.frames[t];
      // --evaluated: every function step t sums (its group's frames up to t).
      const std::vector<Gaussian> group =
          args->evaluated ? sequence.functions_for(t) : std::vector<Gaussian>{};
      const Hierarchy h(args->evaluated ? std::span<const Gaussian>(group)
                                        : std::span<const Gaussian>(frame.functions),
                        domain, args->options);
      const HierarchyStats s = h.stats(args->texture_width);
      total.functions += s.functions;
      total.cells += s.cells;
      total.functions_stored += s.functions_stored;
      total.max_per_cell = std::max(total.max_per_cell, s.max_per_cell);
      total.depth = std::max(total.depth, s.depth);
      total.texture_bytes += s.texture_bytes;
      const char* ip = frame.type == FrameType::I ? "I" : "P";
      table += fmt::format("{:>5} {:>2} {:>9} {:>7} {:>9} {:>6} {:>8.2f} {:>5} {:>11.1f}\n", t, ip,
                           s.functions, s.cells, s.functions_stored, s.max_per_cell,
                           s.mean_per_cell, s.depth, double(s.texture_bytes) / 1024);
      rows.push_back({{"step", t},
                      {"frame", ip},
                      {"functions", s.functions},
                      {"cells", s.cells},
                      {"functions_stored", s.functions_stored},
                      {"max_per_cell", s.max_per_cell},
                      {"mean_per_cell", s.mean_per_cell},
                      {"depth", s.depth},
                      {"texture_bytes", s.texture_bytes}});
    }
    total.mean_per_cell = total.cells ? double(total.functions_stored) / double(total.cells) : 0;
    if (args->json) {
      const nlohmann::json j = {{"file", args->file},
                                {"type", to_string(args->options.type)},
                                {"max_per_cell_limit", args->options.max_per_cell},
                                {"max_level", args->options.max_level},
                                {"texture_width", args->texture_width},
                                {"evaluated", args->evaluated},
                                {"steps", rows.size()},
                                {"functions", total.functions},
                                {"cells", total.cells},
                                {"functions_stored", total.functions_stored},
                                {"max_per_cell", total.max_per_cell},
                                {"mean_per_cell", total.mean_per_cell},
                                {"depth", total.depth},
                                {"texture_bytes", total.texture_bytes},
                                {"per_step", rows}};
      std::printf("%s\n", j.dump(1).c_str());
      return;
    }
    std::printf("%s: %s, M_max %d, L_max %d, T_max %d%s\n", args->file.c_str(),
                to_string(args->options.type), args->options.max_per_cell, args->options.max_level,
                args->texture_width, args->evaluated ? ", all functions evaluated per step" : "");
    std::printf("%s", table.c_str());
    std::printf(
        "steps=%zu functions=%llu cells=%llu stored=%llu max=%llu mean=%.2f "
        "texture_bytes=%llu\n",
        rows.size(), static_cast<unsigned long long>(total.functions),
        static_cast<unsigned long long>(total.cells),
        static_cast<unsigned long long>(total.functions_stored),
        static_cast<unsigned long long>(total.max_per_cell), total.mean_per_cell,
        static_cast<unsigned long long>(total.texture_bytes));
  });
}

}  // namespace funcvol::cli

// The funcvol CLI: one file per subcommand; each registers itself on the app and calls only the
// library's public headers. Errors are funcvol::Error, caught in main.cpp.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "funcvol/codec/sequence.h"

namespace funcvol::cli {

void add_gen(CLI::App& app);
void add_encode(CLI::App& app);
void add_info(CLI::App& app);
void add_eval(CLI::App& app);
void add_export(CLI::App& app);
void add_verify(CLI::App& app);
void add_slice(CLI::App& app);
void add_hierarchy(CLI::App& app);
void add_render(CLI::App& app);
void add_bench_render(CLI::App& app);
void add_view(CLI::App& app);

// Options shared by subcommands that write: refuse to overwrite unless --force.
struct Common {
  bool force = false;
  int threads = 0;
};
Common& common();

// Throws Error "PATH: exists; use --force to overwrite" unless --force; call before any work.
void refuse_existing(const std::string& path);
// The grid `export` and `slice` sample: the input's grid by default, else points_longest_axis
// points along the longest side of the data's bounds.
Grid export_grid(const SequenceInfo& info, int points_longest_axis);

}  // namespace funcvol::cli

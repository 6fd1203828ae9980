// The funcvol CLI: one file per subcommand; each registers itself on the app and calls only the
// library's public headers. Errors are funcvol::Error, caught in main.cpp.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "funcvol/codec/sequence.h"
#include "funcvol/core/size_limits.h"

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
  std::string max_memory;  // --max-memory as given ("8G"); empty: half the machine's memory
  MemoryBudget memory() const;  // throws Error when max_memory does not parse
};
Common& common();

// Throws Error "PATH: exists; use --force to overwrite" unless --force, and refuses to replace
// anything but a regular file even with it (io/atomic_path.h); call before any work.
void refuse_existing(const std::string& path);
// refuse_existing() for each output, and refuses an output that is one of `inputs` or another
// output ("-o x.fvol --stats x.fvol"). Empty names are skipped.
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs);
// Adds a check to every unsigned option of `app` and its subcommands that refuses "-N".
void refuse_negative_unsigned(CLI::App& app);
// The grid `export` and `slice` sample: the input's grid by default, else points_longest_axis
// points along the longest side of the data's bounds.
Grid export_grid(const SequenceInfo& info, int points_longest_axis);

}  // namespace funcvol::cli

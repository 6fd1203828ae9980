// The funcvol CLI: one file per subcommand; each registers itself on the app and calls only the
// library's public headers. Errors are funcvol::Error, caught in main.cpp.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "funcvol/core/error.h"

#include "funcvol/codec/sequence.h"
#include "funcvol/core/encoding.h"
#include "funcvol/core/size_limits.h"

namespace funcvol::cli {

// The options before the subcommand, owned by main() and handed to every subcommand.
struct Globals {
  int threads = 0;              // --threads (0: all cores); main() gives it to OpenMP
  std::string max_memory;       // --max-memory as given ("8G"); empty: half the machine's memory
  MemoryBudget memory() const;  // throws Error when max_memory does not parse
};

void add_gen(CLI::App& app, const Globals& globals);
void add_encode(CLI::App& app, const Globals& globals);
void add_info(CLI::App& app, const Globals& globals);
void add_eval(CLI::App& app, const Globals& globals);
void add_export(CLI::App& app, const Globals& globals);
void add_verify(CLI::App& app, const Globals& globals);
void add_slice(CLI::App& app, const Globals& globals);
void add_hierarchy(CLI::App& app, const Globals& globals);
void add_render(CLI::App& app, const Globals& globals);
void add_view(CLI::App& app, const Globals& globals);

// Throws Error "PATH: exists; use --force to overwrite" unless `force`, and refuses to replace
// anything but a regular file even with it (io/atomic_path.h); call before any work.
void refuse_existing(const std::string& path, bool force);
// refuse_existing() for each output, and refuses an output that is one of `inputs` or another
// output ("-o x.fvol --stats x.fvol"). Empty names are skipped.
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs,
                   bool force);
// Adds a check to every unsigned option of `app` and its subcommands that refuses "-N".
void refuse_negative_unsigned(CLI::App& app);
// The names of E (core/encoding.h), for CLI::IsMember; and the value a checked name spells.
template <NamedEnum E>
std::vector<std::string> choices() {
  return {EnumNames<E>::names.begin(), EnumNames<E>::names.end()};
}
template <NamedEnum E>
E choice(const std::string& name) {
  return parse_choice<E>(name, "choice");
}
// The grid `export` and `slice` sample: the input's grid by default, else points_longest_axis
// points along the longest side of the data's bounds.
Grid export_grid(const SequenceInfo& info, int points_longest_axis);

}  // namespace funcvol::cli

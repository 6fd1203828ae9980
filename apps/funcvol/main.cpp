// funcvol: encode time-varying scattered volume data as Gaussian basis functions (Jang, Ebert,
// Gaither), inspect, evaluate, export and verify the encodings.
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <utility>

#include "commands.h"
#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/io/atomic_path.h"
#include "funcvol/io/interrupt_cleanup.h"

namespace funcvol::cli {
MemoryBudget Globals::memory() const {
  MemoryBudget budget;
  budget.source = "--max-memory";
  if (max_memory.empty()) return budget;
  const auto bytes = parse_byte_size(max_memory);
  if (!bytes)
    throw Error("--max-memory " + max_memory + ": expected a size such as 8G, 512M or 1.5GiB");
  budget.limit_bytes = *bytes;
  return budget;
}
void refuse_existing(const std::string& path, bool force) {
  if (!path.empty()) check_replaceable(path, OutputKind::File, force);
}
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs,
                   bool force) {
  std::vector<std::filesystem::path> in(inputs.begin(), inputs.end());
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].empty()) continue;
    refuse_input_as_output(outputs[i], in);  // first: --force would not help
    refuse_existing(outputs[i], force);
    std::error_code ec;
    const auto a = std::filesystem::weakly_canonical(outputs[i], ec);
    for (std::size_t j = 0; j < i; ++j) {
      std::error_code ec_j;
      if (!outputs[j].empty() && !ec && std::filesystem::weakly_canonical(outputs[j], ec_j) == a &&
          !ec_j)
        throw Error(outputs[i] + ": named as two outputs (" + outputs[j] +
                    "); each output needs its own file");
    }
  }
}
void refuse_negative_unsigned(CLI::App& app) {
  // CLI11 reads "-1" into an unsigned option as 2⁶⁴ − 1 (render --step -1 then ran forever).
  static const CLI::Validator non_negative(
      [](std::string& text) -> std::string {
        const std::size_t first = text.find_first_not_of(" \t");
        if (first != std::string::npos && text[first] == '-') return "must not be negative";
        return {};
      },
      "", "NON-NEGATIVE");
  for (CLI::Option* option : app.get_options())
    if (option->get_type_name().rfind("UINT", 0) == 0) option->check(non_negative);
  for (CLI::App* sub : app.get_subcommands({})) refuse_negative_unsigned(*sub);
}

// The CLI's flag for a library option (OptionError::option()), for messages.
std::string flag_of(const std::string& option) {
  static constexpr std::pair<std::string_view, std::string_view> kFlags[] = {
      {"e_th", "--error"},
      {"alpha", "--alpha"},
      {"gof", "--gof"},
      {"max_functions", "--max-functions"},
      {"coarse_levels", "--coarse-to-fine"},
      {"format_version", "--format-version"},
      {"quant_budget", "--quant-budget"},
      {"modes", "--modes"},
      {"time_scale", "--time-scale"},
      {"max_per_cell", "--max-per-cell"},
      {"max_level", "--max-level"},
      {"size", "--size"},
      {"steps", "--steps"},
      {"width", "--size"},
      {"samples", "--samples"},
      {"termination_opacity", "--termination"},
      {"resolution", "--cache-size"},
  };
  for (const auto& [name, flag] : kFlags)
    if (name == option) return std::string(flag);
  return {};
}

}  // namespace funcvol::cli

int main(int argc, char** argv) {
  using namespace funcvol;
  // First, before OpenMP or MPI start threads: they inherit the blocked signals.
  install_interrupt_cleanup();
  CLI::App app{"funcvol " FUNCVOL_VERSION
               " — time-varying volume data as sums of ellipsoidal Gaussians (I/P-frames)"};
  app.set_version_flag("--version", FUNCVOL_VERSION);
  app.require_subcommand(1);
  app.fallthrough();
  cli::Globals globals;
  app.add_option("--threads", globals.threads,
                 "threads to use (0: OMP_NUM_THREADS if set, else all cores)")
      ->check(CLI::Range(0, 1024));
  app.add_option("--max-memory", globals.max_memory,
                 "largest grid, cache, image or tree one step may allocate (8G, 512M; default: "
                 "half the machine's memory); larger requests are refused before any work");
  cli::add_gen(app, globals);
  cli::add_encode(app, globals);
  cli::add_info(app, globals);
  cli::add_eval(app, globals);
  cli::add_export(app, globals);
  cli::add_verify(app, globals);
  cli::add_slice(app, globals);
  cli::add_hierarchy(app, globals);
  cli::add_render(app, globals);
  cli::add_view(app, globals);
  cli::refuse_negative_unsigned(app);
  // Subcommands run from their callbacks, inside parse().
  app.parse_complete_callback([&globals] {
    if (globals.threads > 0) set_default_threads(globals.threads);  // else OMP_NUM_THREADS or all
    (void)globals.memory();  // a malformed --max-memory fails before any subcommand runs
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; any other command-line problem exits 2.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "funcvol: out of memory; ask for less (a smaller grid, size or step "
                 "range) or lower --max-memory so the size is refused up front\n");
    return 1;
  } catch (const funcvol::OptionError& e) {
    const std::string flag = cli::flag_of(e.option());
    std::fprintf(stderr, "funcvol: %s%s\n", e.what(),
                 flag.empty() ? "" : (" (" + flag + ")").c_str());
    return 1;
  } catch (const funcvol::Error& e) {
    std::fprintf(stderr, "funcvol: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "funcvol: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}

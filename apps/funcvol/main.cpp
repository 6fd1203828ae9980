// funcvol: encode time-varying scattered volume data as Gaussian basis functions (Jang, Ebert,
// Gaither), inspect, evaluate, export and verify the encodings.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "commands.h"
#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/io/atomic_path.h"
#include "funcvol/io/interrupt_cleanup.h"
#include "omp_waits.h"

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
      {"abs_error", "--abs"},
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
      {"normalize", "--normalize"},
      {"norm", "--norm"},
      {"pframe_norm", "--pframe-norm"},
      {"temporal", "--temporal"},
      {"basis", "--basis"},
      {"axis_scale", "--axis-scale"},
      {"min_points_per_function", "--min-points-per-function"},
  };
  for (const auto& [name, flag] : kFlags)
    if (name == option) return std::string(flag);
  return {};
}

// Levenshtein distance, for "did you mean".
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The first word that is not a global option, when it names no subcommand: one line naming the
// nearest subcommand (within 3 edits) and the list; nothing when the command line is fine.
std::string unknown_command(const CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view word = argv[i];
    if (word == "--threads" || word == "--max-memory") {
      ++i;
      continue;
    }
    if (word.starts_with("-")) continue;
    std::string names, nearest;
    std::size_t best = 4;
    for (const CLI::App* sub : app.get_subcommands({})) {
      if (sub->get_name() == word) return {};
      names += (names.empty() ? "" : ", ") + sub->get_name();
      if (const std::size_t d = edit_distance(word, sub->get_name()); d < best) {
        best = d;
        nearest = sub->get_name();
      }
    }
    return "unknown command '" + excerpt(word) + "'" +
           (nearest.empty() ? "" : "; did you mean '" + nearest + "'?") + " (commands: " + names +
           ")";
  }
  return {};
}

}  // namespace funcvol::cli

int main(int argc, char** argv) {
  using namespace funcvol;
  // Before anything else: it may start this program again (omp_waits.h).
  cli::reexec_with_omp_waits(argv);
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
      ->capture_default_str()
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
  if (const std::string unknown = cli::unknown_command(app, argc, argv); !unknown.empty()) {
    std::fprintf(stderr, "funcvol: %s\n", unknown.c_str());
    return 2;
  }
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

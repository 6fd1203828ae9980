// funcvol: encode time-varying scattered volume data as Gaussian basis functions (Jang, Ebert,
// Gaither), inspect, evaluate, export and verify the encodings.
#include <cstdio>
#include <exception>

#include "commands.h"
#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"

namespace funcvol::cli {
Common& common() {
  static Common c;
  return c;
}
void refuse_existing(const std::string& path) {
  if (!path.empty() && !common().force && std::filesystem::exists(path))
    throw Error(path + ": exists; use --force to overwrite");
}
}  // namespace funcvol::cli

int main(int argc, char** argv) {
  using namespace funcvol;
  CLI::App app{"funcvol " FUNCVOL_VERSION
               " — time-varying volume data as sums of ellipsoidal Gaussians (I/P-frames)"};
  app.set_version_flag("--version", FUNCVOL_VERSION);
  app.require_subcommand(1);
  app.fallthrough();
  app.add_option("--threads", cli::common().threads, "threads to use (0 = all cores)")
      ->check(CLI::Range(0, 1024));
  cli::add_gen(app);
  cli::add_encode(app);
  cli::add_info(app);
  cli::add_eval(app);
  cli::add_export(app);
  cli::add_verify(app);
  cli::add_slice(app);
  cli::add_hierarchy(app);
  cli::add_render(app);
  cli::add_bench_render(app);
  cli::add_view(app);
  // Subcommands run from their callbacks, inside parse().
  app.parse_complete_callback([] { set_default_threads(cli::common().threads); });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; any other command-line problem exits 2.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const funcvol::Error& e) {
    std::fprintf(stderr, "funcvol: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "funcvol: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}

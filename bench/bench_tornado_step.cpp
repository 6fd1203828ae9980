// Paper Tables 1 and 3 need ~251–268 functions for one 32³ tornado step at e_th = 5 % of the
// maximum, at 0.83 s per function on 2009 hardware. This prints ours: functions, e_max, e_RMS and
// seconds for one step, single-threaded and with all threads, for the paper's basis and cost
// (axis-aligned, H1), the oriented basis with L2 (issue 2's target, ≤ 250 functions in ≤ 1 s), and
// the two mixed ones; `--l2`, `--oriented` or `--h1` pick one. Asserts nothing.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "funcvol/codec/encoder.h"
#include "funcvol/core/parallel.h"
#include "funcvol/data/generators.h"

using namespace funcvol;

int main(int argc, char** argv) {
  int size = 32, step = 0;
  struct Config {
    Basis basis;
    Norm norm;
  };
  std::vector<Config> configs = {{Basis::Axis, Norm::H1},
                                 {Basis::Oriented, Norm::L2},
                                 {Basis::Axis, Norm::L2},
                                 {Basis::Oriented, Norm::H1}};
  bool picked = false, pick_l2 = false, pick_oriented = false;
  bool dump = false;
  int only_threads = 0;  // 0: run with 1 thread and with all
  Normalize normalize = Normalize::Max;
  EncodeOptions options;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--size" && i + 1 < argc)
      size = std::atoi(argv[++i]);
    else if (a == "--step" && i + 1 < argc)
      step = std::atoi(argv[++i]);
    else if (a == "--l2")
      picked = pick_l2 = true;
    else if (a == "--h1")
      picked = true;
    else if (a == "--range")
      normalize = Normalize::Range;
    else if (a == "--window" && i + 1 < argc)
      options.tuning.window_scale = std::atof(argv[++i]);
    else if (a == "--iters" && i + 1 < argc)
      options.tuning.lm_iterations = std::atoi(argv[++i]);
    else if (a == "--joint" && i + 1 < argc)
      options.tuning.joint_neighbours = std::atoi(argv[++i]);
    else if (a == "--jiters" && i + 1 < argc)
      options.tuning.joint_iterations = std::atoi(argv[++i]);
    else if (a == "--jratio" && i + 1 < argc)
      options.tuning.joint_size_ratio = std::atof(argv[++i]);
    else if (a == "--threads" && i + 1 < argc)
      only_threads = std::atoi(argv[++i]);
    else if (a == "--prune-refit")
      options.tuning.prune_refit = true;
    else if (a == "--noprune")
      options.tuning.prune = false;
    else if (a == "--oriented")
      picked = pick_oriented = true;
    else if (a == "--dump")
      dump = true;
    else if (a == "--fit-points" && i + 1 < argc)
      options.tuning.max_fit_points = std::uint32_t(std::atoi(argv[++i]));
    else if (a == "--glen" && i + 1 < argc)
      options.tuning.gradient_length = std::atof(argv[++i]);
  }
  if (picked)
    configs = {{pick_oriented ? Basis::Oriented : Basis::Axis, pick_l2 ? Norm::L2 : Norm::H1}};
  auto series = generated_series(Generator::Tornado, size, step + 1);
  Samples s = series->read_step(std::size_t(step));
  options.settings.e_th = 0.05;
  options.settings.normalize = normalize;
  const Domain domain = Domain::fit(s.points->bounds());
  std::printf("tornado %d^3 step %d, normalize %s, e_th 5%%\n", size, step, to_string(normalize));
  std::printf("%-9s %-5s %-8s %9s %8s %8s %9s %9s %10s\n", "basis", "norm", "threads", "functions",
              "spikes", "e_max", "e_rms", "seconds", "ms/func");
  FitReport last;
  FitProfile last_profile;
  for (const Config& c : configs) {
    options.settings.basis = c.basis;
    options.settings.norm = c.norm;
    const char* basis = c.basis == Basis::Oriented ? "oriented" : "axis";
    for (int threads : {1, resolve_threads(0)}) {
      if (only_threads && threads != only_threads) continue;
      set_default_threads(threads);
      StepReport report;
      FitProfile profile;
      Frame f = encode_independent(s, domain, options, &report, &profile);
      last = report.fit;
      last_profile = profile;
      if (dump && threads == 1)
        for (const Gaussian& g : f.functions)
          std::fprintf(stderr, "%g %g %g %g %g %g %g %g %g %g %g\n", g.weight, g.center.x,
                       g.center.y, g.center.z, g.sigma.x, g.sigma.y, g.sigma.z, g.rotation.w,
                       g.rotation.x, g.rotation.y, g.rotation.z);
      std::printf("%-9s %-5s %-8d %9zu %8u %8.4f %9.5f %9.3f %10.3f\n", basis, to_string(c.norm),
                  threads, f.functions.size(), report.fit.spikes, f.stats.e_max_curr,
                  f.stats.e_rms_curr, f.stats.seconds,
                  1000 * f.stats.seconds / double(f.functions.size()));
    }
  }
  std::printf("last run: %u joint refinements, %u pruned, %.0f points per function\n",
              last.joint_fits, last.pruned,
              double(last.joint_points) / std::max(1u, last.functions + last.pruned));
  const FitProfile& p = last_profile;
  std::printf("last run: single LM %llu fits, %.1f iterations and %.0f points per fit\n",
              static_cast<unsigned long long>(p.lm_fits),
              double(p.lm_iterations) / double(std::max<std::uint64_t>(1, p.lm_fits)),
              double(p.lm_points) / double(std::max<std::uint64_t>(1, p.lm_fits)));
  std::printf(
      "last run: seconds by phase: single LM %.3f, add %.3f, joint gather %.3f, "
      "joint LM %.3f, joint apply %.3f, prune %.3f\n",
      p.seconds_single, p.seconds_add, p.seconds_joint_gather, p.seconds_joint_lm,
      p.seconds_joint_apply, p.seconds_prune);
  std::printf("paper: 251-268 functions, 0.83 s per function (2009, 8 cores)\n");
}

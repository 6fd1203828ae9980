// One I-frame (mode 3) of the synthetic turbulence (data/turbulence.h) — the stand-in for the
// paper's 128³ turbulent vortex (§5; Table 1: 339,748 functions over 80 steps with IE, ≈ 4,250
// per step). Prints functions, e_max, e_RMS, seconds and ms per function for one step. Issue 7's
// target on the 2-core development machine: a 128³ I-frame in ≤ 10 s. Asserts nothing.
//
//   bench_turbulence_step [--size 128] [--step 0] [--seed 1] [--threads T] [--l2]
//                         [--shells S] [--modes M] [--kmax CYCLES] [--error E]
//                         [--joint NEIGHBOURS] [--fit-points N] [--coarse LEVELS] …  (FitTuning,
//                         to see what costs)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "funcvol/codec/encoder.h"
#include "funcvol/core/memory.h"
#include "funcvol/core/parallel.h"
#include "funcvol/data/generators.h"
#include "funcvol/data/turbulence.h"

using namespace funcvol;

int main(int argc, char** argv) {
  int size = 128, step = 0, threads = 0;
  TurbulenceOptions turbulence;
  EncodeOptions options;
  options.settings.normalize = Normalize::Max;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool value = i + 1 < argc;
    if (a == "--size" && value)
      size = std::atoi(argv[++i]);
    else if (a == "--step" && value)
      step = std::atoi(argv[++i]);
    else if (a == "--seed" && value)
      turbulence.seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--threads" && value)
      threads = std::atoi(argv[++i]);
    else if (a == "--shells" && value)
      turbulence.shells = std::atoi(argv[++i]);
    else if (a == "--modes" && value)
      turbulence.modes_per_shell = std::atoi(argv[++i]);
    else if (a == "--kmax" && value)
      turbulence.k_max = turbulence.k_min * std::atof(argv[++i]);
    else if (a == "--error" && value)
      options.settings.e_th = std::atof(argv[++i]);
    else if (a == "--joint" && value)
      options.tuning.joint_neighbours = std::atoi(argv[++i]);
    else if (a == "--size-ratio" && value)
      options.tuning.joint_size_ratio = std::atof(argv[++i]);
    else if (a == "--joint-points" && value)
      options.tuning.joint_fit_points = std::uint32_t(std::atoi(argv[++i]));
    else if (a == "--joint-iterations" && value)
      options.tuning.joint_iterations = std::atoi(argv[++i]);
    else if (a == "--coarse" && value)
      options.settings.coarse_levels = std::atoi(argv[++i]);
    else if (a == "--min-cosine" && value)
      options.tuning.joint_min_cosine = std::atof(argv[++i]);
    else if (a == "--fit-points" && value)
      options.tuning.max_fit_points = std::uint32_t(std::atoi(argv[++i]));
    else if (a == "--l2")
      options.settings.norm = Norm::L2;
    else if (a == "--oriented")
      options.settings.basis = Basis::Oriented;
    else {
      std::fprintf(stderr, "bench_turbulence_step: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  set_default_threads(threads);
  const TurbulenceField field(turbulence);
  Samples s;
  s.points = std::make_shared<const PointSet>(PointSet::from_grid(unit_grid(size)));
  s.values = field.vorticity_magnitude(*s.points->grid, step);
  const Domain domain = Domain::fit(s.points->bounds());
  std::printf(
      "turbulence %d^3 step %d seed %llu (%d shells x %d modes, k_max/k_min %.3g), "
      "normalize max, norm %s, e_th %g, %d threads, joint %d, fit points %u\n",
      size, step, static_cast<unsigned long long>(turbulence.seed), turbulence.shells,
      turbulence.modes_per_shell, turbulence.k_max / turbulence.k_min,
      to_string(options.settings.norm), options.settings.e_th, resolve_threads(threads),
      options.tuning.joint_neighbours, options.tuning.max_fit_points);
  StepReport report;
  FitProfile profile;
  const Frame f = encode_independent(s, domain, options, &report, &profile);
  std::printf("%9s %8s %8s %9s %9s %10s %8s\n", "functions", "spikes", "e_max", "e_rms", "seconds",
              "ms/func", "peak_mb");
  std::printf("%9zu %8u %8.4f %9.5f %9.3f %10.3f %8.1f\n", f.functions.size(), report.fit.spikes,
              f.stats.e_max_curr, f.stats.e_rms_curr, f.stats.seconds,
              1000 * f.stats.seconds / double(std::max<std::size_t>(1, f.functions.size())),
              double(peak_resident_bytes()) / (1 << 20));
  std::printf(
      "%u joint refinements, %u pruned, %.0f points per function\n", report.fit.joint_fits,
      report.fit.pruned,
      double(report.fit.joint_points) / std::max(1u, report.fit.functions + report.fit.pruned));
  std::printf("single LM: %llu fits, %.1f iterations and %.0f points per fit\n",
              static_cast<unsigned long long>(profile.lm_fits),
              double(profile.lm_iterations) / double(std::max<std::uint64_t>(1, profile.lm_fits)),
              double(profile.lm_points) / double(std::max<std::uint64_t>(1, profile.lm_fits)));
  const FitProfile& fr = profile;
  std::printf(
      "seconds by phase: single LM %.2f, add %.2f, joint gather %.2f, joint LM %.2f, "
      "joint apply %.2f, prune %.2f\n",
      fr.seconds_single, fr.seconds_add, fr.seconds_joint_gather, fr.seconds_joint_lm,
      fr.seconds_joint_apply, fr.seconds_prune);
  std::printf("paper (vortex 128^3, Table 1): 339,748 functions / 80 steps IE = ~4,250 per step\n");
}

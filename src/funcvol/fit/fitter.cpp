// fit/fitter: the greedy loop and coarse to fine (see the header); its parts are in
// residual_field, initial_guess, single_fit, joint_refiner and pruner.
#include "funcvol/fit/fitter.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include "funcvol/fit/initial_guess.h"
#include "funcvol/fit/joint_refiner.h"
#include "funcvol/fit/phase_timer.h"
#include "funcvol/fit/pruner.h"
#include "funcvol/fit/single_fit.h"
#include "funcvol/fit/support_grid.h"

namespace funcvol {

namespace {

const FitOptions& validated(const FitOptions& options) {
  options.validate();
  return options;
}

}  // namespace

Fitter::Fitter(std::span<const Vec3> unit_positions, std::span<const double> targets,
               std::span<const Vec3f> target_gradients, const FitOptions& options,
               std::array<int, 3> grid_dims)
    : options_(validated(options)),
      quantiser_(options_.quantiser()),
      field_(unit_positions, targets, target_gradients, options_.norm, options_.cutoff, grid_dims),
      threshold_(options_.e_th * (1 - 1e-6)) {}

Fitter::Fitter(std::vector<Vec3>&& unit_positions, std::vector<double>&& targets,
               std::vector<Vec3f>&& target_gradients, const FitOptions& options,
               std::array<int, 3> grid_dims)
    : options_(validated(options)),
      quantiser_(options_.quantiser()),
      field_(std::move(unit_positions), std::move(targets), std::move(target_gradients),
             options_.norm, options_.cutoff, grid_dims),
      threshold_(options_.e_th * (1 - 1e-6)) {}

Fitter::Replacement Fitter::try_replace(const Gaussian& old) {
  using Kind = Replacement::Kind;
  const Box3 old_box = old.support(options_.cutoff);
  if (old_box.empty()) return {Kind::Remove, {}};
  {
    const ResidualField::Saved here = field_.save(old_box);
    if (field_.max_abs(here) < threshold_) return {};  // nothing to correct where old reaches
    field_.apply(old, -1);  // the residual without old: what the refit sees
    Replacement r{Kind::Replace, refine(old)};
    field_.restore(here);  // exactly as before
    if (std::memcmp(&r.g, &old, sizeof old) == 0) return {};
    Box3 box = old_box;
    const Box3 new_box = r.g.support(options_.cutoff);
    if (!new_box.empty()) box.expand(new_box.lo), box.expand(new_box.hi);
    const ResidualField::Saved before = field_.save(box);
    field_.apply(old, -1);
    const double without = field_.max_abs(before);
    double with_new = std::numeric_limits<double>::infinity();
    if (!new_box.empty()) {
      field_.add(r.g);
      with_new = field_.max_abs(before);
    }
    // A change costs bytes: take one only where it meets e_th on every point both reach (else
    // new functions inserted later correct what is left, as in a residual frame).
    if (with_new < threshold_ && with_new <= without) return r;  // state: old out, new in
    field_.restore(before);
    if (without < threshold_) {
      field_.apply(old, -1);
      return {Kind::Remove, {}};
    }
  }
  return {};
}

bool Fitter::try_swap(const Gaussian& old, const Gaussian& candidate, double allowance) {
  // Points neither function reaches keep their residual, which is all the test needs of them.
  const ResidualField::Term terms[2] = {{old, -1.0}, {candidate, 1.0}};
  const ResidualField::Trial t = field_.trial(terms, threshold_);
  if (!(t.max_abs < threshold_ && t.sum_sq_change <= allowance)) return false;
  field_.apply(terms);
  return true;
}

bool Fitter::try_add(const Gaussian& g) {
  const ResidualField::Term term[1] = {{g, 1.0}};
  if (!(field_.trial(term, threshold_).max_abs < threshold_)) return false;
  field_.apply(term);
  return true;
}

Gaussian Fitter::refine(const Gaussian& start) {
  return snap(fit_single(field_, warm_start(start, options_.cutoff, options_.tuning.window_scale),
                         options_, window_)
                  .g);
}

bool Fitter::fit_coarse(std::vector<Gaussian>& out, FitReport& report, FitProfile* profile) {
  const std::span<const Vec3> x = field_.positions();
  const std::span<const double> r = field_.residual();
  const std::span<const Vec3f> gr = field_.gradients();
  const std::size_t n = x.size();
  std::vector<Vec3> cx;
  std::vector<double> cy;
  std::vector<Vec3f> cg;
  std::array<int, 3> dims{0, 0, 0};
  const bool h1 = field_.h1();
  auto take = [&](std::size_t k, std::size_t slot) {
    cx[slot] = x[k];
    cy[slot] = r[k];
    if (h1) cg[slot] = gr[k];
  };
  if (on_grid()) {
    // Every second grid point per axis (indices divisible by 2), in grid order for the coarse
    // fitter's own grid check.
    // An axis of one point (a 2-D grid) stays one point; the others must keep ≥ 16.
    for (int a = 0; a < 3; ++a) {
      const std::size_t size = field_.grid()->axis[a].size();
      dims[a] = size == 1 ? 1 : int((size + 1) / 2);
      if (size > 1 && dims[a] < 16) return false;
    }
    const std::size_t count = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
    cx.resize(count), cy.resize(count);
    if (h1) cg.resize(count);
    for (std::size_t k = 0; k < n; ++k) {
      const GridCell& c = *field_.cell(k);
      if (c[0] % 2 || c[1] % 2 || c[2] % 2) continue;
      take(k, std::size_t(c[0] / 2) + std::size_t(dims[0]) * (std::size_t(c[1] / 2) +
                                                              std::size_t(dims[1]) * (c[2] / 2)));
    }
  } else {
    // Every 8th point in bucket order: spread evenly over space, like one level of a grid.
    if (n / 8 < 4096) return false;
    const std::size_t count = (n + 7) / 8;
    cx.resize(count), cy.resize(count);
    if (h1) cg.resize(count);
    for (std::size_t k = 0, slot = 0; k < n; k += 8, ++slot) take(k, slot);
    dims = {0, 0, 0};
  }
  FitOptions coarse = options_;
  coarse.coarse_levels = options_.coarse_levels - 1;
  Fitter level(std::move(cx), std::move(cy), std::move(cg), coarse, dims);
  const FitReport level_report = level.run(out, profile);  // adds its work to the profile
  report.joint_fits += level_report.joint_fits;
  report.joint_points += level_report.joint_points;
  report.pruned += level_report.pruned;
  return true;
}

FitReport Fitter::run(std::vector<Gaussian>& out, FitProfile* profile) {
  const auto t0 = std::chrono::steady_clock::now();
  FitReport report;
  const std::uint64_t cap = options_.max_functions ? options_.max_functions : field_.size();
  const std::size_t first = out.size();
  std::vector<char> frozen;  // spikes are not refined jointly
  // Supports of this run's non-spike functions, to find neighbours without scanning them all.
  SupportGrid supports(field_.index().bounds(), 16);
  auto support_of = [&](std::size_t j) { return out[j].support(options_.cutoff); };
  JointRefiner refiner(field_, options_, threshold_, window_, profile);
  if (options_.coarse_levels > 0 && !converged() && fit_coarse(out, report, profile)) {
    // The coarse level's functions, applied here, are where the greedy loop goes on from.
    PhaseTimer timer(phase_slot(profile, &FitProfile::seconds_add));
    for (std::size_t j = first; j < out.size(); ++j) {
      add(out[j]);
      frozen.push_back(0);  // a coarse level's one-point function spans fine points: refinable
      supports.insert(std::uint32_t(j), support_of(j));
    }
    report.functions = std::uint32_t(out.size() - first);
  }
  while (!converged()) {
    if (report.functions >= cap) {
      report.status = FitStatus::FunctionCap;
      break;
    }
    const std::size_t k = field_.top().point;
    const std::span<const double> r = field_.residual();
    const double r0 = std::abs(r[k]);
    SingleFit fit;
    {
      PhaseTimer timer(phase_slot(profile, &FitProfile::seconds_single));
      fit = fit_single(field_, initial_guess(field_, k, options_.tuning.window_scale), options_,
                       window_);
    }
    if (profile) {
      ++profile->lm_fits;
      profile->lm_iterations += std::uint64_t(fit.iterations);
      profile->lm_points += fit.points;
    }
    const Gaussian g = snap(fit.g);  // what a decoder gets (the fit itself when unquantised)
    bool use_spike = !(fit.cost_after < fit.cost_before) || !std::isfinite(fit.cost_after) ||
                     g.support(options_.cutoff).empty();
    if (!use_spike) {
      {
        PhaseTimer timer(phase_slot(profile, &FitProfile::seconds_add));
        add(g);
      }
      out.push_back(g);
      frozen.push_back(0);
      ++report.functions;
      const std::size_t i0 = out.size() - 1;
      std::vector<std::size_t> set = refiner.neighbours(out, first, g, i0, frozen, &supports);
      set.push_back(i0);
      std::vector<Box3> before_refit;
      for (std::size_t j : set) before_refit.push_back(j == i0 ? Box3{} : support_of(j));
      if (set.size() > 1)
        report.joint_fits += refiner.refit_group(out, set, nullptr, &report.joint_points);
      for (std::size_t s = 0; s < set.size(); ++s) {
        supports.erase(std::uint32_t(set[s]), before_refit[s]);
        supports.insert(std::uint32_t(set[s]), support_of(set[s]));
      }
      // LM may trade the peak for the gradients; if the peak barely moved, fix it directly so
      // every insertion makes progress.
      use_spike =
          std::abs(r[k]) > 0.9 * r0 && std::abs(r[k]) >= threshold_ && report.functions < cap;
    }
    if (use_spike) {
      Gaussian s = snap(spike(field_, k));
      add(s);
      out.push_back(s);
      frozen.push_back(1);
      ++report.functions;
      ++report.spikes;
    }
  }
  if (options_.tuning.prune && report.status == FitStatus::Converged) {
    PhaseTimer timer(phase_slot(profile, &FitProfile::seconds_prune));
    // No profile for the refits inside: pruning's gathers and applies are pruning's.
    JointRefiner pruning_refiner(field_, options_, threshold_, window_, nullptr);
    Pruner(field_, options_, threshold_, pruning_refiner).prune(out, first, frozen, report);
  }
  // A function whose |λ| ended at or below the cutoff is zero everywhere (truncated, gaussian.h):
  // it changes no point, so it goes (tornado 32³ × 100, DE: 3 of 6,488).
  for (std::size_t i = out.size(); i-- > first;) {
    if (!out[i].support(options_.cutoff).empty()) continue;
    out.erase(out.begin() + std::ptrdiff_t(i));
    frozen.erase(frozen.begin() + std::ptrdiff_t(i - first));
    ++report.pruned;
  }
  report.functions = std::uint32_t(out.size() - first);
  report.spikes = 0;
  for (char f : frozen) report.spikes += f;
  report.residual_max = residual_max();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace funcvol

#include "funcvol/codec/iframe_smoothing.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace funcvol {

std::string SmoothingReport::summary() const {
  return fmt::format(
      "I-frame smoothing: {} functions added; points over the target {} → {}; max |e(t) − "
      "e(t − 1)| {:.4g} → {:.4g}",
      functions, over_before, over_after, d_before, d_after);
}

namespace {

// Sizes tried for a function, in multiples of the point spacing: from one that reaches a point's
// neighbours only to one that covers a small feature.
constexpr double kSizes[] = {0.5, 0.75, 1.0, 1.5, 2.0, 3.0};
// Where a function leaves e(t) at the worst point: e(t − 1) within kInside·e_th, or kEdge of the
// target away from it.
constexpr double kInside = 0.95, kEdge = 0.9;

// Calls at(k) for every point k (bucket order) inside g's support.
template <class At>
void for_each_point(const ResidualField& field, const Gaussian& g, At&& at) {
  const Box3 box = g.support(field.cutoff());
  if (box.empty()) return;
  const std::span<const Vec3> x = field.positions();
  field.index().for_each_bucket(box, [&](std::size_t b) {
    for (std::size_t k = field.index().bucket_begin(b); k < field.index().bucket_end(b); ++k)
      if (box.contains(x[k])) at(k);
  });
}

}  // namespace

SmoothingReport smooth_iframe(Fitter& fitter, std::span<const float> previous_error,
                              double error_scale, double target, std::size_t max_added,
                              std::vector<Gaussian>& out) {
  const ResidualField& field = fitter.field();
  const std::size_t n = field.size();
  if (previous_error.size() != n)
    throw std::logic_error("smooth_iframe: e(t − 1) has " + std::to_string(previous_error.size()) +
                           " points, the fit " + std::to_string(n));
  if (!(target > 0) || !(error_scale > 0))
    throw std::logic_error("smooth_iframe: the target and the error's scale must be > 0");
  const std::vector<std::uint32_t>& order = field.index().order();
  const std::span<const double> r = field.residual();  // e(t), updated in place by try_add
  const std::span<const Vec3> x = field.positions();
  std::vector<float> previous(n);  // e(t − 1) in bucket order, normalised units
  for (std::size_t k = 0; k < n; ++k)
    previous[k] = float(double(previous_error[order[k]]) / error_scale);
  auto d_at = [&](std::size_t k) { return std::abs(r[k] - double(previous[k])); };

  SmoothingReport report;
  // Points over the target, to work through (listed[k]: k is in `over`).
  std::vector<std::uint32_t> over;
  std::vector<std::uint8_t> listed(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const double d = d_at(k);
    report.d_before = std::max(report.d_before, d);
    if (d > target) {
      over.push_back(std::uint32_t(k));
      listed[k] = 1;
    }
  }
  report.over_before = std::uint32_t(over.size());
  if (fitter.converged() && !over.empty()) {
    const double h = field.index().spacing();
    const std::size_t max_tries = 4 * over.size() + 16;
    struct Option {
      Gaussian g;
      double local;  // max |e(t) − e(t − 1)| over its support once it is added
    };
    std::vector<Option> options;
    for (std::size_t tries = 0; tries < max_tries && report.functions < max_added; ++tries) {
      // The worst listed point still over the target (ties: the first in bucket order).
      std::size_t worst = n;
      double d_worst = target;
      std::erase_if(over, [&](std::uint32_t k) {
        if (d_at(k) > target) return false;
        listed[k] = 0;
        return true;
      });
      for (std::uint32_t k : over)
        if (d_at(k) > d_worst) {
          d_worst = d_at(k);
          worst = k;
        }
      if (worst == n) break;
      // λ takes e(t) at the point to e(t − 1) (r − φ = previous there; kept inside e_th, which
      // the step before met in its own units, not necessarily in this step's), or only to the
      // target's edge, which disturbs the neighbours less.
      const double inside = kInside * fitter.threshold();
      const double z = r[worst] - std::clamp(double(previous[worst]), -inside, inside);
      const double lambdas[2] = {z, z - std::copysign(kEdge * target, z)};
      options.clear();
      for (double lambda : lambdas)
        for (double size : kSizes) {
          const float s = float(size * h);
          const Gaussian g = fitter.snap(Gaussian(float(lambda), to_float(x[worst]), {s, s, s}));
          if (g.weight == 0) continue;
          double local = 0;
          for_each_point(field, g, [&](std::size_t k) {
            local = std::max(local, std::abs(r[k] - g.value(x[k]) - double(previous[k])));
          });
          if (local < d_worst) options.push_back({g, local});
        }
      std::stable_sort(options.begin(), options.end(),
                       [](const Option& a, const Option& b) { return a.local < b.local; });
      bool added = false;
      for (const Option& o : options) {
        if (!fitter.try_add(o.g)) continue;
        out.push_back(o.g);
        ++report.functions;
        for_each_point(field, o.g, [&](std::size_t k) {
          if (!listed[k] && d_at(k) > target) {
            listed[k] = 1;
            over.push_back(std::uint32_t(k));
          }
        });
        added = true;
        break;
      }
      // The frame's D(t) cannot fall below this point's: functions for the others would be
      // bytes for nothing.
      if (!added) break;
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double d = d_at(k);
    report.d_after = std::max(report.d_after, d);
    report.over_after += d > target ? 1 : 0;
  }
  return report;
}

}  // namespace funcvol

#include "funcvol/codec/axis_spacing.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace funcvol {

namespace {

constexpr std::size_t kMaxSample = std::size_t(1) << 18;

// Rounds to two significant digits (a weight a user can type and read).
double two_digits(double v) {
  if (!(v > 0) || !std::isfinite(v)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(v)) - 1);
  return std::round(v / p) * p;
}

// The median gap between the distinct values of `c` (sorted here), merging values closer than
// `tolerance`; nullopt when the values are nearly all distinct or all equal.
std::optional<double> plane_gap(std::vector<double>& c, double tolerance) {
  std::sort(c.begin(), c.end());
  std::vector<double> gaps;
  double last = c.front();
  for (double v : c)
    if (v - last > tolerance) {
      gaps.push_back(v - last);
      last = v;
    }
  // A layered axis has several points per plane; a scattered one about one.
  if (gaps.empty() || 4 * (gaps.size() + 1) > c.size()) return std::nullopt;
  std::nth_element(gaps.begin(), gaps.begin() + std::ptrdiff_t(gaps.size() / 2), gaps.end());
  return gaps[gaps.size() / 2];
}

}  // namespace

double AxisSpacing::anisotropy() const {
  double lo = 0, hi = 0;
  for (const auto& s : unit)
    if (s && *s > 0) {
      lo = lo > 0 ? std::min(lo, *s) : *s;
      hi = std::max(hi, *s);
    }
  int known = 0;
  for (const auto& s : unit) known += s && *s > 0;
  return known >= 2 ? hi / lo : 1.0;
}

Vec3 AxisSpacing::equalising_scale(Vec3 current) const {
  double finest = 0;
  for (const auto& s : unit)
    if (s && *s > 0) finest = finest > 0 ? std::min(finest, *s) : *s;
  Vec3 out = current;
  for (int a = 0; a < 3; ++a)
    if (unit[a] && *unit[a] > 0) out[a] = two_digits(current[a] * finest / *unit[a]);
  return out;
}

std::string AxisSpacing::warning(double limit) const {
  const double ratio = anisotropy();
  if (!(ratio > limit)) return {};
  std::string spacings;
  static constexpr const char* kAxis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    if (unit[a])
      spacings += fmt::format("{}{} {:.3g}", spacings.empty() ? "" : ", ", kAxis[a], *unit[a]);
  const Vec3 fix = equalising_scale({1, 1, 1});
  return fmt::format(
      "the samples' spacing differs {:.0f}× between axes ({} in unit coordinates): axes in "
      "different units need about one function per point; weigh them with --axis-scale "
      "{:g},{:g},{:g} (or keep them, silencing this, with --axis-scale 1,1,1)",
      ratio, spacings, fix.x, fix.y, fix.z);
}

AxisSpacing axis_spacing(const PointSet& points, const Domain& domain) {
  AxisSpacing out;
  if (points.grid) {
    for (int a = 0; a < 3; ++a)
      if (points.grid->dims[a] > 1)
        out.unit[a] = points.grid->spacing[a] * domain.axis_scale[a] / domain.scale;
    return out;
  }
  const std::size_t n = points.size();
  if (n < 8) return out;
  std::vector<std::size_t> pick;
  if (n <= kMaxSample) {
    pick.resize(n);
    for (std::size_t i = 0; i < n; ++i) pick[i] = i;
  } else {
    std::mt19937_64 rng(12345);
    std::uniform_int_distribution<std::size_t> any(0, n - 1);
    pick.resize(kMaxSample);
    for (std::size_t& i : pick) i = any(rng);
  }
  const Box3 box = points.bounds();
  std::vector<double> c(pick.size());
  for (int a = 0; a < 3; ++a) {
    const double extent = box.extent()[a];
    if (!(extent > 0)) continue;
    for (std::size_t k = 0; k < pick.size(); ++k) c[k] = points.positions[pick[k]][a];
    if (const auto gap = plane_gap(c, 1e-6 * extent))
      out.unit[a] = *gap * domain.axis_scale[a] / domain.scale;
  }
  return out;
}

}  // namespace funcvol

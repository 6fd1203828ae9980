#include "funcvol/codec/encode_request.h"

#include <fmt/format.h>

#include <cmath>

#include "funcvol/core/error.h"

namespace funcvol {

namespace {

constexpr double kMinQuantBudgetTimesEth = 1.0 / 65536;  // b = β·e_th ≥ 2⁻¹⁶

template <NamedEnum E>
E choice(const std::string& name, const char* option) {
  if (const auto e = enum_from_string<E>(name)) return *e;
  throw OptionError(option, "'" + excerpt(name) + "' is not " + enum_choices<E>());
}

}  // namespace

EncodeOptions EncodeRequest::options() const {
  EncodeOptions o;
  EncoderSettings& s = o.settings;
  if (abs_error && !(*abs_error > 0 && std::isfinite(*abs_error)))
    throw OptionError("abs_error",
                      "must be a finite number > 0, got " + std::to_string(*abs_error));
  s.abs_error = abs_error.value_or(0);
  s.e_th = error ? *error : abs_error ? 0.0 : 0.05;
  // (FitOptions checks the range again, naming the cutoff; a user sets e_th, not the cutoff.)
  if (s.e_th > 0 && s.e_th < 1 && !(s.e_th > s.cutoff))
    throw OptionError("e_th", fmt::format("must be above the support cutoff {:g} (every function "
                                          "is truncated where |φ| < cutoff), got {:g}",
                                          s.cutoff, s.e_th));
  s.normalize = choice<Normalize>(normalize, "normalize");
  s.norm = choice<Norm>(norm, "norm");
  s.pframe_norm = choice<Norm>(pframe_norm, "pframe_norm");
  s.temporal = choice<Temporal>(temporal, "temporal");
  s.basis = choice<Basis>(basis, "basis");
  const bool oriented = s.basis == Basis::Oriented;
  // Version 8 is version 7 with the oriented basis's steps from tighter bounds (oriented only);
  // version 9 holds either basis, with a P-frame's statistics as differences.
  const std::uint32_t version = format_version.value_or(9);
  if (version < 1 || version > 9)
    throw OptionError("format_version",
                      "must be 1, 2, 3, 4, 5, 6, 7, 8 or 9, got " + std::to_string(version));
  if (version == 8 && !oriented)
    throw OptionError("format_version",
                      "8 holds the oriented basis only; use 9 (or 7) for the axis basis");
  if (axis_scale) o.axis_scale = Vec3{(*axis_scale)[0], (*axis_scale)[1], (*axis_scale)[2]};
  const bool weighted = o.axis_scale && !(*o.axis_scale == Vec3{1, 1, 1});
  // Version 5 is version 4 with axis weights in META: the writer picks it for a weighted domain.
  if (version == 5 && !weighted)
    throw OptionError("format_version",
                      "5 holds axis weights: give axis_scale too (or use 4, 6, 7, 8 or 9)");
  if (weighted && version < 4)
    throw OptionError("axis_scale",
                      "needs format version 4, 5 (4 is written as 5), 6, 7, 8 or 9, not " +
                          std::to_string(version));
  const std::uint32_t layout = version == 5 ? 4 : version;
  // Older layouts keep the paper's rules unless asked (their files then match older funcvol's).
  s.modes = modes ? choice<Modes>(*modes, "modes") : layout >= 4 ? Modes::Rate : Modes::Paper;
  s.alpha = alpha;
  s.gof = gof;
  s.max_functions = max_functions;
  s.coarse_levels = coarse_levels;
  // Versions 3 and later quantise (β); 1 and 2 store float32 parameters, 2 exactly for the
  // oriented basis (docs/FORMAT.md).
  if (version == 1 && oriented)
    throw OptionError("format_version",
                      "1 holds the axis basis only; use 2 for the oriented basis");
  if (version == 2 && !oriented)
    throw OptionError("format_version",
                      "2 holds the oriented basis only; use 1 for the axis basis");
  const bool quantised = version >= 3;
  if (!quantised && quant_budget)
    throw OptionError("quant_budget",
                      "applies to format versions 3 to 9 only (formats 1 and 2 store "
                      "float32 parameters)");
  s.quant_budget = quantised ? quant_budget.value_or(oriented ? kDefaultOrientedQuantBudget
                                                              : kDefaultQuantBudget)
                             : 0;
  if (quantised && !(s.quant_budget > 0))
    throw OptionError("quant_budget", "must be > 0 in format versions 3 to 9");
  // λ's codes are at most 2²² steps of 2b/7 (b = β·e_th, core/quantiser.h): under b = 2⁻¹⁶ they
  // cannot reach λ ≈ 18 of the value scale, and every fitted function would be clamped to
  // almost nothing (β = 10⁻⁹ fitted no function at all).
  if (quantised && s.e_th > 0 && s.quant_budget * s.e_th < kMinQuantBudgetTimesEth)
    throw OptionError("quant_budget",
                      fmt::format("must be at least {:.3g} at e_th {:g} (β·e_th ≥ 2^-16), got {:g}",
                                  kMinQuantBudgetTimesEth / s.e_th, s.e_th, s.quant_budget));
  s.format_version = layout;
  o.min_points_per_function = min_points_per_function;
  o.economise_codes = economise_codes;
  o.smooth_iframes = smooth_iframes;
  o.validate();
  return o;
}

}  // namespace funcvol

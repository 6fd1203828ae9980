// fit/fit_options: the range checks of FitOptions and FitTuning (each names its field).
#include "funcvol/fit/fit_options.h"

#include <string>

#include "funcvol/core/error.h"

namespace funcvol {

void FitTuning::validate() const {
  if (!(window_scale >= 1 && window_scale <= 8))
    throw OptionError("window_scale", "must be in [1, 8], got " + std::to_string(window_scale));
  if (!(gradient_length >= 0 && gradient_length <= 10))
    throw OptionError("gradient_length",
                      "must be in [0, 10], got " + std::to_string(gradient_length));
  if (!(lm_relative_tolerance >= 0 && lm_relative_tolerance < 1))
    throw OptionError("lm_relative_tolerance",
                      "must be in [0, 1), got " + std::to_string(lm_relative_tolerance));
  if (lm_iterations < 1 || lm_iterations > 10000)
    throw OptionError("lm_iterations", "must be in 1..10000, got " + std::to_string(lm_iterations));
  if (joint_neighbours < 0 || joint_neighbours > 32)
    throw OptionError("joint_neighbours",
                      "must be in 0..32, got " + std::to_string(joint_neighbours));
  if (!(joint_min_cosine >= 0 && joint_min_cosine < 1))
    throw OptionError("joint_min_cosine",
                      "must be in [0, 1), got " + std::to_string(joint_min_cosine));
  if (!(joint_size_ratio >= 1))
    throw OptionError("joint_size_ratio", "must be ≥ 1, got " + std::to_string(joint_size_ratio));
  if (joint_iterations < 1 || joint_iterations > 10000)
    throw OptionError("joint_iterations",
                      "must be in 1..10000, got " + std::to_string(joint_iterations));
}

void FitOptions::validate() const {
  if (!(e_th > 0 && e_th < 1))
    throw OptionError("e_th", "must be in (0, 1), got " + std::to_string(e_th));
  if (!(cutoff > 0 && cutoff < e_th))
    throw OptionError("cutoff", "must be in (0, e_th), got " + std::to_string(cutoff));
  if (coarse_levels < 0 || coarse_levels > 6)
    throw OptionError("coarse_levels", "must be in 0..6, got " + std::to_string(coarse_levels));
  if (basis != Basis::Axis && basis != Basis::Oriented)
    throw OptionError("basis", "is not a known basis (" + std::to_string(int(basis)) + ")");
  if (!(quant_budget >= 0 && quant_budget <= 1))
    throw OptionError("quant_budget", "must be in [0, 1], got " + std::to_string(quant_budget));
  tuning.validate();
}

}  // namespace funcvol

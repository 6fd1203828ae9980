// fit/single_fit: Levenberg–Marquardt on one function against the current residual over the
// points of its window (at most max_fit_points, evenly thinned) — paper §3.3's per-insertion fit.
// The basis picks the parameters: Basis::Axis fits λ, μ, σ (7, the H1 cost of paper Eq. 8 or L2,
// fit/gaussian_cost.h with fit/lm7.h's solve_lm7); Basis::Oriented adds a rotation vector
// (10, fit/oriented_cost.h, solve_lm10), starting from the guess's rotation. Parameters are
// bounded by a smooth change of variables (GaussianBounds) around the guess and its window.
// Reads the residual, changes nothing; the caller decides whether to keep the result.
#pragma once
#include <cstddef>
#include <vector>

#include "funcvol/core/gaussian.h"
#include "funcvol/fit/fit_options.h"
#include "funcvol/fit/gaussian_cost.h"
#include "funcvol/fit/initial_guess.h"
#include "funcvol/fit/residual_field.h"

namespace funcvol {

struct SingleFit {
  Gaussian g;              // the fitted function
  double cost_before = 0;  // the window's cost with no function, ½ Σ r²(+ gradient terms)
  double cost_after = 0;   // with g (not finite when LM failed)
  int iterations = 0;      // LM iterations
  std::size_t points = 0;  // window points LM saw (after thinning)
};

// Fits from guess.g over guess.window with options.basis and options.norm. `points` is scratch
// for the window, reused from call to call (a fresh vector per function made page faults ~17 %
// of an I-frame's time at 128³).
SingleFit fit_single(const ResidualField& field, const Guess& guess, const FitOptions& options,
                     std::vector<WindowPoint>& points);

}  // namespace funcvol

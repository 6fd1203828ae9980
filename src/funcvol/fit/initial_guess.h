// fit/initial_guess: where a new function starts (paper §3.3): at the point of largest |residual|,
// λ from the residual there and σ per axis from the residual's half-widths along ±x, ±y, ±z, with
// the fit window window_scale × its support; the one-point "spike" for a point LM cannot lower;
// and the window of a warm start (mode 2 re-optimises f(t−1)'s functions). Axis-aligned: the
// guess has no rotation (the oriented fit starts from it). Reads the residual, changes nothing.
#pragma once
#include <cstddef>

#include "funcvol/core/gaussian.h"
#include "funcvol/fit/residual_field.h"

namespace funcvol {

// A start for the single-function LM and the box of points it is fitted over.
struct Guess {
  Gaussian g;
  Box3 window;
};

// The guess at point k (bucket order), normally field.top().point.
Guess initial_guess(const ResidualField& field, std::size_t k, double window_scale);
// A function that fixes point k alone (σ = 0.3·h, so its neighbours see ≈ 0.4 % of it).
Gaussian spike(const ResidualField& field, std::size_t k);
// `start` with the window around its bounding box (σ_a itself when axis-aligned).
Guess warm_start(const Gaussian& start, double cutoff, double window_scale);

}  // namespace funcvol

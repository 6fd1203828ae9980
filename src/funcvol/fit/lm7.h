// fit/lm7: Levenberg–Marquardt for one Gaussian over the points of a fit window — the algorithm
// of ceres/tiny_solver.h (Jacobi scaling from the first Jacobian's column norms, the same damping,
// step acceptance and stopping rules), but on the normal equations: JᵀJ and Jᵀr are summed point
// by point from each point's block, never a 4N × P Jacobian in memory. At 8,192 points
// TinySolver's Jacobian is 1.8 MB and its JᵀJ a general GEMM; here a point costs one exponential
// and ~140 multiply-adds (measured: see the issue note of #7). Sums run in fixed blocks folded in
// block order: bit-identical for any thread count.
//
// solve_lm7: the 7 parameters of an axis-aligned ellipsoid (GaussianCost). solve_lm10: an
// oriented one (OrientedGaussianCost: the 7, then a rotation vector ω).
#pragma once
#include "funcvol/fit/gaussian_cost.h"
#include "funcvol/fit/oriented_cost.h"

namespace funcvol {

struct Lm7Options {
  int max_iterations = 50;            // TinySolver's defaults, below
  double gradient_tolerance = 1e-10;  // stop when max |g| (scaled) falls under this
  double parameter_tolerance = 1e-8;  // … or the step is this small relative to |p|
  double function_tolerance = 1e-6;   // … or the cost changes by less than this (absolute)
  double initial_trust_region_radius = 1e4;
};

struct Lm7Summary {
  double initial_cost = 0;  // ½ Σ residual² at the start
  double final_cost = 0;
  int iterations = 0;
  bool ok = false;  // false when the start was not finite
};

// Minimises cost over the free variables p (in place).
Lm7Summary solve_lm7(const GaussianCost& cost, double* p, const Lm7Options& options = {});
// The same algorithm over 10 free variables, p[7..9] the rotation vector (oriented_cost.h).
Lm7Summary solve_lm10(const OrientedGaussianCost& cost, double* p, const Lm7Options& options = {});

}  // namespace funcvol

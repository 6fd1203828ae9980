// fit/joint_fit: Levenberg–Marquardt on several Gaussians at once (7·M parameters) against one
// target over a set of points, with the same H1 / L2 residuals and the same bounded change of
// variables as gaussian_cost.h. The fitter uses it to re-optimise a new function together with the
// existing functions it overlaps most (joint refinement). A small dense LM of its own: the normal
// equations are accumulated point by point from the 4×7 blocks of the functions that reach that
// point, so the cost is O(points · active²), never a 4N × 7M Jacobian. Sums over points run in
// fixed-size blocks folded in block order: the result is bit-identical for any thread count.
#pragma once
#include <span>
#include <vector>

#include "funcvol/core/gaussian.h"
#include "funcvol/fit/gaussian_cost.h"

namespace funcvol {

struct JointFitResult {
  double cost_before = 0;  // ½ Σ residual² at the start parameters
  double cost_after = 0;
  int iterations = 0;
};

// Refines `functions` in place so that Σ_j φ_j ≈ points[i].r (and ∇ ≈ grad_r with h1), each
// function j kept inside bounds[j]. gradient_weight scales the derivative residuals as in
// GaussianCost. The model is truncated like the representation: φ_j counts at a point only where
// |φ_j| ≥ cutoff (to within the box/ellipsoid difference). Returns the costs; `functions` is left
// unchanged when LM made no progress.
JointFitResult joint_fit(std::span<const WindowPoint> points, std::span<Gaussian> functions,
                         std::span<const GaussianBounds> bounds, bool h1, double gradient_weight,
                         int max_iterations, double cutoff = kDefaultCutoff);

}  // namespace funcvol

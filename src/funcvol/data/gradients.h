// data/gradients: ∇Y at every input point, for the H1 cost (paper Eq. 8). Central differences
// when the points are a grid; otherwise a weighted least-squares plane through the k nearest
// neighbours (nanoflann). Fills Samples::gradients in the data's own units.
#pragma once
#include "funcvol/data/samples.h"

namespace funcvol {

struct GradientOptions {
  int neighbours = 12;  // k for scattered points (a plane needs ≥ 4)
  int threads = 0;      // 0 = all
  // Scattered points: neighbours are nearest in (x ⊙ axis_scale) — the encoder's weighted axes
  // (core/domain.h), so that a layer of points in metres is not a plane of points in degrees.
  Vec3 axis_scale{1, 1, 1};
};

void estimate_gradients(Samples& samples, const GradientOptions& options = {});

}  // namespace funcvol

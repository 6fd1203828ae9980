// data/gradients: ∇Y at every input point, for the H1 cost (paper Eq. 8). Central differences
// when the points are a grid; otherwise a weighted least-squares plane through the k nearest
// neighbours (nanoflann). Fills Samples::gradients in the data's own units.
#pragma once
#include "funcvol/data/samples.h"

namespace funcvol {

struct GradientOptions {
  int neighbours = 12;  // k for scattered points (a plane needs ≥ 4)
  int threads = 0;      // 0 = all
};

void estimate_gradients(Samples& samples, const GradientOptions& options = {});

}  // namespace funcvol

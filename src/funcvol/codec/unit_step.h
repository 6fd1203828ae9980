// codec/unit_step: one step's samples as the fitter sees them — positions in unit coordinates,
// values normalised by a given (offset, scale), gradients in those units (paper Eq. 8 needs them).
#pragma once
#include <array>
#include <vector>

#include "funcvol/codec/encoder.h"

namespace funcvol {

struct UnitStep {
  std::vector<Vec3> x;
  std::vector<double> y;
  std::vector<Vec3f> gradient;            // empty unless asked for
  std::array<int, 3> grid_dims{0, 0, 0};  // the samples' grid, if they are one (for the Fitter)
};

// samples.gradients must be filled when with_gradients is true.
UnitStep make_unit_step(const Samples& samples, const Domain& domain, const ValueScaling& norm,
                        bool with_gradients);

}  // namespace funcvol

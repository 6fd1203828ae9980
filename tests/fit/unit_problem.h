// A field to fit in unit coordinates, as a fitter takes it: values on unit_grid(n) normalised by
// their maximum, gradients estimated from the grid (tests of fit/ and codec/).
#pragma once
#include <algorithm>
#include <memory>
#include <vector>

#include "funcvol/data/generators.h"
#include "funcvol/data/gradients.h"

namespace funcvol::test {

struct Problem {
  std::vector<Vec3> x;
  std::vector<double> y;
  std::vector<Vec3f> grad;
};

inline Problem on_unit_grid(int n, std::vector<float> (*values)(const Grid&)) {
  Samples s;
  s.points = std::make_shared<const PointSet>(PointSet::from_grid(unit_grid(n)));
  s.values = values(*s.points->grid);
  estimate_gradients(s);
  double m = 0;
  for (float v : s.values) m = std::max(m, double(v));
  Problem p;
  for (std::size_t i = 0; i < s.size(); ++i) {
    p.x.push_back(s.points->positions[i]);
    p.y.push_back(s.values[i] / m);
    const Vec3f g = s.gradients[i];
    p.grad.push_back({float(g.x / m), float(g.y / m), float(g.z / m)});
  }
  return p;
}

// Tornado step 0.
inline Problem tornado(int n) {
  return on_unit_grid(n, [](const Grid& g) { return tornado_magnitude(g.dims[0], 0); });
}

}  // namespace funcvol::test

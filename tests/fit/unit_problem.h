// A field to fit in unit coordinates, as a fitter takes it: values on unit_grid(n) normalised by
// their maximum, gradients estimated from the grid (tests of fit/ and codec/).
#pragma once
#include <algorithm>
#include <cmath>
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

// The residual of the truncated sum of `fns` (each only inside its support box) at every point,
// summed by brute force.
struct Errors {
  double max = 0, rms = 0, sum_sq = 0;
};
inline Errors brute_force(const Problem& p, const std::vector<Gaussian>& fns, double cutoff) {
  Errors e;
  std::vector<Box3> support;
  for (const Gaussian& g : fns) support.push_back(g.support(cutoff));
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    double f = 0;
    for (std::size_t j = 0; j < fns.size(); ++j)
      if (support[j].contains(p.x[i])) f += fns[j].value(p.x[i]);
    const double r = p.y[i] - f;
    e.max = std::max(e.max, std::abs(r));
    e.sum_sq += r * r;
  }
  e.rms = p.x.empty() ? 0 : std::sqrt(e.sum_sq / double(p.x.size()));
  return e;
}

// Tornado step 0.
inline Problem tornado(int n) {
  return on_unit_grid(n, [](const Grid& g) { return tornado_magnitude(g.dims[0], 0); });
}

}  // namespace funcvol::test

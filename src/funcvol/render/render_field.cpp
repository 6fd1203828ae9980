#include "funcvol/render/render_field.h"

#include <algorithm>
#include <cmath>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"

namespace funcvol {

namespace {

// v rounded to a float on the side of `towards` (the box's other face): rounding a support box
// to float must not make it larger.
float inward(double v, double towards) {
  float f = float(v);
  if (towards > v && double(f) < v) f = std::nextafter(f, HUGE_VALF);
  if (towards<v&& double(f)> v) f = std::nextafter(f, -HUGE_VALF);
  return f;
}

}  // namespace

PackedGaussian PackedGaussian::pack(const Gaussian& g, double scale, double cutoff) {
  PackedGaussian p;
  p.cx = g.center.x;
  p.cy = g.center.y;
  p.cz = g.center.z;
  p.weight = float(scale * double(g.weight));
  if (g.axis_aligned()) {
    p.kx = float(0.5 / (double(g.sigma.x) * g.sigma.x));
    p.ky = float(0.5 / (double(g.sigma.y) * g.sigma.y));
    p.kz = float(0.5 / (double(g.sigma.z) * g.sigma.z));
  } else {  // A = R diag(k) Rᵀ
    const Rot3 r = rotation_matrix(g.rotation);
    double k[3], a[3][3] = {};
    for (int b = 0; b < 3; ++b) k[b] = 0.5 / (double(g.sigma[b]) * g.sigma[b]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int b = 0; b < 3; ++b) a[i][j] += r.m[i][b] * r.m[j][b] * k[b];
    p.kx = float(a[0][0]);
    p.ky = float(a[1][1]);
    p.kz = float(a[2][2]);
    p.kxy = float(2 * a[0][1]);
    p.kxz = float(2 * a[0][2]);
    p.kyz = float(2 * a[1][2]);
  }
  const Box3 s = g.support(cutoff);
  if (s.empty()) {
    p.lox = p.loy = p.loz = 1;  // lo > hi: value() is 0 everywhere
    p.hix = p.hiy = p.hiz = 0;
    return p;
  }
  p.lox = inward(s.lo.x, s.hi.x);
  p.loy = inward(s.lo.y, s.hi.y);
  p.loz = inward(s.lo.z, s.hi.z);
  p.hix = inward(s.hi.x, s.lo.x);
  p.hiy = inward(s.hi.y, s.lo.y);
  p.hiz = inward(s.hi.z, s.lo.z);
  return p;
}

RenderField RenderField::global(std::span<const Gaussian> functions, FieldSetup setup) {
  if (setup.box.empty()) throw Error("render: the data box is empty");
  RenderField f;
  f.frame_ = setup.frame;
  f.domain_ = setup.box;
  f.base_ = std::move(setup.base);
  f.function_count_ = functions.size();
  f.packed_.reserve(functions.size());
  for (const Gaussian& g : functions)
    f.packed_.push_back(PackedGaussian::pack(g, setup.scale, setup.cutoff));
  return f;
}

const ValueGrid& RenderField::Sampler::empty_grid() {
  static const ValueGrid grid{{2, 2, 2}, {}, {1, 1, 1}, std::vector<float>(8, 0.0f)};
  return grid;
}

}  // namespace funcvol

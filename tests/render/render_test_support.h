// Small scenes for the renderer tests: random Gaussians in the unit cube, a synthetic I/P-frame
// Sequence with a grid, and a reference ray integrator written straight from the definitions
// (core/gaussian.h's truncated sum in double, TransferFunction::lookup, 1 − (1 − α)^ratio).
#pragma once
#include <random>
#include <vector>

#include "funcvol/codec/sequence.h"
#include "funcvol/render/camera.h"
#include "funcvol/render/transfer_function.h"

namespace funcvol::testing {

inline Box3 unit_cube() {
  Box3 b;
  b.expand({0, 0, 0});
  b.expand({1, 1, 1});
  return b;
}

inline std::vector<Gaussian> random_gaussians(int n, unsigned seed, float sigma_lo = 0.03f,
                                              float sigma_hi = 0.15f, float w_lo = -0.3f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.05f, 0.95f), s(sigma_lo, sigma_hi), w(w_lo, 1.0f);
  std::vector<Gaussian> gs;
  for (int i = 0; i < n; ++i)
    gs.push_back({w(rng), {u(rng), u(rng), u(rng)}, {s(rng), s(rng), s(rng)}});
  return gs;
}

// Gives every second function a random orientation (the oriented basis, core/rotation.h).
inline void rotate_some(std::vector<Gaussian>& gs, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n;
  for (std::size_t i = 1; i < gs.size(); i += 2) {
    double q[4] = {n(rng), n(rng), n(rng), n(rng)};
    const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    gs[i].rotation = {float(q[0] / len), float(q[1] / len), float(q[2] / len), float(q[3] / len)};
  }
}

// I-frame of `base` functions, then `pframes` P-frames of `per_p` small functions each, on the
// world box [−1, 3]³ (domain scale 4) with a 49³ input grid.
inline Sequence synthetic_sequence(int base, int pframes, int per_p, unsigned seed,
                                   bool rotated = false) {
  Sequence s;
  s.info.domain.origin = {-1, -1, -1};
  s.info.domain.scale = 4;
  s.info.world_bounds.expand({-1, -1, -1});
  s.info.world_bounds.expand({3, 3, 3});
  Grid g;
  g.dims = {49, 49, 49};
  g.origin = {-1, -1, -1};
  g.spacing = {4.0 / 48, 4.0 / 48, 4.0 / 48};
  s.info.grids = {g};
  Frame i;
  i.offset = 2;
  i.scale = 5;
  i.functions = random_gaussians(base, seed, 0.06f, 0.2f, -0.2f);
  s.frames.push_back(i);
  for (int p = 0; p < pframes; ++p) {
    Frame f;
    f.type = FrameType::P;
    f.mode = Mode::Residual;
    f.functions = random_gaussians(per_p, seed + 17 * unsigned(p + 1), 0.04f, 0.1f, -0.6f);
    for (Gaussian& x : f.functions) x.weight *= 0.3f;
    s.frames.push_back(f);
  }
  if (rotated) {
    s.info.settings.basis = Basis::Oriented;
    for (std::size_t t = 0; t < s.frames.size(); ++t)
      rotate_some(s.frames[t].functions, seed + unsigned(t));
  }
  return s;
}

// Colour of one pixel by the definition: samples at t = (k + j)·Δ (Δ = diagonal / S, j the
// pixel's ray_jitter, as RenderOptions::jitter's default) inside `box` along the camera ray, f =
// offset + scale · Σ φ (truncated, double), α' = 1 − (1 − α)^(256/S).
inline Rgb reference_pixel(const Camera& camera, int px, int py, int size, const Box3& box,
                           const std::vector<Gaussian>& functions, double offset, double scale,
                           const TransferFunction& tf, int samples, Rgb background) {
  const Ray ray = camera.ray(px, py, size, size);
  const auto hit = intersect(ray, box);
  const double j = ray_jitter(px, py);
  double r = 0, g = 0, b = 0, a = 0;
  if (hit) {
    const double step = length(box.extent()) / samples;
    for (long k = long(std::ceil(hit->t_near / step - j)); (k + j) * step <= hit->t_far; ++k) {
      const Vec3 p = ray.at((k + j) * step);
      const Rgba c = tf.lookup(offset + scale * evaluate_sum(functions, p));
      const double alpha = 1 - std::pow(1 - double(c.a), double(kReferenceSamples) / samples);
      r += (1 - a) * alpha * c.r;
      g += (1 - a) * alpha * c.g;
      b += (1 - a) * alpha * c.b;
      a += (1 - a) * alpha;
    }
  }
  return {float(r + (1 - a) * background.r), float(g + (1 - a) * background.g),
          float(b + (1 - a) * background.b)};
}

}  // namespace funcvol::testing

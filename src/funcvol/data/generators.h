// data/generators: the built-in data sets — R. Crawfis's procedural tornado (the paper's §5 test
// data), synthetic turbulence (data/turbulence.h: random Fourier modes, vorticity magnitude; the
// stand-in for the paper's 128³ turbulent vortex) and analytic fields with known answers (moving,
// growing Gaussians) for tests. Pure functions of (size, step, seed); they know nothing of files
// or encoding.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "funcvol/core/gaussian.h"
#include "funcvol/data/samples.h"
#include "funcvol/data/series.h"

namespace funcvol {

// The n³ grid on [0,1]³: x = i/(n−1), …, x fastest.
Grid unit_grid(int n);

// Velocity magnitude of the tornado at time t on unit_grid(n) (formula in issue 2 and
// ../shared/reference/tornado.py; the paper's steps are t = 0, 1, …), computed in double and
// stored as float32.
std::vector<float> tornado_magnitude(int n, double t);
double tornado_magnitude_at(Vec3 p, double t);

// A room heating up: temperature in °C on [0,1]³ at time t (steps) — 20 °C, warmed towards a
// plume over a heater near the floor at (0.25, 0.5, 0.1) and stratified (warmer above), each
// approaching its final state as 1 − e^{−t/τ}, τ = 40 steps. Smooth and slowly varying: the
// regime where consecutive steps differ by less than e_th.
double heating_at(Vec3 p, double t);

// Three ellipsoidal Gaussians whose centres move and whose σ grow linearly with t, in world
// coordinates of [0,1]³; value = their untruncated sum.
std::vector<Gaussian> moving_gaussians(int t);
std::vector<float> gaussians_field(const PointSet& points, int t);

enum class Generator { Tornado, Gaussians, Turbulence, Heating };

// A generated series, computed step by step on demand (streaming). `seed` picks the turbulence's
// random modes (TurbulenceOptions::seed); the other generators have no randomness and ignore it.
// time_scale S: step i is the formula at time i·S (tornado and heating; 0 gives a still series);
// the steps' time values stay i.
std::unique_ptr<Series> generated_series(Generator which, int size, int steps,
                                         std::uint64_t seed = 1, double time_scale = 1);

}  // namespace funcvol

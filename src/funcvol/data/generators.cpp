#include "funcvol/data/generators.h"

#include <cmath>
#include <sstream>
#include <string>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/data/turbulence.h"

namespace funcvol {

Grid unit_grid(int n) {
  if (n < 2) throw Error("grid size must be at least 2, got " + std::to_string(n));
  Grid g;
  g.dims = {n, n, n};
  g.origin = {0, 0, 0};
  double h = 1.0 / (n - 1);
  g.spacing = {h, h, h};
  return g;
}

double tornado_magnitude_at(Vec3 p, double t) {
  const double x = p.x, y = p.y, z = p.z;
  const double xc = 0.5 + 0.1 * std::sin(0.04 * t + 10.0 * z);
  const double yc = 0.5 + 0.1 * std::cos(0.03 * t + 3.0 * z);
  const double r = 0.1 + 0.4 * z * z + 0.1 * z * std::sin(8.0 * z);
  const double r2 = 0.2 + 0.1 * z;
  const double d = std::sqrt((x - xc) * (x - xc) + (y - yc) * (y - yc));
  double s = std::abs(r - d);
  s = s > r2 ? 0.8 - s : 1.0;
  const double z0 = std::max(0.0, 0.1 * (0.1 - d * z));
  const double dp = std::sqrt(d * d + z0 * z0);
  s = s * (r + r2 - dp) / (dp + 1e-11) / (1.0 + z);
  const double u = s * (y - yc) + 0.1 * (x - xc);
  const double v = -s * (x - xc) + 0.1 * (y - yc);
  const double w = s * z0;
  return std::sqrt(u * u + v * v + w * w);
}

double heating_at(Vec3 p, double t) {
  const double warm = 1 - std::exp(-t / 40.0);
  const double dx = p.x - 0.25, dy = p.y - 0.5, dz = p.z - 0.1;
  // The plume rises from the heater and widens upwards.
  const double width = 0.12 + 0.25 * std::max(0.0, dz);
  const double plume =
      std::exp(-(dx * dx + dy * dy) / (2 * width * width)) * std::exp(-dz * dz / (2 * 0.6 * 0.6));
  return 20.0 + warm * (8.0 * plume + 3.0 * p.z);
}

std::vector<float> tornado_magnitude(int n, double t) {
  const Grid g = unit_grid(n);
  std::vector<float> out(g.point_count());
  parallel_blocks(
      std::size_t(n),
      [&](std::size_t k0, std::size_t k1, std::size_t) {
        for (int k = int(k0); k < int(k1); ++k)
          for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
              out[g.index(i, j, k)] =
                  static_cast<float>(tornado_magnitude_at(g.position(i, j, k), t));
      },
      1);
  return out;
}

std::vector<Gaussian> moving_gaussians(int t) {
  const float s = static_cast<float>(t);
  return {
      {1.0f, {0.30f + 0.004f * s, 0.40f, 0.50f}, {0.10f + 0.001f * s, 0.07f, 0.12f}},
      {0.6f, {0.70f, 0.60f - 0.003f * s, 0.40f}, {0.06f, 0.09f + 0.0008f * s, 0.05f}},
      {-0.4f, {0.50f, 0.30f, 0.70f + 0.002f * s}, {0.08f, 0.05f, 0.07f + 0.0005f * s}},
  };
}

std::vector<float> gaussians_field(const PointSet& points, int t) {
  const auto gs = moving_gaussians(t);
  std::vector<float> out(points.size());
  parallel_blocks(points.size(), [&](std::size_t b0, std::size_t b1, std::size_t) {
    for (std::size_t i = b0; i < b1; ++i) {
      double v = 0;
      for (const Gaussian& g : gs) v += g.value(points.positions[i]);
      out[i] = static_cast<float>(v);
    }
  });
  return out;
}

namespace {

// A double as text for messages and descriptions (6 significant digits).
std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

class GeneratedSeries final : public Series {
 public:
  GeneratedSeries(Generator which, int size, int steps, std::uint64_t seed, double time_scale)
      : which_(which), size_(size), steps_(steps), time_scale_(time_scale) {
    if (!(std::isfinite(time_scale) && time_scale >= 0 && time_scale <= 1e6))
      throw OptionError("time_scale", number_text(time_scale) + " is out of range (0..1e6)");
    if (size < 2 || size > 2048)
      throw OptionError("size", std::to_string(size) + " is out of range (2..2048)");
    if (steps < 1 || steps > 100000)
      throw OptionError("steps", std::to_string(steps) + " is out of range (1..100000)");
    points_ = std::make_shared<const PointSet>(PointSet::from_grid(unit_grid(size)));
    if (which == Generator::Turbulence) {
      TurbulenceOptions options;
      options.seed = seed;
      turbulence_ = std::make_unique<TurbulenceField>(options);
    }
  }
  std::size_t step_count() const override { return std::size_t(steps_); }
  Samples read_step(std::size_t i) override {
    if (i >= step_count())
      throw Error("generated series: step " + std::to_string(i) + " out of range");
    Samples s;
    s.points = points_;
    switch (which_) {
      case Generator::Tornado:
        s.values = tornado_magnitude(size_, double(i) * time_scale_);
        break;
      case Generator::Heating: {
        s.values.resize(points_->size());
        const double t = double(i) * time_scale_;
        for (std::size_t k = 0; k < points_->size(); ++k)
          s.values[k] = float(heating_at(points_->positions[k], t));
        break;
      }
      case Generator::Gaussians:
        s.values = gaussians_field(*points_, int(i));
        break;
      case Generator::Turbulence:
        s.values = turbulence_->vorticity_magnitude(*points_->grid, int(i));
        break;
    }
    s.time = double(i);
    s.source = description() + " step " + std::to_string(i);
    return s;
  }
  std::string field_name() const override {
    switch (which_) {
      case Generator::Tornado:
        return "magnitude";
      case Generator::Turbulence:
        return "vorticity";
      case Generator::Heating:
        return "temperature";
      case Generator::Gaussians:
        break;
    }
    return "value";
  }
  std::string description() const override {
    const char* name = which_ == Generator::Tornado      ? "tornado"
                       : which_ == Generator::Turbulence ? "turbulence"
                       : which_ == Generator::Heating    ? "heating"
                                                         : "gaussians";
    std::string seed;
    if (turbulence_) seed = " seed " + std::to_string(turbulence_->options().seed);
    if (time_scale_ != 1) seed += " time scale " + number_text(time_scale_);
    return std::string(name) + " " + std::to_string(size_) + "^3 x " + std::to_string(steps_) +
           seed + " (generated)";
  }

 private:
  Generator which_;
  int size_, steps_;
  double time_scale_;
  std::shared_ptr<const PointSet> points_;
  std::unique_ptr<TurbulenceField> turbulence_;
};

}  // namespace

std::unique_ptr<Series> generated_series(Generator which, int size, int steps, std::uint64_t seed,
                                         double time_scale) {
  return std::make_unique<GeneratedSeries>(which, size, steps, seed, time_scale);
}

}  // namespace funcvol

#include "funcvol/codec/encoder.h"

#include <gtest/gtest.h>

#include "funcvol/core/error.h"
#include "funcvol/data/generators.h"

namespace funcvol {
namespace {

TEST(ValueScaling, MaxIsThePapersAndRangeHasAnOffset) {
  const std::vector<float> v = {300.f, 310.f, 305.f};
  const ValueScaling m = value_scaling_of(v, Normalize::Max);
  EXPECT_EQ(m.offset, 0);
  EXPECT_EQ(m.scale, 310);
  const ValueScaling r = value_scaling_of(v, Normalize::Range);
  EXPECT_EQ(r.offset, 300);
  EXPECT_EQ(r.scale, 10);
  const std::vector<float> constant = {4.f, 4.f};
  EXPECT_EQ(value_scaling_of(constant, Normalize::Range).scale, 1);
}

// Temperature-like data in kelvin: a 2 K bump on 300 K. With the range normalisation the bump
// must be encoded to 5 % of 2 K on every point, checked by an independent brute-force decode.
TEST(EncodeIndependent, OffsetDataMeetsThresholdOnEveryPointWithRangeNormalisation) {
  auto points = std::make_shared<PointSet>(PointSet::from_grid(unit_grid(16)));
  Samples s;
  s.points = points;
  s.source = "kelvin";
  const Gaussian bump{2.0f, {0.5f, 0.4f, 0.6f}, {0.15f, 0.1f, 0.2f}};
  for (const Vec3& p : points->positions) s.values.push_back(300.f + float(bump.value(p)));
  EncodeOptions options;
  options.settings.normalize = Normalize::Range;
  const Domain domain = Domain::fit(points->bounds());
  StepReport report;
  const Frame f = encode_independent(s, domain, options, &report);
  EXPECT_EQ(report.fit.status, FitStatus::Converged);
  EXPECT_LE(f.functions.size(), 4u);
  double lo = 1e9, hi = -1e9;
  for (float v : s.values) lo = std::min<double>(lo, v), hi = std::max<double>(hi, v);
  double worst = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 u = domain.unit_from_world(points->positions[i]);
    double sum = 0;
    for (const Gaussian& g : f.functions)
      if (g.support(options.settings.cutoff).contains(u)) sum += g.value(u);
    worst = std::max(worst, std::abs(s.values[i] - (f.offset + f.scale * sum)) / (hi - lo));
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_NEAR(worst, f.stats.e_max_curr, 1e-9);
}

TEST(EncodeIndependent, FunctionCapIsReportedNotHidden) {
  auto series = generated_series(Generator::Tornado, 12, 1);
  EncodeOptions options;
  options.settings.max_functions = 3;
  StepReport report;
  const Samples s = series->read_step(0);
  const Frame f = encode_independent(s, Domain::fit(s.points->bounds()), options, &report);
  EXPECT_EQ(report.fit.status, FitStatus::FunctionCap);
  EXPECT_FALSE(f.stats.met_threshold);
  EXPECT_GE(f.stats.e_max_curr, 0.05);
  EXPECT_LE(f.functions.size(), 3u);
}

TEST(EncodeIndependent, RejectsNaNAndAbsurdOptions) {
  auto points = std::make_shared<PointSet>(PointSet::from_grid(unit_grid(4)));
  Samples s;
  s.points = points;
  s.source = "bad.raw";
  s.values.assign(points->size(), 1.f);
  s.values[5] = std::nanf("");
  EncodeOptions options;
  try {
    encode_independent(s, Domain{}, options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.raw"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos);
  }
  options.settings.e_th = 1.5;
  EXPECT_THROW(options.validate(), Error);
  options.settings.e_th = -0.1;
  EXPECT_THROW(options.validate(), Error);
}

}  // namespace
}  // namespace funcvol

// Axes in different units (issue 16): the weighted Domain against hand-computed maps, the
// sample-spacing estimate against lattices and clouds whose spacing is known, the encoder's
// warning and its failure guard, and an encode with weights against the same data given in
// weighted coordinates (the same unit problem: the same functions, to rounding).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "funcvol/codec/axis_spacing.h"
#include "funcvol/codec/encode_request.h"
#include "funcvol/codec/encoder.h"
#include "funcvol/codec/temporal_encoder.h"
#include "funcvol/core/error.h"

namespace funcvol {
namespace {

TEST(WeightedDomain, UnitViewAndWorldMapsAgreeWithTheDefinition) {
  Box3 b;
  b.expand({0, -10, 0});
  b.expand({20, 10, 4000});
  const Domain d = Domain::fit(b, {1, 1, 0.01});
  EXPECT_DOUBLE_EQ(d.scale, 40.0);  // the weighted box is 20 × 20 × 40
  const Vec3 u = d.unit_from_world({10, 0, 2000});
  EXPECT_DOUBLE_EQ(u.x, 0.25);
  EXPECT_DOUBLE_EQ(u.y, 0.25);
  EXPECT_DOUBLE_EQ(u.z, 0.5);
  const Vec3 back = d.world_from_unit(u);
  EXPECT_NEAR(back.z, 2000, 1e-9);
  const Vec3 via_view = d.unit_from_view(d.view_from_world({3, 7, 1234}));
  const Vec3 direct = d.unit_from_world({3, 7, 1234});
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(via_view[a], direct[a], 1e-15);
  EXPECT_NEAR(d.unit_axis(2, 1234), direct.z, 0);
  EXPECT_TRUE(d.weighted());
  EXPECT_FALSE(Domain::fit(b).weighted());
}

PointSet lattice(int nx, int ny, int nz, Vec3 spacing, bool keep_grid) {
  Grid g;
  g.dims = {nx, ny, nz};
  g.spacing = spacing;
  PointSet p = PointSet::from_grid(g);
  if (!keep_grid) p.grid.reset();
  return p;
}

TEST(AxisSpacing, GridsAndLayeredPointsGiveTheirSpacingAndCloudsNone) {
  const Domain unit;  // scale 1: unit = world
  for (bool grid : {true, false}) {
    const AxisSpacing s = axis_spacing(lattice(20, 10, 6, {1, 2, 100}, grid), unit);
    ASSERT_TRUE(s.unit[0] && s.unit[1] && s.unit[2]) << grid;
    EXPECT_NEAR(*s.unit[0], 1, 1e-12);
    EXPECT_NEAR(*s.unit[1], 2, 1e-12);
    EXPECT_NEAR(*s.unit[2], 100, 1e-12);
    EXPECT_NEAR(s.anisotropy(), 100, 1e-9);
    const Vec3 fix = s.equalising_scale({1, 1, 1});
    EXPECT_DOUBLE_EQ(fix.x, 1);
    EXPECT_DOUBLE_EQ(fix.y, 0.5);
    EXPECT_DOUBLE_EQ(fix.z, 0.01);
    EXPECT_NE(s.warning().find("--axis-scale 1,0.5,0.01"), std::string::npos) << s.warning();
  }
  // A scattered cloud has no planes: no spacing, no ratio, no warning.
  PointSet cloud;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 5000; ++i) cloud.positions.push_back({u(rng), u(rng), 1000 * u(rng)});
  const AxisSpacing c = axis_spacing(cloud, unit);
  EXPECT_FALSE(c.unit[0] || c.unit[1] || c.unit[2]);
  EXPECT_EQ(c.anisotropy(), 1.0);
  EXPECT_TRUE(c.warning().empty());
  // Within 10× nothing is said; weights enter the unit spacing.
  EXPECT_TRUE(axis_spacing(lattice(8, 8, 8, {1, 1, 9}, true), unit).warning().empty());
  Domain weighted;
  weighted.axis_scale = {1, 1, 0.01};
  EXPECT_NEAR(axis_spacing(lattice(8, 8, 8, {1, 1, 100}, true), weighted).anisotropy(), 1, 1e-12);
}

// One step on a lattice: x, y in "degrees" (1° apart), z in "metres" (`dz` apart), a field with
// horizontal waves of ~8° and a vertical decay of ~300 m.
class LayeredSeries final : public Series {
 public:
  explicit LayeredSeries(double z_factor) {
    auto p = std::make_shared<PointSet>();
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 20; ++j)
        for (int i = 0; i < 20; ++i) {
          p->positions.push_back({double(i), double(j), 100.0 * k * z_factor});
          values_.push_back(float(std::sin(2 * M_PI * i / 8.5) * std::cos(2 * M_PI * j / 7.5) *
                                      std::exp(-100.0 * k / 300) +
                                  0.3 * k));
        }
    points_ = std::move(p);
  }
  std::size_t step_count() const override { return 1; }
  Samples read_step(std::size_t) override {
    Samples s;
    s.points = points_;
    s.values = values_;
    s.source = "layered";
    return s;
  }
  std::string description() const override { return "layered"; }

 private:
  std::shared_ptr<const PointSet> points_;
  std::vector<float> values_;
};

struct Encoded {
  SequenceInfo info;
  std::vector<Frame> frames;
  std::vector<std::string> warnings;
};

Encoded encode(Series& series, const EncodeOptions& options) {
  Encoded e;
  EncodeCallbacks c;
  c.begin = [&](const SequenceInfo& i) { e.info = i; };
  c.warning = [&](const std::string& w) { e.warnings.push_back(w); };
  c.frame = [&](const Frame& f, const StepReport&) { e.frames.push_back(f); };
  encode_series(series, options, c);
  return e;
}

TEST(AxisScaleEncode, WeightsGiveTheFitOfTheDataInWeightedCoordinates) {
  // Depth in metres, weighted by 0.01, against the same data with depth given in hectometres.
  LayeredSeries metres(1.0), hectometres(0.01);
  EncodeRequest r;
  r.axis_scale = std::array<double, 3>{1, 1, 0.01};
  const Encoded w = encode(metres, r.options());
  const Encoded h = encode(hectometres, EncodeRequest{}.options());
  EXPECT_TRUE(w.warnings.empty());  // weights given: the user's choice
  EXPECT_TRUE(h.warnings.empty());  // 1° against 1 hm: alike
  EXPECT_DOUBLE_EQ(w.info.domain.scale, h.info.domain.scale);
  ASSERT_EQ(w.frames.size(), 1u);
  EXPECT_TRUE(w.frames[0].stats.met_threshold);
  // The greedy fit sees unit coordinates that differ in their last bits only.
  const double nw = double(w.frames[0].functions.size()), nh = double(h.frames[0].functions.size());
  EXPECT_GT(nh, 5);
  EXPECT_NEAR(nw / nh, 1.0, 0.05) << nw << " vs " << nh;
  // Decoding at the world points applies the weights.
  const auto& world = metres.read_step(0).points->positions;
  const auto dw = decode_points(w.frames[0].functions, w.frames[0].offset, w.frames[0].scale,
                                w.info.domain, w.info.settings.cutoff, world);
  const Samples truth = metres.read_step(0);
  double worst = 0;
  for (std::size_t i = 0; i < world.size(); ++i)
    worst = std::max(worst, std::abs(dw[i] - truth.values[i]));
  EXPECT_LT(worst, 0.05 * w.frames[0].scale);
}

TEST(AxisScaleEncode, UnweightedAxesInDifferentUnitsAreWarnedOfWithTheFix) {
  LayeredSeries metres(1.0);
  EncodeRequest r;
  r.min_points_per_function = 0;  // this test is about the warning, not the guard
  r.max_functions = 8;            // nor the fit (reported over e_th): the warning comes before it
  const Encoded e = encode(metres, r.options());
  ASSERT_EQ(e.frames.size(), 1u);
  EXPECT_FALSE(e.frames[0].stats.met_threshold);
  ASSERT_EQ(e.warnings.size(), 1u);
  EXPECT_NE(e.warnings[0].find("layered: the samples' spacing differs 100×"), std::string::npos)
      << e.warnings[0];
  EXPECT_NE(e.warnings[0].find("--axis-scale 1,1,0.01"), std::string::npos) << e.warnings[0];
}

TEST(AxisScaleEncode, AFitThatNeedsAFunctionPerFewPointsStopsWithTheCauseAndTheFix) {
  // White noise on 24³ points: nothing to represent with fewer functions than points.
  Grid g;
  g.dims = {24, 24, 24};
  g.spacing = {1, 1, 1};
  auto points = std::make_shared<const PointSet>(PointSet::from_grid(g));
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0, 1);
  Samples s;
  s.points = points;
  for (std::size_t i = 0; i < points->size(); ++i) s.values.push_back(u(rng));
  s.source = "noise";
  EncodeOptions o = EncodeRequest{}.options();
  o.min_points_per_function = 1000;  // 13,824 points: the guard's floor, 256 functions
  o.min_guarded_functions = 256;
  TemporalEncoder encoder(Domain::fit(points->bounds()), o);
  try {
    encoder.encode(s);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stopped at 256 functions for 13824 points"), std::string::npos) << m;
    EXPECT_NE(m.find("--axis-scale"), std::string::npos) << m;
    EXPECT_NE(m.find("--min-points-per-function 0"), std::string::npos) << m;
  }
  // A cap the user gives is theirs: the step is encoded (and reported over e_th), not stopped.
  o.settings.max_functions = 100;
  TemporalEncoder capped(Domain::fit(points->bounds()), o);
  const Frame f = capped.encode(s);
  EXPECT_FALSE(f.stats.met_threshold);
  EXPECT_EQ(f.functions.size(), 100u);
}

TEST(AxisScaleEncode, BadWeightsAndOldLayoutsAreRefusedByName) {
  EncodeRequest r;
  r.axis_scale = std::array<double, 3>{1, 0, 1};
  EXPECT_THROW(r.options(), OptionError);
  r.axis_scale = std::array<double, 3>{1, 1, NAN};
  EXPECT_THROW(r.options(), OptionError);
  r.axis_scale = std::array<double, 3>{1, 1, 0.5};
  r.format_version = 3;
  try {
    r.options();
    ADD_FAILURE() << "no error";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "axis_scale");
  }
  r.format_version = 5;
  EXPECT_EQ(r.options().settings.format_version, 4u);  // the layout; the writer says 5
  r.axis_scale.reset();
  EXPECT_THROW(r.options(), OptionError);  // 5 without weights
  EncodeRequest m;
  m.min_points_per_function = -1;
  EXPECT_THROW(m.options(), OptionError);
}

}  // namespace
}  // namespace funcvol

// TransferFunction: presets, interpolation and the exact transparency test.
#include "funcvol/render/transfer_function.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

#include "funcvol/core/error.h"
#include "funcvol/render/colormap.h"

namespace funcvol {
namespace {

TEST(TransferFunction, InterpolatesLinearlyBetweenControlPointsOverTheValueRange) {
  const ColourPoint colour[] = {{0, {0, 0, 1}}, {0.5, {1, 0, 0}}, {1, {1, 1, 0}}};
  const OpacityPoint opacity[] = {{0, 0}, {1, 0.8}};
  // 5 entries over [10, 20]: entry i sits at 10 + 2.5 i.
  const TransferFunction tf("t", colour, opacity, 10, 20, 5);
  const Rgba mid = tf.lookup(15);
  EXPECT_FLOAT_EQ(mid.r, 1);
  EXPECT_FLOAT_EQ(mid.g, 0);
  EXPECT_FLOAT_EQ(mid.b, 0);
  EXPECT_FLOAT_EQ(mid.a, 0.4f);
  const Rgba q = tf.lookup(11.25);  // half-way between entries 0 and 1
  EXPECT_FLOAT_EQ(q.r, 0.25f);
  EXPECT_FLOAT_EQ(q.b, 0.75f);
  EXPECT_FLOAT_EQ(q.a, 0.1f);
  EXPECT_EQ(tf.lookup(-100), tf.table().front());  // clamped at the ends
  EXPECT_EQ(tf.lookup(100), tf.table().back());
}

TEST(TransferFunction, TransparentIsExactlyWhenEveryLookupInTheRangeHasZeroOpacity) {
  const TransferFunction tf = TransferFunction::preset("viridis", 0, 2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 2.5);
  for (int i = 0; i < 2000; ++i) {
    double a = u(rng), b = a + 0.2 * u(rng) * u(rng);
    if (b < a) std::swap(a, b);
    bool any = false;
    for (int k = 0; k <= 200; ++k) any |= tf.lookup(a + (b - a) * k / 200).a > 0;
    // A claimed-transparent range never holds a visible value. (Sampling can miss a tiny visible
    // piece, so only this direction is certain; the next assertion covers the other.)
    if (tf.transparent(a, b)) {
      EXPECT_FALSE(any) << a << " " << b;
    }
  }
  EXPECT_TRUE(tf.transparent(0, 0.3));  // the ramp starts at 20 % = 0.4
  EXPECT_FALSE(tf.transparent(0.3, 0.5));
  EXPECT_FALSE(tf.transparent(1.9, 1.95));
}

TEST(TransferFunction, PresetsSpanTheirColourMapsAndUnknownNamesAreRefused) {
  for (std::string_view name : TransferFunction::preset_names()) {
    const TransferFunction tf = TransferFunction::preset(name, -1, 1);
    EXPECT_EQ(tf.name(), name);
    EXPECT_EQ(tf.table().front().a, 0);  // the lowest values are always see-through
    EXPECT_GT(tf.table().back().a, 0);
  }
  const TransferFunction viridis = TransferFunction::preset("viridis", 0, 1);
  const auto end = table_entry(Colormap::Viridis, 255);  // matplotlib's last entry, unrounded
  EXPECT_NEAR(viridis.lookup(1).r, end[0], 1e-6);
  EXPECT_NEAR(viridis.lookup(1).g, end[1], 1e-6);
  const TransferFunction gray = TransferFunction::preset("grayscale", 0, 1);
  EXPECT_NEAR(gray.lookup(0.5).r, 0.5, 1e-6);
  EXPECT_NEAR(gray.lookup(0.5).g, 0.5, 1e-6);
  try {
    TransferFunction::preset("jet", 0, 1);
    FAIL() << "accepted an unknown preset";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("jet"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("viridis"), std::string::npos);
  }
  EXPECT_THROW(TransferFunction::preset("grayscale", 1, 1), Error);
}

// The default ("auto") against the distribution it was given: a room at 300 K where a tenth of
// the air is a warm layer (300.5–302 K) and 1 % a plume (up to 313 K) — the case where the
// tornado preset, clear below 45 % of the range, shows the plume alone.
TEST(TransferFunction, AutoOpacityFollowsTheValuesNotTheRange) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> background(300, 300.3), layer(300.5, 302), plume(302, 313);
  std::vector<double> v;
  for (int i = 0; i < 8900; ++i) v.push_back(background(rng));
  for (int i = 0; i < 1000; ++i) v.push_back(layer(rng));
  for (int i = 0; i < 100; ++i) v.push_back(plume(rng));
  const TransferFunction tf = TransferFunction::from_distribution(v, 300, 313);
  EXPECT_EQ(tf.name(), "auto");
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const double q50 = sorted[4999], q90 = sorted[8999], q99 = sorted[9899];
  EXPECT_EQ(tf.lookup(q50 - 0.06).a, 0.0f);  // the background half is clear (a table entry
                                             // below the knot: 13 / 255 K)
  // The knots sit at the quantiles.
  ASSERT_EQ(tf.opacity_points().size(), 5u);
  EXPECT_NEAR(tf.opacity_points()[1].x * 13 + 300, q50, 1e-9);
  EXPECT_NEAR(tf.opacity_points()[2].x * 13 + 300, q90, 1e-9);
  EXPECT_NEAR(tf.opacity_points()[3].x * 13 + 300, q99, 1e-9);
  EXPECT_NEAR(tf.lookup(q90).a, 0.04, 0.01);  // the table's linear steps around the knot
  // The warm layer is seen; under the tornado preset it is not.
  const TransferFunction tornado = TransferFunction::preset("tornado", 300, 313);
  EXPECT_GT(tf.lookup(301.5).a, 0.005f);
  EXPECT_EQ(tornado.lookup(301.5).a, 0.0f);
  // A constant field and no values still give an increasing ramp inside the range.
  const std::vector<double> flat(100, 300.0);
  for (const TransferFunction& t : {TransferFunction::from_distribution(flat, 300, 313),
                                    TransferFunction::from_distribution({}, 300, 313)}) {
    const auto o = t.opacity_points();
    for (std::size_t i = 1; i < o.size(); ++i) EXPECT_GT(o[i].x, o[i - 1].x) << t.name();
    EXPECT_GT(t.lookup(313).a, 0.3f);
  }
  EXPECT_THROW(TransferFunction::from_distribution(v, 1, 1), Error);
}

}  // namespace
}  // namespace funcvol

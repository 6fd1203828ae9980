#include "funcvol/data/generators.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <filesystem>
#include <fstream>
#include "funcvol/core/error.h"
#include "funcvol/data/turbulence.h"

namespace funcvol {
namespace {

// Runs the independent numpy reference (tests/reference/tornado.py, written from the published
// formula apart from our generator) and compares every value. Never skipped: scripts/install-deps
// installs Debian's python3-numpy.
TEST(Tornado, EqualsTheIndependentNumpyReference) {
  const std::filesystem::path ref =
      std::filesystem::path(FUNCVOL_SOURCE_DIR) / "tests" / "reference" / "tornado.py";
  ASSERT_TRUE(std::filesystem::exists(ref)) << ref;
  ASSERT_TRUE(std::filesystem::exists(FUNCVOL_PYTHON)) << FUNCVOL_PYTHON;
  const auto out = std::filesystem::temp_directory_path() /
                   ("funcvol_tornado_ref_" + std::to_string(::getpid()) + ".f32");
  const int n = 17;
  for (int t : {0, 37, 99}) {
    const std::string cmd = std::string(FUNCVOL_PYTHON) + " -c \"import sys; sys.path.insert(0, '" +
                            ref.parent_path().string() +
                            "'); import tornado; tornado.tornado_magnitude(" + std::to_string(n) +
                            ", " + std::to_string(t) + ").tofile('" + out.string() + "')\"";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::vector<float> expected(std::size_t(n) * n * n);
    std::ifstream in(out, std::ios::binary);
    in.read(reinterpret_cast<char*>(expected.data()), std::streamsize(expected.size() * 4));
    ASSERT_TRUE(in.good());
    const auto ours = tornado_magnitude(n, t);
    ASSERT_EQ(ours.size(), expected.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < ours.size(); ++i)
      if (std::abs(ours[i] - expected[i]) > 1e-6f * (1 + std::abs(expected[i]))) ++differ;
    EXPECT_EQ(differ, 0u) << "step " << t;
  }
  std::filesystem::remove(out);
}

TEST(Generators, GaussiansFieldIsTheSumOfItsKnownFunctions) {
  const PointSet points = PointSet::from_grid(unit_grid(9));
  const auto values = gaussians_field(points, 5);
  const auto gs = moving_gaussians(5);
  for (std::size_t i = 0; i < points.size(); i += 37) {
    double v = 0;
    for (const Gaussian& g : gs) v += g.value(points.positions[i]);
    EXPECT_FLOAT_EQ(values[i], float(v));
  }
  // They move: the first centre differs between steps.
  EXPECT_NE(moving_gaussians(0)[0].center.x, moving_gaussians(10)[0].center.x);
}

TEST(Generators, SeriesStreamsStepsWithSharedPoints) {
  auto series = generated_series(Generator::Tornado, 8, 3);
  EXPECT_EQ(series->step_count(), 3u);
  const Samples a = series->read_step(0), b = series->read_step(2);
  EXPECT_EQ(a.points.get(), b.points.get());
  EXPECT_EQ(b.time, 2.0);
  EXPECT_TRUE(a.points->grid.has_value());
  EXPECT_THROW(generated_series(Generator::Tornado, 1, 3), Error);
  EXPECT_THROW(generated_series(Generator::Tornado, 8, 0), Error);
}

TEST(Generators, TurbulenceSeriesIsTheFieldOfItsSeed) {
  auto series = generated_series(Generator::Turbulence, 10, 4, 5);
  EXPECT_EQ(series->field_name(), "vorticity");
  EXPECT_NE(series->description().find("seed 5"), std::string::npos) << series->description();
  TurbulenceOptions o;
  o.seed = 5;
  const auto expected = TurbulenceField(o).vorticity_magnitude(unit_grid(10), 3);
  const Samples s = series->read_step(3);
  ASSERT_EQ(s.values.size(), expected.size());
  EXPECT_EQ(std::memcmp(s.values.data(), expected.data(), expected.size() * sizeof(float)), 0);
  const Samples other = generated_series(Generator::Turbulence, 10, 4, 6)->read_step(3);
  EXPECT_NE(std::memcmp(other.values.data(), expected.data(), expected.size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace funcvol

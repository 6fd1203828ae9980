// The raw series format: RawSeriesWriter round trips, and hand-written series.json + binaries.
#include "funcvol/io/raw_series.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "funcvol/io/series_reader.h"
#include "io_test_support.h"

namespace funcvol::test {
namespace {

std::vector<float> analytic_values(const PointSet& points, double t) {
  std::vector<float> values;
  for (const Vec3& p : points.positions) values.push_back(field(p.x, p.y, p.z, t));
  return values;
}

std::vector<float> interleaved(const std::vector<Vec3>& positions) {
  std::vector<float> xyz;
  for (const Vec3& p : positions) xyz.insert(xyz.end(), {float(p.x), float(p.y), float(p.z)});
  return xyz;
}

TEST(RawSeries, WriterRoundTripOnAGridStoresNoPointsFile) {
  TempDir dir;
  const Grid grid{{4, 3, 2}, Vec3{1, 2, 3}, Vec3{0.5, 0.25, 2}};
  auto points = std::make_shared<const PointSet>(PointSet::from_grid(grid));
  RawSeriesWriter writer(dir / "out", "T", points, false);
  for (int t = 0; t < 3; ++t) writer.write_step(0.5 * t, analytic_values(*points, 0.5 * t));
  EXPECT_FALSE(fs::exists(dir / "out")) << "nothing in place before finish";
  writer.finish();
  EXPECT_FALSE(fs::exists(dir / "out" / "points.f32"));
  EXPECT_TRUE(fs::exists(dir / "out" / "T_0002.f32"));

  auto series = open_series(dir.str("out"));
  ASSERT_EQ(series->step_count(), 3u);
  std::shared_ptr<const PointSet> first;
  for (std::size_t t = 0; t < 3; ++t) {
    Samples s = series->read_step(t);
    EXPECT_EQ(s.time, 0.5 * double(t));
    ASSERT_TRUE(s.points->grid);
    EXPECT_EQ(*s.points->grid, grid);
    expect_field(s, points->positions, 0.5 * double(t));
    if (!first) first = s.points;
    EXPECT_EQ(s.points.get(), first.get()) << "one PointSet for all steps";
  }
}

TEST(RawSeries, WriterRoundTripWithMovingPoints) {
  TempDir dir;
  auto still = std::make_shared<const PointSet>(PointSet{scattered_points(10), std::nullopt});
  auto moved = std::make_shared<const PointSet>(PointSet{scattered_points(10, 2.0f), std::nullopt});
  {
    RawSeriesWriter writer(dir / "p", "density", still, false);
    writer.write_step(0, analytic_values(*still, 0));
    writer.write_step(1, analytic_values(*moved, 1), moved);
    writer.write_step(2, analytic_values(*moved, 2), moved);
    writer.finish();
  }
  auto series = open_series(dir.str("p"), {"density"});
  Samples s0 = series->read_step(0), s1 = series->read_step(1), s2 = series->read_step(2);
  expect_field(s0, still->positions, 0);
  expect_field(s1, moved->positions, 1);
  expect_field(s2, moved->positions, 2);
  EXPECT_EQ(s1.points.get(), s2.points.get());
  EXPECT_NE(s0.points.get(), s1.points.get());
}

TEST(RawSeries, HandWrittenSeriesWithPerStepPointsReads) {
  TempDir dir;
  const auto a = scattered_points(6), b = scattered_points(6, -1.0f);
  write_floats(dir / "points.f32", interleaved(a));
  write_floats(dir / "moved.f32", interleaved(b));
  PointSet pa{a, std::nullopt}, pb{b, std::nullopt};
  write_floats(dir / "v0.f32", analytic_values(pa, 0));
  write_floats(dir / "v1.f32", analytic_values(pb, 3));
  write_text(dir / "series.json", R"({"format":"funcvol-raw-series","version":1,"count":6,
    "field":"T","points":"points.f32","steps":[{"time":0,"values":"v0.f32"},
    {"time":3,"values":"v1.f32","points":"moved.f32"}]})");
  auto series = open_series(dir.str("series.json"));
  expect_field(series->read_step(0), a, 0);
  Samples s1 = series->read_step(1);
  expect_field(s1, b, 3);
  EXPECT_EQ(s1.time, 3);
  EXPECT_EQ(s1.source, dir.str("v1.f32"));
}

TEST(RawSeries, TruncatedValuesFileIsAnErrorGivingExactSizes) {
  TempDir dir;
  write_floats(dir / "T_0000.f32", std::vector<float>(32768, 1.0f));
  write_text((dir / "T_0003.f32"), std::string(131068, '\0'));
  write_text(dir / "series.json", R"({"format":"funcvol-raw-series","version":1,"count":32768,
    "field":"T","grid":{"dims":[32,32,32],"origin":[0,0,0],"spacing":[1,1,1]},
    "steps":[{"time":0,"values":"T_0000.f32"},{"time":1,"values":"T_0003.f32"}]})");
  EXPECT_EQ(error_of([&] { open_series(dir.path().string()); }),
            dir.str("T_0003.f32") + ": 131068 bytes, expected 131072 (32768 float32 values)");
}

TEST(RawSeries, InvalidSeriesJsonIsAnErrorNamingTheProblem) {
  TempDir dir;
  write_floats(dir / "v.f32", std::vector<float>(2, 1.0f));
  write_floats(dir / "p.f32", std::vector<float>(6, 1.0f));
  write_text(dir / "empty.f32", "");
  struct Case {
    std::string json, expected;
  };
  const std::vector<Case> cases = {
      {R"({"format":"other","version":1})", "\"format\" is not"},
      {R"({"format":"funcvol-raw-series","version":2})", "version 2 is not supported"},
      {R"({"format":"funcvol-raw-series","version":1,"count":2,"field":"T","points":"p.f32",
         "steps":[{"time":0,"values":"nope.f32"}]})",
       "nope.f32: no such file"},
      {R"({"format":"funcvol-raw-series","version":1,"count":2,"field":"T",
         "steps":[{"time":0,"values":"v.f32"}]})",
       "neither \"points\" nor \"grid\""},
      {R"({"format":"funcvol-raw-series","version":1,"count":2,"field":"T",
         "grid":{"dims":[3,1,1],"origin":[0,0,0],"spacing":[1,1,1]},
         "steps":[{"time":0,"values":"v.f32"}]})",
       "grid has 3 points, \"count\" is 2"},
      {R"({"format":"funcvol-raw-series","version":1,"count":2,"field":"T","points":"p.f32",
         "steps":[{"values":"v.f32"}]})",
       "step 0: missing \"time\""},
      {R"({"format":)", "invalid JSON"},
      // 2⁶² values of 4 bytes wrap to 0 bytes: an empty values file used to pass the size check
      // and the step's read then asked for 16 EiB.
      {R"({"format":"funcvol-raw-series","version":1,"count":4611686018427387904,"field":"T",
         "points":"empty.f32","steps":[{"time":0,"values":"empty.f32"}]})",
       "\"count\" is 4611686018427387904, more than"},
      // 2³⁰·(2²⁹+1)·32 = 2⁶⁴ + 2³⁵ nodes wrap to "count".
      {R"({"format":"funcvol-raw-series","version":1,"count":34359738368,"field":"T",
         "grid":{"dims":[1073741824,536870913,32],"origin":[0,0,0],"spacing":[1,1,1]},
         "steps":[{"time":0,"values":"empty.f32"}]})",
       "nodes overflow 64 bits"},
  };
  for (const Case& c : cases) {
    write_text(dir / "series.json", c.json);
    const std::string message = error_of([&] { open_series(dir.path().string()); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

TEST(RawSeries, OtherFieldNameIsAnErrorListingTheSeriesField) {
  TempDir dir;
  auto points = std::make_shared<const PointSet>(PointSet{scattered_points(3), std::nullopt});
  RawSeriesWriter writer(dir / "s", "T", points, false);
  writer.write_step(0, std::vector<float>{1, 2, 3});
  writer.finish();
  EXPECT_NE(
      error_of([&] { open_series(dir.str("s"), {"rho"}); }).find("'rho' not found; available: T"),
      std::string::npos);
}

TEST(RawSeries, ExistingDirectoryNeedsOverwriteAndMustBeOurs) {
  TempDir dir;
  auto points = std::make_shared<const PointSet>(PointSet{scattered_points(3), std::nullopt});
  fs::create_directories(dir / "s");
  write_text(dir / "s" / "old.txt", "old");
  EXPECT_EQ(error_of([&] { RawSeriesWriter(dir / "s", "T", points, false); }),
            dir.str("s") + ": exists; use --force to overwrite");
  // A directory of the user's stays, even with overwrite (gen --force used to empty it).
  EXPECT_NE(error_of([&] {
              RawSeriesWriter(dir / "s", "T", points, true);
            }).find("a directory funcvol did not write"),
            std::string::npos);
  EXPECT_EQ(read_text(dir / "s" / "old.txt"), "old");
  // One we wrote is replaced as a whole.
  for (float v : {1.0f, 4.0f}) {
    RawSeriesWriter writer(dir / "t", "T", points, true);
    writer.write_step(0, std::vector<float>{v, 2, 3});
    writer.finish();
  }
  EXPECT_EQ(open_series(dir.str("t"))->read_step(0).values, (std::vector<float>{4, 2, 3}));
}

TEST(RawSeries, AbandonedWriterLeavesNothingBehind) {
  TempDir dir;
  auto points = std::make_shared<const PointSet>(PointSet{scattered_points(3), std::nullopt});
  {
    RawSeriesWriter writer(dir / "s", "T", points, false);
    writer.write_step(0, std::vector<float>{1, 2, 3});
    EXPECT_NE(error_of([&] {
                writer.write_step(1, std::vector<float>{1, 2});
              }).find("2 values for 3"),
              std::string::npos);
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(RawSeries, WriteRawSeriesCopiesAnotherSeries) {
  TempDir dir;
  auto points = std::make_shared<const PointSet>(PointSet{scattered_points(5), std::nullopt});
  {
    RawSeriesWriter writer(dir / "a", "T", points, false);
    writer.write_step(1.5, analytic_values(*points, 1.5));
    writer.write_step(2.5, analytic_values(*points, 2.5));
    writer.finish();
  }
  auto source = open_series(dir.str("a"));
  write_raw_series(dir / "b", *source, "T", false);
  auto copy = open_series(dir.str("b"));
  ASSERT_EQ(copy->step_count(), 2u);
  EXPECT_EQ(copy->read_step(1).time, 2.5);
  expect_field(copy->read_step(1), points->positions, 2.5);
  EXPECT_FALSE(fs::exists(dir / "b" / "points_0001.f32")) << "still points are not repeated";
}

}  // namespace
}  // namespace funcvol::test

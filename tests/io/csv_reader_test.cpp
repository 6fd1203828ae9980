// CSV input: one file per step, or one file with a t column; errors name file and line.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "funcvol/io/series_reader.h"
#include "io_test_support.h"

namespace funcvol::test {
namespace {

// Rows of the analytic field at `positions`, formatted with full float precision.
std::string csv_rows(const std::vector<Vec3>& positions, double t, bool with_t) {
  std::string text;
  for (const Vec3& p : positions) {
    if (with_t) text += fmt::format("{},", t);
    text += fmt::format("{},{},{},{}\n", p.x, p.y, p.z, field(p.x, p.y, p.z, t));
  }
  return text;
}

TEST(CsvReader, OneFilePerStepReadsPositionsAndValues) {
  TempDir dir;
  const auto positions = scattered_points(9);
  for (int i = 0; i < 3; ++i)
    write_text(dir / fmt::format("s{}.csv", i),
               "x,y,z,temperature\n" + csv_rows(positions, i, false));
  auto series = open_series(dir.path().string());
  ASSERT_EQ(series->step_count(), 3u);
  std::shared_ptr<const PointSet> first;
  for (std::size_t i = 0; i < 3; ++i) {
    Samples s = series->read_step(i);
    expect_field(s, positions, double(i));
    EXPECT_EQ(s.time, double(i));
    if (!first) first = s.points;
    EXPECT_EQ(s.points.get(), first.get()) << "same positions, one PointSet";
  }
}

// "T" is how temperature is usually named: it is a value column, only a lower-case t is time.
TEST(CsvReader, UpperCaseTIsAValueNotTime) {
  TempDir dir;
  const auto positions = scattered_points(9);
  for (int i = 0; i < 2; ++i)
    write_text(dir / fmt::format("s{}.csv", i), "x,y,z,T\n" + csv_rows(positions, i, false));
  auto series = open_series(dir.path().string());
  ASSERT_EQ(series->step_count(), 2u);
  expect_field(series->read_step(1), positions, 1.0);
  EXPECT_EQ(series->field_name(), "T");  // the column read names the field
  auto named = open_series(dir.path().string(), ReadOptions{"T"});
  expect_field(named->read_step(0), positions, 0.0);
}

TEST(CsvReader, TColumnGroupsRowsIntoStepsInIncreasingT) {
  TempDir dir;
  const auto a = scattered_points(4), b = scattered_points(6, 1.0f);
  // Steps out of order and one step split in two runs of rows.
  const std::string text = "t,x,y,z,value\n" + csv_rows(b, 2.5, true) + csv_rows(a, 0.5, true) +
                           "\n# a comment\n" + csv_rows(b, 2.5, true);
  write_text(dir / "all.csv", text);
  auto series = open_series(dir.str("all.csv"));
  ASSERT_EQ(series->step_count(), 2u);
  Samples s0 = series->read_step(0), s1 = series->read_step(1);
  EXPECT_EQ(s0.time, 0.5);
  EXPECT_EQ(s1.time, 2.5);
  expect_field(s0, a, 0.5);
  std::vector<Vec3> twice = b;
  twice.insert(twice.end(), b.begin(), b.end());
  expect_field(s1, twice, 2.5);
}

TEST(CsvReader, FieldPicksTheValueColumnAndParaViewNamesWork) {
  TempDir dir;
  write_text(dir / "p.csv",
             "\"rho\",\"Points:0\",\"Points:1\",\"Points:2\",\"v:0\",\"v:1\",\"v:2\"\n"
             "7, 1, 2, 3, 3, 4, 0\n"
             "8, 4, 5, 6, 0, 0, -2\n");
  Samples rho = open_series(dir.str("p.csv"))->read_step(0);
  EXPECT_EQ(rho.values, (std::vector<float>{7, 8}));
  EXPECT_EQ(rho.points->positions[1], (Vec3{4, 5, 6}));
  EXPECT_EQ(open_series(dir.str("p.csv"), {"v:magnitude"})->read_step(0).values,
            (std::vector<float>{5, 2}));
  EXPECT_NE(error_of([&] {
              open_series(dir.str("p.csv"), {"v"})->read_step(0);
            }).find("add ':magnitude'"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              open_series(dir.str("p.csv"), {"q"})->read_step(0);
            }).find("'q' not found; available: rho, Points:0"),
            std::string::npos);
}

TEST(CsvReader, BadLinesAreErrorsWithFileAndLineNumber) {
  TempDir dir;
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"x,y,z,v\n0,0,0,1\n1,1,1\n", "bad.csv:3: 3 columns, expected 4"},
      {"x,y,z,v\n0,0,0,1\n\n1,1,abc,2\n", "bad.csv:4: column 'z': 'abc' is not a number"},
      {"x,y,z,v\n0,0,0,nan\n", "bad.csv:2: column 'v' is NaN"},
      {"x,y,z,v\n0,0,0,1e999\n", "bad.csv:2: column 'v': '1e999' is not a number"},
      {"x,y,z,v\n0,0,0,\n", "bad.csv:2: column 'v': '' is not a number"},
      {"0,0,0,1\n", "bad.csv:1: no header line"},
      {"a,b,c,v\n0,0,0,1\n", "bad.csv:1: needs columns x, y, z (columns: a, b, c, v)"},
      {"", "bad.csv: empty (no header line)"},
      {"x,y,z,v\n", "bad.csv: no points"},
      // A 5 MB token is quoted by its first 40 bytes, not echoed whole.
      {"x,y,z,v\n0,0,0," + std::string(5'000'000, '9') + "x\n",
       "bad.csv:2: column 'v': '9999999999999999999999999999999999999999… (5000001 bytes)' is "
       "not a number"},
  };
  for (const Case& c : cases) {
    write_text(dir / "bad.csv", c.text);
    const std::string message = error_of([&] { open_series(dir.str("bad.csv"))->read_step(0); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

// Excel writes a UTF-8 byte order mark before the header: "\xEF\xBB\xBFx" is still column x.
TEST(CsvReader, ByteOrderMarkBeforeTheHeaderIsIgnored) {
  TempDir dir;
  const auto positions = scattered_points(5);
  write_text(dir / "bom.csv", "\xEF\xBB\xBFx,y,z,v\n" + csv_rows(positions, 0, false));
  expect_field(open_series(dir.str("bom.csv"))->read_step(0), positions, 0);
}

// A FIFO (or a device) named as input: opening it for reading would block until a writer came.
TEST(CsvReader, FifoIsRefusedWithoutOpeningIt) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "pipe.csv").c_str(), 0600), 0);
  EXPECT_EQ(error_of([&] { open_series(dir.str("pipe.csv")); }),
            dir.str("pipe.csv") + ": not a regular file (a FIFO, device or socket)");
}

TEST(CsvReader, BadTValueIsFoundWhenTheFileIsOpened) {
  TempDir dir;
  write_text(dir / "t.csv", "x,y,z,v,t\n0,0,0,1,0\n0,0,0,1,later\n");
  EXPECT_NE(error_of([&] { open_series(dir.str("t.csv")); }).find("t.csv:3: column 't'"),
            std::string::npos);
}

TEST(CsvReader, GlobOfCsvFilesIsOneStepPerFile) {
  TempDir dir;
  const auto positions = scattered_points(3);
  for (int i : {12, 4})
    write_text(dir / fmt::format("f_{}.csv", i), "x,y,z,v\n" + csv_rows(positions, i, false));
  auto series = open_series(dir.str("f_*.csv"));
  ASSERT_EQ(series->step_count(), 2u);
  expect_field(series->read_step(0), positions, 4);
  expect_field(series->read_step(1), positions, 12);
}

}  // namespace
}  // namespace funcvol::test

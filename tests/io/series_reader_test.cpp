// open_series: which family a spec names, and in which order its steps come.
#include "funcvol/io/series_reader.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <vtkXMLImageDataWriter.h>

#include "funcvol/io/raw_series.h"
#include "io_test_support.h"

namespace funcvol::test {
namespace {

const Grid kGrid{{3, 2, 2}, Vec3{0, 0, 0}, Vec3{0.5, 0.5, 0.5}};

// A .vti whose values are the analytic field at time t (VTK writes it).
void write_step_vti(const fs::path& file, double t) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(kGrid.dims[0], kGrid.dims[1], kGrid.dims[2]);
  image->SetSpacing(kGrid.spacing.x, kGrid.spacing.y, kGrid.spacing.z);
  image->GetPointData()->AddArray(field_array(PointSet::from_grid(kGrid).positions, "T", t));
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(file.c_str());
  ASSERT_EQ(writer->Write(), 1);
}

TEST(SeriesReader, DirectoryListsStepsInNaturalOrderWithIndexAsTime) {
  TempDir dir;
  for (int i : {10, 2, 1, 0}) write_step_vti(dir / ("s_" + std::to_string(i) + ".vti"), i);
  write_text(dir / "notes.txt", "ignored");
  auto series = open_series(dir.path().string());
  ASSERT_EQ(series->step_count(), 4u);
  const int expected[] = {0, 1, 2, 10};
  for (std::size_t i = 0; i < 4; ++i) {
    Samples s = series->read_step(i);
    EXPECT_EQ(s.source, dir.str("s_" + std::to_string(expected[i]) + ".vti"));
    EXPECT_EQ(s.time, double(i));
    expect_field(s, PointSet::from_grid(kGrid).positions, expected[i]);
  }
}

TEST(SeriesReader, GlobMatchesOnlyItsFilesInNaturalOrder) {
  TempDir dir;
  for (int i : {11, 3, 7}) write_step_vti(dir / ("out_" + std::to_string(i) + ".vti"), i);
  write_step_vti(dir / "other_1.vti", 99);
  auto series = open_series(dir.str("out_*.vti"));
  ASSERT_EQ(series->step_count(), 3u);
  EXPECT_EQ(series->read_step(0).source, dir.str("out_3.vti"));
  EXPECT_EQ(series->read_step(2).source, dir.str("out_11.vti"));
  EXPECT_NE(series->description().find("3 steps"), std::string::npos) << series->description();
}

TEST(SeriesReader, GlobWithoutMatchesIsAnError) {
  TempDir dir;
  const std::string pattern = dir.str("none_*.vtu");
  EXPECT_EQ(error_of([&] { open_series(pattern); }), fmt::format("'{}': no files match", pattern));
}

TEST(SeriesReader, DirectoryWithSeriesJsonIsARawSeries) {
  TempDir dir;
  auto points = std::make_shared<const PointSet>(PointSet::from_grid(kGrid));
  {
    RawSeriesWriter writer(dir / "raw", "T", points, false);
    std::vector<float> values(points->size(), 4.0f);
    writer.write_step(0.5, values);
    writer.finish();
  }
  write_step_vti(dir / "raw" / "stray.vti", 0);  // series.json wins over the listing
  for (const std::string& spec : {dir.str("raw"), dir.str("raw/series.json")}) {
    auto series = open_series(spec);
    ASSERT_EQ(series->step_count(), 1u) << spec;
    EXPECT_EQ(series->read_step(0).time, 0.5);
    EXPECT_NE(series->description().find("raw series"), std::string::npos);
  }
}

TEST(SeriesReader, UnreadableSpecsAreErrorsNamingThem) {
  TempDir dir;
  EXPECT_EQ(error_of([&] { open_series(dir.str("missing.vti")); }),
            dir.str("missing.vti") + ": no such file or directory");
  fs::create_directories(dir / "empty");
  EXPECT_NE(error_of([&] { open_series(dir.str("empty")); }).find("no series.json"),
            std::string::npos);
  write_text(dir / "a.txt", "x");
  EXPECT_NE(error_of([&] { open_series(dir.str("a.txt")); }).find("unknown input type"),
            std::string::npos);
  write_text(dir / "other.json", "{}");
  EXPECT_NE(error_of([&] { open_series(dir.str("other.json")); }).find("not a funcvol raw series"),
            std::string::npos);
  fs::create_directories(dir / "mixed");
  write_step_vti(dir / "mixed" / "a.vti", 0);
  write_text(dir / "mixed" / "b.csv", "x,y,z,v\n0,0,0,1\n");
  EXPECT_NE(error_of([&] { open_series(dir.str("mixed")); }).find("mixes 1 VTK files and 1 CSV"),
            std::string::npos);
}

TEST(SeriesReader, StepOutOfRangeIsAnError) {
  TempDir dir;
  write_step_vti(dir / "a.vti", 0);
  auto series = open_series(dir.str("a.vti"));
  EXPECT_NE(error_of([&] { series->read_step(1); }).find("out of range"), std::string::npos);
}

TEST(FieldSpec, MagnitudeSuffixIsSplitOff) {
  EXPECT_EQ(FieldSpec::parse("velocity:magnitude").name, "velocity");
  EXPECT_TRUE(FieldSpec::parse("velocity:magnitude").magnitude);
  EXPECT_FALSE(FieldSpec::parse("Points:0").magnitude);
  EXPECT_EQ(FieldSpec::parse("Points:0").name, "Points:0");
  EXPECT_EQ(FieldSpec::parse("").name, "");
  EXPECT_NE(error_of([] { FieldSpec::parse(":magnitude"); }).find("no array name"),
            std::string::npos);
}

}  // namespace
}  // namespace funcvol::test

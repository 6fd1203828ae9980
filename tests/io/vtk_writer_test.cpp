// write_vti / write_pvd / PvdExport, read back by VTK's own reader.
#include "funcvol/io/vtk_writer.h"

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkXMLImageDataReader.h>

#include "funcvol/io/series_reader.h"
#include "io_test_support.h"

namespace funcvol::test {
namespace {

const Grid kGrid{{5, 4, 3}, Vec3{-2, 1, 0.5}, Vec3{0.25, 0.5, 1}};

std::vector<float> analytic_values(const Grid& grid, double t = 0) {
  std::vector<float> values;
  for (const Vec3& p : PointSet::from_grid(grid).positions)
    values.push_back(field(p.x, p.y, p.z, t));
  return values;
}

// Reads a .vti with VTK and checks geometry and the named array against grid/values.
void expect_vti(const fs::path& file, const Grid& grid, const std::vector<float>& values,
                const std::string& name) {
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  ASSERT_TRUE(image);
  int dims[3];
  image->GetDimensions(dims);
  EXPECT_EQ(dims[0], grid.dims[0]);
  EXPECT_EQ(dims[1], grid.dims[1]);
  EXPECT_EQ(dims[2], grid.dims[2]);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(image->GetOrigin()[a], grid.origin[a]);
    EXPECT_EQ(image->GetSpacing()[a], grid.spacing[a]);
  }
  vtkDataArray* array = image->GetPointData()->GetArray(name.c_str());
  ASSERT_TRUE(array) << name;
  ASSERT_EQ(array->GetNumberOfTuples(), vtkIdType(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    EXPECT_EQ(float(array->GetComponent(vtkIdType(i), 0)), values[i]) << i;
}

TEST(VtkWriter, WriteVtiIsReadBackByVtkExactly) {
  TempDir dir;
  const auto values = analytic_values(kGrid);
  write_vti(dir / "v.vti", kGrid, values, "density");
  expect_vti(dir / "v.vti", kGrid, values, "density");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1)
      << "no temporary left";
}

TEST(VtkWriter, WriteVtiRejectsWrongValueCountAndKeepsNoFile) {
  TempDir dir;
  const std::string message =
      error_of([&] { write_vti(dir / "v.vti", kGrid, std::vector<float>(7), "d"); });
  EXPECT_EQ(message, dir.str("v.vti") + ": 7 values for a grid of 60 points");
  EXPECT_TRUE(fs::is_empty(dir.path()));
  write_vti(dir / "v.vti", kGrid, analytic_values(kGrid), "d");
  EXPECT_NE(error_of([&] {
              write_vti(dir / "v.vti", kGrid, analytic_values(kGrid), "d", false);
            }).find("exists; use --force"),
            std::string::npos);
}

TEST(VtkWriter, PvdExportWritesFolderOfStepsAndCollection) {
  TempDir dir;
  {
    PvdExport out(dir / "out.pvd", false);
    for (int t = 0; t < 3; ++t)
      out.add_step(0.25 * t, kGrid, analytic_values(kGrid, 0.25 * t), "T");
    EXPECT_FALSE(fs::exists(dir / "out.pvd"));
    EXPECT_FALSE(fs::exists(dir / "out"));
    out.finish();
  }
  for (int t = 0; t < 3; ++t)
    expect_vti(dir / "out" / ("out_000" + std::to_string(t) + ".vti"), kGrid,
               analytic_values(kGrid, 0.25 * t), "T");
  // Our reader agrees on times, grid and values (an independent parse of the .pvd is below).
  auto series = open_series(dir.str("out.pvd"));
  ASSERT_EQ(series->step_count(), 3u);
  Samples s2 = series->read_step(2);
  EXPECT_EQ(s2.time, 0.5);
  EXPECT_EQ(*s2.points->grid, kGrid);
  EXPECT_EQ(s2.values, analytic_values(kGrid, 0.5));
  std::ifstream pvd(dir / "out.pvd");
  const std::string text((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  EXPECT_NE(
      text.find("<DataSet timestep=\"0.25\" group=\"\" part=\"0\" file=\"out/out_0001.vti\"/>"),
      std::string::npos)
      << text;
}

TEST(VtkWriter, PvdExportWithoutFinishLeavesNothing) {
  TempDir dir;
  {
    PvdExport out(dir / "out.pvd", false);
    out.add_step(0, kGrid, analytic_values(kGrid), "T");
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(VtkWriter, PvdExportNeedsOverwriteForAnExistingFolderOrPvd) {
  TempDir dir;
  fs::create_directories(dir / "out");
  EXPECT_EQ(error_of([&] { PvdExport(dir / "out.pvd", false); }),
            dir.str("out") + ": exists; use --force to overwrite");
  write_text(dir / "out" / "out_0007.vti", "stale");
  // A folder funcvol did not write is never replaced, not even with overwrite.
  EXPECT_NE(error_of([&] { PvdExport(dir / "out.pvd", true); }).find("did not write"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out" / "out_0007.vti"));
  fs::remove_all(dir / "out");
  for (int run = 0; run < 2; ++run) {
    PvdExport out(dir / "out.pvd", run > 0);
    out.add_step(1, kGrid, analytic_values(kGrid), "T");
    if (run == 0) out.add_step(2, kGrid, analytic_values(kGrid), "T");
    out.finish();
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "out_0001.vti")) << "the old folder is replaced whole";
  EXPECT_TRUE(fs::exists(dir / "out" / "out_0000.vti"));
}

TEST(VtkWriter, WritePvdEscapesFileNames) {
  TempDir dir;
  write_pvd(dir / "c.pvd", {{1.5, "a&b.vti"}, {3, "c.vti"}});
  std::ifstream pvd(dir / "c.pvd");
  const std::string text((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("timestep=\"1.5\" group=\"\" part=\"0\" file=\"a&amp;b.vti\""),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace funcvol::test

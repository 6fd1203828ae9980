// Hand-written .pvd collections referencing files written by VTK.
#include <gtest/gtest.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include "funcvol/io/series_reader.h"
#include "io_test_support.h"

namespace funcvol::test {
namespace {

void write_vtp(const fs::path& file, const std::vector<Vec3>& positions, double t) {
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(vtk_points(positions));
  poly->GetPointData()->AddArray(field_array(positions, "T", t));
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(poly);
  writer->SetFileName(file.c_str());
  ASSERT_EQ(writer->Write(), 1);
}

std::string pvd_text(const std::string& datasets) {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n" +
         datasets + "</Collection>\n</VTKFile>\n";
}

TEST(PvdReader, StepsAreSortedByTimestepAndFilesAreRelativeToThePvd) {
  TempDir dir;
  fs::create_directories(dir / "run" / "data");
  const auto positions = scattered_points(7);
  write_vtp(dir / "run" / "data" / "s_a.vtp", positions, 0.5);
  write_vtp(dir / "run" / "data" / "s_b.vtp", positions, 0.0);
  write_vtp(dir / "run" / "data" / "s_c.vtp", positions, 1.25);
  write_text(dir / "run" / "c.pvd",
             pvd_text("<DataSet timestep=\"0.5\" part=\"0\" file=\"data/s_a.vtp\"/>\n"
                      "<DataSet timestep=\"1.25\" part=\"0\" file=\"data/s_c.vtp\"/>\n"
                      "<DataSet timestep=\"0\" part=\"0\" file=\"data/s_b.vtp\"/>\n"));
  auto series = open_series(dir.str("run/c.pvd"));
  ASSERT_EQ(series->step_count(), 3u);
  const double times[] = {0.0, 0.5, 1.25};
  for (std::size_t i = 0; i < 3; ++i) {
    Samples s = series->read_step(i);
    EXPECT_EQ(s.time, times[i]);
    expect_field(s, positions, times[i]);
  }
  EXPECT_EQ(series->read_step(0).source, (dir / "run" / "data" / "s_b.vtp").string());
}

TEST(PvdReader, PartsOfOneTimestepAreConcatenated) {
  TempDir dir;
  const auto first = scattered_points(5), second = scattered_points(4, 3.0f);
  write_vtp(dir / "p0.vtp", first, 2);
  write_vtp(dir / "p1.vtp", second, 2);
  write_text(dir / "p.pvd", pvd_text("<DataSet timestep=\"2\" part=\"0\" file=\"p0.vtp\"/>\n"
                                     "<DataSet timestep=\"2\" part=\"1\" file=\"p1.vtp\"/>\n"));
  auto series = open_series(dir.str("p.pvd"));
  ASSERT_EQ(series->step_count(), 1u);
  std::vector<Vec3> all = first;
  all.insert(all.end(), second.begin(), second.end());
  expect_field(series->read_step(0), all, 2);
}

TEST(PvdReader, MissingReferencedFileIsAnErrorNamingIt) {
  TempDir dir;
  write_text(dir / "m.pvd", pvd_text("<DataSet timestep=\"0\" file=\"gone.vtp\"/>\n"));
  auto series = open_series(dir.str("m.pvd"));
  EXPECT_EQ(error_of([&] { series->read_step(0); }), dir.str("gone.vtp") + ": no such file");
}

TEST(PvdReader, MalformedCollectionsAreErrorsNamingThePvd) {
  TempDir dir;
  write_text(dir / "a.pvd", "<VTKFile type=\"Collection\"><Collection>");
  write_text(dir / "b.pvd", "<VTKFile type=\"UnstructuredGrid\"></VTKFile>");
  write_text(dir / "c.pvd", pvd_text(""));
  write_text(dir / "d.pvd", pvd_text("<DataSet timestep=\"soon\" file=\"x.vtp\"/>\n"));
  for (const char* name : {"a.pvd", "b.pvd", "c.pvd", "d.pvd"}) {
    const std::string message = error_of([&] { open_series(dir.str(name)); });
    EXPECT_EQ(message.rfind(dir.str(name) + ": ", 0), 0u) << message;
  }
  EXPECT_NE(error_of([&] { open_series(dir.str("d.pvd")); }).find("'soon' is not a number"),
            std::string::npos);
}

}  // namespace
}  // namespace funcvol::test

// Files written by VTK's own writers, read back through open_series.
#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataSetWriter.h>
#include <vtkFieldData.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "funcvol/io/series_reader.h"
#include "io_test_support.h"

namespace funcvol::test {
namespace {

const Grid kGrid{{4, 3, 2}, Vec3{-1, 0.5, 2}, Vec3{0.5, 0.25, 1}};

vtkSmartPointer<vtkImageData> analytic_image(const Grid& grid, double t = 0) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(grid.dims[0], grid.dims[1], grid.dims[2]);
  image->SetOrigin(grid.origin.x, grid.origin.y, grid.origin.z);
  image->SetSpacing(grid.spacing.x, grid.spacing.y, grid.spacing.z);
  image->GetPointData()->AddArray(field_array(PointSet::from_grid(grid).positions, "T", t));
  return image;
}

void write_vti_with_vtk(const fs::path& file, vtkImageData* image) {
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(file.c_str());
  ASSERT_EQ(writer->Write(), 1);
}

// Tetrahedra over scattered points: point data "T", a 3-vector "velocity", cell data "pressure".
vtkSmartPointer<vtkUnstructuredGrid> analytic_mesh(const std::vector<Vec3>& positions) {
  auto mesh = vtkSmartPointer<vtkUnstructuredGrid>::New();
  mesh->SetPoints(vtk_points(positions));
  for (vtkIdType c = 0; c + 3 < vtkIdType(positions.size()); c += 4) {
    vtkIdType ids[4] = {c, c + 1, c + 2, c + 3};
    mesh->InsertNextCell(VTK_TETRA, 4, ids);
  }
  mesh->GetPointData()->AddArray(field_array(positions, "T"));
  vtkNew<vtkDoubleArray> velocity;
  velocity->SetName("velocity");
  velocity->SetNumberOfComponents(3);
  for (const Vec3& p : positions) velocity->InsertNextTuple3(3 * p.x, 4 * p.x, 0);  // |v| = 5|x|
  mesh->GetPointData()->AddArray(velocity);
  vtkNew<vtkFloatArray> pressure;
  pressure->SetName("pressure");
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
    pressure->InsertNextValue(float(c) + 0.5f);
  mesh->GetCellData()->AddArray(pressure);
  return mesh;
}

void write_vtu_with_vtk(const fs::path& file, vtkUnstructuredGrid* mesh) {
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(mesh);
  writer->SetFileName(file.c_str());
  ASSERT_EQ(writer->Write(), 1);
}

TEST(VtkReader, ImageDataGivesGridPositionsXFastestAndExactValues) {
  TempDir dir;
  write_vti_with_vtk(dir / "a.vti", analytic_image(kGrid));
  auto series = open_series(dir.str("a.vti"));
  ASSERT_EQ(series->step_count(), 1u);
  Samples s = series->read_step(0);
  ASSERT_TRUE(s.points->grid);
  EXPECT_EQ(*s.points->grid, kGrid);
  expect_field(s, PointSet::from_grid(kGrid).positions);
  EXPECT_EQ(s.points->positions[1], (Vec3{-0.5, 0.5, 2.0}));  // x fastest
  EXPECT_EQ(s.source, dir.str("a.vti"));
  EXPECT_TRUE(s.gradients.empty());
}

TEST(VtkReader, ImageDataWithNonZeroExtentStartsGridAtTheExtent) {
  TempDir dir;
  auto image = analytic_image(kGrid);
  image->SetExtent(2, 5, 0, 2, 0, 1);  // same dims, first point at origin + 2·spacing in x
  write_vti_with_vtk(dir / "e.vti", image);
  Samples s = open_series(dir.str("e.vti"))->read_step(0);
  ASSERT_TRUE(s.points->grid);
  EXPECT_EQ(s.points->grid->origin, (Vec3{0, 0.5, 2}));
  EXPECT_EQ(s.points->grid->dims, kGrid.dims);
}

TEST(VtkReader, UnstructuredGridGivesItsPointsAndValues) {
  TempDir dir;
  const auto positions = scattered_points(12);
  write_vtu_with_vtk(dir / "m.vtu", analytic_mesh(positions));
  Samples s = open_series(dir.str("m.vtu"), {"T"})->read_step(0);
  EXPECT_FALSE(s.points->grid);
  expect_field(s, positions);
}

TEST(VtkReader, DefaultFieldIsTheFirstPointDataArray) {
  TempDir dir;
  const auto positions = scattered_points(8);
  write_vtu_with_vtk(dir / "m.vtu", analytic_mesh(positions));
  auto series = open_series(dir.str("m.vtu"));
  expect_field(series->read_step(0), positions);
  // The array read names the field (the file stores it; decoders name their arrays after it).
  EXPECT_EQ(series->field_name(), "T");
}

TEST(VtkReader, VectorFieldWithMagnitudeGivesItsLength) {
  TempDir dir;
  const auto positions = scattered_points(8);
  write_vtu_with_vtk(dir / "m.vtu", analytic_mesh(positions));
  Samples s = open_series(dir.str("m.vtu"), {"velocity:magnitude"})->read_step(0);
  for (std::size_t i = 0; i < positions.size(); ++i)
    EXPECT_FLOAT_EQ(s.values[i], 5 * std::abs(positions[i].x));
}

TEST(VtkReader, VectorFieldWithoutMagnitudeSaysToAddIt) {
  TempDir dir;
  write_vtu_with_vtk(dir / "m.vtu", analytic_mesh(scattered_points(8)));
  auto series = open_series(dir.str("m.vtu"), {"velocity"});
  const std::string message = error_of([&] { series->read_step(0); });
  EXPECT_NE(message.find("m.vtu"), std::string::npos) << message;
  EXPECT_NE(message.find("velocity:magnitude"), std::string::npos) << message;
}

TEST(VtkReader, MissingFieldListsTheAvailableOnes) {
  TempDir dir;
  write_vtu_with_vtk(dir / "m.vtu", analytic_mesh(scattered_points(8)));
  const std::string message =
      error_of([&] { open_series(dir.str("m.vtu"), {"density"})->read_step(0); });
  EXPECT_NE(message.find("'density' not found"), std::string::npos) << message;
  EXPECT_NE(message.find("T, velocity (3 components)"), std::string::npos) << message;
  EXPECT_NE(message.find("cell data pressure"), std::string::npos) << message;
}

TEST(VtkReader, CellDataFieldIsSampledAtCellCentres) {
  TempDir dir;
  const auto positions = scattered_points(12);
  write_vtu_with_vtk(dir / "m.vtu", analytic_mesh(positions));
  Samples s = open_series(dir.str("m.vtu"), {"pressure"})->read_step(0);
  ASSERT_EQ(s.size(), 3u);
  for (std::size_t c = 0; c < 3; ++c) {
    Vec3 centre;  // a tetrahedron's parametric centre maps to the mean of its 4 corners
    for (std::size_t k = 0; k < 4; ++k) centre = centre + 0.25 * positions[4 * c + k];
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.points->positions[c][a], centre[a], 1e-6);
    EXPECT_EQ(s.values[c], float(c) + 0.5f);
  }
}

TEST(VtkReader, ImageCellDataBecomesTheGridOfCellCentres) {
  TempDir dir;
  auto image = analytic_image(kGrid);
  vtkNew<vtkFloatArray> density;
  density->SetName("density");
  for (int c = 0; c < 3 * 2 * 1; ++c) density->InsertNextValue(float(c));
  image->GetCellData()->AddArray(density);
  write_vti_with_vtk(dir / "c.vti", image);
  Samples s = open_series(dir.str("c.vti"), {"density"})->read_step(0);
  ASSERT_TRUE(s.points->grid);
  EXPECT_EQ(*s.points->grid, (Grid{{3, 2, 1}, Vec3{-0.75, 0.625, 2.5}, kGrid.spacing}));
  EXPECT_EQ(s.values, (std::vector<float>{0, 1, 2, 3, 4, 5}));
}

TEST(VtkReader, PolyDataWithDoublePointsAndArraysGivesItsPointsAndValues) {
  TempDir dir;
  const auto positions = scattered_points(9, 0.5f);
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(vtk_points(positions, true));
  vtkNew<vtkDoubleArray> values;
  values->DeepCopy(field_array(positions, "T"));
  values->SetName("T");
  poly->GetPointData()->AddArray(values);
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(poly);
  writer->SetFileName((dir / "p.vtp").c_str());
  ASSERT_EQ(writer->Write(), 1);
  expect_field(open_series(dir.str("p.vtp"))->read_step(0), positions);
}

TEST(VtkReader, LegacyStructuredPointsAndUnstructuredGridBothRead) {
  TempDir dir;
  for (bool binary : {false, true}) {
    vtkNew<vtkDataSetWriter> image_writer;
    image_writer->SetInputData(analytic_image(kGrid));
    image_writer->SetFileName((dir / "i.vtk").c_str());
    binary ? image_writer->SetFileTypeToBinary() : image_writer->SetFileTypeToASCII();
    ASSERT_EQ(image_writer->Write(), 1);
    Samples image = open_series(dir.str("i.vtk"))->read_step(0);
    ASSERT_TRUE(image.points->grid);
    EXPECT_EQ(*image.points->grid, kGrid);
    if (binary) expect_field(image, PointSet::from_grid(kGrid).positions);  // ASCII rounds

    const auto positions = scattered_points(8);
    vtkNew<vtkDataSetWriter> mesh_writer;
    mesh_writer->SetInputData(analytic_mesh(positions));
    mesh_writer->SetFileName((dir / "m.vtk").c_str());
    mesh_writer->SetFileTypeToBinary();
    ASSERT_EQ(mesh_writer->Write(), 1);
    expect_field(open_series(dir.str("m.vtk"), {"T"})->read_step(0), positions);
  }
}

TEST(VtkReader, StepsWithTheSameGeometryShareOnePointSet) {
  TempDir dir;
  const auto positions = scattered_points(8);
  write_vti_with_vtk(dir / "g_0.vti", analytic_image(kGrid, 0));
  write_vti_with_vtk(dir / "g_1.vti", analytic_image(kGrid, 1));
  write_vtu_with_vtk(dir / "u_0.vtu", analytic_mesh(positions));
  write_vtu_with_vtk(dir / "u_1.vtu", analytic_mesh(positions));
  for (const char* pattern : {"g_*.vti", "u_*.vtu"}) {
    auto series = open_series(dir.str(pattern));
    ASSERT_EQ(series->step_count(), 2u);
    Samples a = series->read_step(0), b = series->read_step(1);
    EXPECT_EQ(a.points.get(), b.points.get()) << pattern;
  }
  expect_field(open_series(dir.str("g_*.vti"))->read_step(1), PointSet::from_grid(kGrid).positions,
               1);
}

TEST(VtkReader, TimeValueFieldArrayGivesTheStepTime) {
  TempDir dir;
  auto image = analytic_image(kGrid);
  vtkNew<vtkDoubleArray> time;
  time->SetName("TimeValue");
  time->InsertNextValue(2.75);
  image->GetFieldData()->AddArray(time);
  write_vti_with_vtk(dir / "t.vti", image);
  EXPECT_EQ(open_series(dir.str("t.vti"))->read_step(0).time, 2.75);
}

TEST(VtkReader, CorruptFileIsAnErrorNamingTheFile) {
  TempDir dir;
  write_text(dir / "bad.vti", "<?xml version=\"1.0\"?><VTKFile type=\"ImageData\"><Image");
  write_text(dir / "bad.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n");
  for (const char* name : {"bad.vti", "bad.vtk"}) {
    testing::internal::CaptureStdout();
    testing::internal::CaptureStderr();
    const std::string message = error_of([&] { open_series(dir.str(name))->read_step(0); });
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << "VTK must stay quiet";
    EXPECT_EQ(testing::internal::GetCapturedStdout(), "") << "VTK must stay quiet";
    EXPECT_EQ(message.rfind(dir.str(name) + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(VtkReader, FileRemovedAfterOpeningIsAnErrorNamingIt) {
  TempDir dir;
  write_vti_with_vtk(dir / "a_0.vti", analytic_image(kGrid));
  write_vti_with_vtk(dir / "a_1.vti", analytic_image(kGrid));
  auto series = open_series(dir.str("a_*.vti"));
  fs::remove(dir / "a_1.vti");
  EXPECT_EQ(error_of([&] { series->read_step(1); }), dir.str("a_1.vti") + ": no such file");
}

}  // namespace
}  // namespace funcvol::test

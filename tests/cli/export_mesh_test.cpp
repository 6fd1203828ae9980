// `export --mesh` (issue 16): a user's own mesh in, the same mesh out. Inputs are written by
// VTK's own writers (an unstructured tetra mesh with two point arrays in float64 and a cell
// array; a polydata point cloud; a legacy .vtk file), encoded, exported with --mesh and
// --error-of, and read back with VTK's readers: the point and cell counts and the cells are the
// input's, the decoded array is named after the field and within e_th of the input on every
// point, NAME_error is decoded − input, and the values equal `funcvol eval` at the same points.
#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataSetReader.h>
#include <vtkDataSetWriter.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "cli/cli_support.h"

namespace fs = std::filesystem;

namespace {

using funcvol::testing::Result;

constexpr double kErrorBound = 0.05;

// A smooth field that moves with the step: a bump over a slope, in kelvin.
double temperature(double x, double y, double z, int step) {
  const double cx = 0.3 + 0.1 * step;
  const double r2 = (x - cx) * (x - cx) + (y - 0.5) * (y - 0.5) + (z - 0.5) * (z - 0.5);
  return 300.0 + 13.0 * std::exp(-r2 / (2 * 0.18 * 0.18)) + 2.0 * y;
}

// A jittered lattice cut into tetrahedra (5 per cube), float64 points; point arrays
// "temperature" (float64, the field) and "pressure"; a cell array "material".
vtkSmartPointer<vtkUnstructuredGrid> tetra_mesh(int n, int step) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.2 / n, 0.2 / n);
  auto mesh = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  auto id = [n](int i, int j, int k) { return vtkIdType(i + (n + 1) * (j + (n + 1) * k)); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        auto coordinate = [&](int c) {
          return c == 0 || c == n ? double(c) / n : double(c) / n + jitter(rng);
        };
        points->InsertNextPoint(coordinate(i), coordinate(j), coordinate(k));
      }
  mesh->SetPoints(points);
  vtkNew<vtkDoubleArray> t;
  t->SetName("temperature");
  vtkNew<vtkFloatArray> p;
  p->SetName("pressure");
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) {
    double x[3];
    points->GetPoint(i, x);
    t->InsertNextValue(temperature(x[0], x[1], x[2], step));
    p->InsertNextValue(float(1e5 + x[2]));
  }
  mesh->GetPointData()->AddArray(t);
  mesh->GetPointData()->AddArray(p);
  vtkNew<vtkIntArray> material;
  material->SetName("material");
  static const int tets[5][4] = {
      {0, 1, 3, 4}, {1, 2, 3, 6}, {1, 4, 5, 6}, {3, 4, 6, 7}, {1, 3, 4, 6}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const vtkIdType c[8] = {
            id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
            id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        for (const auto& tet : tets) {
          const vtkIdType ids[4] = {c[tet[0]], c[tet[1]], c[tet[2]], c[tet[3]]};
          mesh->InsertNextCell(VTK_TETRA, 4, ids);
          material->InsertNextValue(i % 2);
        }
      }
  mesh->GetCellData()->AddArray(material);
  return mesh;
}

template <class Reader>
vtkSmartPointer<vtkDataSet> read_back(const fs::path& file) {
  vtkNew<Reader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  return vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
}

class ExportMesh : public funcvol::testing::TempDirTest {
 protected:
  Result run(const std::string& args) { return run_command(std::string(FUNCVOL_CLI) + " " + args); }

  // Every point: the decoded value within e_th of the input (relative to the step's range, as
  // the file was encoded), and the error array equal to decoded − input.
  void expect_bound_on_every_point(vtkDataSet* out, vtkDataSet* in, const char* field) {
    vtkDataArray* decoded = out->GetPointData()->GetArray(field);
    vtkDataArray* error = out->GetPointData()->GetArray((std::string(field) + "_error").c_str());
    vtkDataArray* input = in->GetPointData()->GetArray(field);
    ASSERT_TRUE(decoded && error && input);
    double range[2];
    input->GetRange(range);
    const double bound = kErrorBound * (range[1] - range[0]);
    double worst = 0;
    for (vtkIdType i = 0; i < in->GetNumberOfPoints(); ++i) {
      const double e = decoded->GetTuple1(i) - input->GetTuple1(i);
      worst = std::max(worst, std::abs(e));
      EXPECT_NEAR(error->GetTuple1(i), e, 1e-4 * (range[1] - range[0])) << "point " << i;
    }
    EXPECT_LE(worst, bound * (1 + 1e-5));
    EXPECT_GT(worst, 0.0);  // a real encoding, not a copy
  }
};

TEST_F(ExportMesh, AVtuSeriesComesBackOnItsOwnTetraMesh) {
  fs::create_directories(dir_ / "run");
  std::string pvd =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (int step = 0; step < 3; ++step) {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetInputData(tetra_mesh(6, step));
    const std::string name = "run/m_" + std::to_string(step) + ".vtu";
    writer->SetFileName(p(name).c_str());
    ASSERT_EQ(writer->Write(), 1);
    pvd += "<DataSet timestep=\"" + std::to_string(0.5 * step) + "\" file=\"" + name + "\"/>\n";
  }
  std::ofstream(p("run.pvd")) << pvd << "</Collection>\n</VTKFile>\n";
  ASSERT_EQ(run("encode " + p("run.pvd") + " --field temperature -e 0.05 -o " + p("m.fvol")).code,
            0);
  const Result r = run("export " + p("m.fvol") + " --mesh " + p("run.pvd") + " --error-of " +
                       p("run.pvd") + " -o " + p("out.pvd"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("out.pvd: 3 steps on the mesh of"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("temperature_error"), std::string::npos) << r.out;
  for (int step = 0; step < 3; ++step) {
    const auto in =
        read_back<vtkXMLUnstructuredGridReader>(p("run/m_" + std::to_string(step) + ".vtu"));
    const auto out =
        read_back<vtkXMLUnstructuredGridReader>(p("out/out_000" + std::to_string(step) + ".vtu"));
    ASSERT_TRUE(in && out);
    ASSERT_EQ(out->GetNumberOfPoints(), in->GetNumberOfPoints());
    ASSERT_EQ(out->GetNumberOfCells(), in->GetNumberOfCells());
    for (vtkIdType c = 0; c < in->GetNumberOfCells(); c += 37) {
      EXPECT_EQ(out->GetCellType(c), VTK_TETRA);
      vtkNew<vtkIdList> a, b;
      in->GetCellPoints(c, a);
      out->GetCellPoints(c, b);
      for (vtkIdType k = 0; k < 4; ++k) EXPECT_EQ(a->GetId(k), b->GetId(k));
    }
    for (vtkIdType i = 0; i < in->GetNumberOfPoints(); i += 17) {
      double x[3], y[3];
      in->GetPoint(i, x);
      out->GetPoint(i, y);
      for (int a = 0; a < 3; ++a) EXPECT_EQ(x[a], y[a]);  // the user's float64 points kept
    }
    expect_bound_on_every_point(out, in, "temperature");
    EXPECT_EQ(out->GetPointData()->GetArray("pressure"), nullptr);  // only decoded arrays
  }
  // The .pvd holds the steps' times, and the values are `funcvol eval` at the points.
  const std::string written = funcvol::testing::slurp(p("out.pvd"));
  EXPECT_NE(written.find("timestep=\"0.5\""), std::string::npos) << written;
  const auto out1 = read_back<vtkXMLUnstructuredGridReader>(p("out/out_0001.vtu"));
  {
    std::ofstream pts(p("p.csv"));
    pts << "x,y,z\n";
    for (vtkIdType i = 0; i < out1->GetNumberOfPoints(); i += 50) {
      double x[3];
      out1->GetPoint(i, x);
      pts << float(x[0]) << "," << float(x[1]) << "," << float(x[2]) << "\n";
    }
  }
  ASSERT_EQ(
      run("eval " + p("m.fvol") + " --step 1 --points " + p("p.csv") + " -o " + p("v.f32")).code,
      0);
  std::ifstream values(p("v.f32"), std::ios::binary);
  for (vtkIdType i = 0; i < out1->GetNumberOfPoints(); i += 50) {
    float v = 0;
    values.read(reinterpret_cast<char*>(&v), sizeof v);
    EXPECT_NEAR(out1->GetPointData()->GetArray("temperature")->GetTuple1(i), v, 1e-3) << i;
  }
}

TEST_F(ExportMesh, APolyDataCloudAndALegacyFileKeepTheirTypes) {
  // A cloud of points with vertex cells (polydata) and the tetra mesh as a legacy .vtk.
  vtkNew<vtkPolyData> cloud;
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> vertices;
  vtkNew<vtkDoubleArray> t;
  t->SetName("temperature");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (vtkIdType i = 0; i < 3000; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    points->InsertNextPoint(x, y, z);
    vertices->InsertNextCell(1, &i);
    t->InsertNextValue(temperature(x, y, z, 0));
  }
  cloud->SetPoints(points);
  cloud->SetVerts(vertices);
  cloud->GetPointData()->AddArray(t);
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(cloud);
  writer->SetFileName(p("cloud.vtp").c_str());
  ASSERT_EQ(writer->Write(), 1);
  ASSERT_EQ(run("encode " + p("cloud.vtp") + " -o " + p("c.fvol")).code, 0);
  const Result r =
      run("export " + p("c.fvol") + " --error-of " + p("cloud.vtp") + " -o " + p("c.pvd"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto out = read_back<vtkXMLPolyDataReader>(p("c/c_0000.vtp"));
  ASSERT_TRUE(out);
  EXPECT_EQ(out->GetNumberOfPoints(), 3000);
  EXPECT_EQ(out->GetNumberOfCells(), 3000);
  expect_bound_on_every_point(out, cloud, "temperature");

  vtkNew<vtkDataSetWriter> legacy;
  auto mesh = tetra_mesh(4, 1);
  legacy->SetInputData(mesh);
  legacy->SetFileName(p("m.vtk").c_str());
  ASSERT_EQ(legacy->Write(), 1);
  ASSERT_EQ(run("encode " + p("m.vtk") + " --field temperature -o " + p("l.fvol")).code, 0);
  ASSERT_EQ(run("export " + p("l.fvol") + " --mesh " + p("m.vtk") + " --error-of " + p("m.vtk") +
                " -o " + p("l.pvd"))
                .code,
            0);
  const auto back = read_back<vtkXMLUnstructuredGridReader>(p("l/l_0000.vtu"));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->GetNumberOfCells(), mesh->GetNumberOfCells());
  expect_bound_on_every_point(back, mesh, "temperature");
}

TEST_F(ExportMesh, MismatchedMeshesAndOutputsAreRefusedWithNothingWritten) {
  ASSERT_EQ(run("gen tornado --size 8 --steps 3 --format vti -o " + p("g")).code, 0);
  ASSERT_EQ(run("encode " + p("g/tornado.pvd") + " -o " + p("t.fvol")).code, 0);
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(tetra_mesh(3, 0));
  writer->SetFileName(p("small.vtu").c_str());
  ASSERT_EQ(writer->Write(), 1);
  // A mesh whose points are not the file's: --error-of needs the same count.
  Result r = run("export " + p("t.fvol") + " --mesh " + p("small.vtu") + " --error-of " +
                 p("g/tornado.pvd") + " -o " + p("x.pvd"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("values for the mesh's 64 points"), std::string::npos) << r.err;
  // Two steps of a three-step series.
  r = run("export " + p("t.fvol") + " --mesh " + p("g/tornado.pvd") + " --steps 0:3 -o " +
          p("x.pvd"));
  EXPECT_NE(r.err.find("step 3 is past the last step, 2"), std::string::npos) << r.err;
  // Several steps into one .vti: refused with the name to use.
  r = run("export " + p("t.fvol") + " -o " + p("x.vti"));
  EXPECT_NE(r.err.find("name the output x.pvd"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(p("x.pvd")));
  EXPECT_FALSE(fs::exists(p("x")));
  EXPECT_FALSE(fs::exists(p("x.vti")));
  // A mesh alone (no error) on a selection of steps: values at the mesh's points.
  r = run("export " + p("t.fvol") + " --mesh " + p("small.vtu") + " --steps 0,2 -o " + p("s.pvd"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = read_back<vtkXMLUnstructuredGridReader>(p("s/s_0001.vtu"));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->GetNumberOfPoints(), 64);
  EXPECT_NE(s->GetPointData()->GetArray("magnitude"), nullptr);
  EXPECT_FALSE(fs::exists(p("s/s_0002.vtu")));
}

}  // namespace

// Georeferenced coordinates (issue 16): the same field on the same points, once at the origin and
// once shifted by 10⁶ in x and y (UTM-like metres), written as float64 points by VTK's own
// writer. Positions stay float64 from the reader to the unit mapping, so the shifted copy meets
// e_th on every point (verify) with about the same functions — in float32, 10⁶ is quantised to
// 0.0625 and the encoder ran into its function cap.
#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli/cli_support.h"

namespace {

using funcvol::testing::Result;

class Georeferenced : public funcvol::testing::TempDirTest {
 protected:
  Result run(const std::string& args) { return run_command(std::string(FUNCVOL_CLI) + " " + args); }

  // A field on a 20³ lattice of 50 m spacing (a kilometre cube), shifted by `offset` in x, y.
  void write_cloud(const std::string& name, double offset) {
    vtkNew<vtkPolyData> cloud;
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkNew<vtkCellArray> vertices;
    vtkNew<vtkDoubleArray> h;
    h->SetName("height");
    const int n = 20;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const double x = 50.0 * i, y = 50.0 * j, z = 50.0 * k;
          const vtkIdType id = points->InsertNextPoint(x + offset, y + offset, z);
          vertices->InsertNextCell(1, &id);
          auto bump = [&](double cx, double cy, double cz, double s) {
            return std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz)) /
                            (2 * s * s));
          };
          // Waves of 400 m and 330 m over a bump: some hundred functions at e_th 0.05.
          h->InsertNextValue(std::sin(2 * M_PI * x / 400) * std::sin(2 * M_PI * y / 330) *
                                 std::exp(-z / 600) +
                             2 * bump(700, 650, 300, 120));
        }
    cloud->SetPoints(points);
    cloud->SetVerts(vertices);
    cloud->GetPointData()->AddArray(h);
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetInputData(cloud);
    writer->SetFileName(p(name).c_str());
    ASSERT_EQ(writer->Write(), 1);
  }

  double functions(const std::string& fvol) {
    const auto j = nlohmann::json::parse(run("info --json " + p(fvol)).out);
    return j["functions"].get<double>();
  }
};

TEST_F(Georeferenced, AnOffsetOfAMillionNeedsTheSameFunctions) {
  write_cloud("origin.vtp", 0);
  write_cloud("utm.vtp", 1e6);
  ASSERT_EQ(run("encode " + p("origin.vtp") + " -o " + p("o.fvol")).code, 0);
  const Result r = run("encode " + p("utm.vtp") + " -o " + p("u.fvol"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(run("verify " + p("u.fvol") + " " + p("utm.vtp")).code, 0);
  const double at_origin = functions("o.fvol"), shifted = functions("u.fvol");
  EXPECT_GT(at_origin, 30);
  // The greedy fit is not bit-identical under a shift (the unit coordinates differ in their last
  // bits); the target is ±5 %.
  EXPECT_NEAR(shifted / at_origin, 1.0, 0.05) << at_origin << " vs " << shifted << " functions";
}

}  // namespace

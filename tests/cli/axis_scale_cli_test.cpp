// --axis-scale end to end (issue 16): a layered cloud written by VTK's own writer, longitude and
// latitude in degrees and depth in metres. Without weights the encoder warns and names the
// weights that even the spacing; with them the file (version 6, or 5 in version 4's layout) says so
// in info, and every decoder applies them (verify checks every input point against the file's
// bound).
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

class AxisScaleCli : public funcvol::testing::TempDirTest {
 protected:
  Result run(const std::string& args) { return run_command(std::string(FUNCVOL_CLI) + " " + args); }

  // 24 × 16 points 1° apart, 8 levels 100 m apart; waves of ~9° and a decay of ~300 m.
  void write_atlas(const std::string& name) {
    vtkNew<vtkPolyData> cloud;
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkNew<vtkCellArray> vertices;
    vtkNew<vtkDoubleArray> t;
    t->SetName("temperature");
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 24; ++i) {
          const double lon = 10.0 + i, lat = -8.0 + j, depth = 100.0 * k;
          const vtkIdType id = points->InsertNextPoint(lon, lat, depth);
          vertices->InsertNextCell(1, &id);
          t->InsertNextValue(10 +
                             4 * std::sin(2 * M_PI * lon / 9) * std::cos(2 * M_PI * lat / 8) *
                                 std::exp(-depth / 300) -
                             depth / 200);
        }
    cloud->SetPoints(points);
    cloud->SetVerts(vertices);
    cloud->GetPointData()->AddArray(t);
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetInputData(cloud);
    writer->SetFileName(p(name).c_str());
    ASSERT_EQ(writer->Write(), 1);
  }
};

TEST_F(AxisScaleCli, WarnsWithoutWeightsAndWeightsAreStoredAndApplied) {
  write_atlas("atlas.vtp");
  const Result weighted =
      run("encode " + p("atlas.vtp") + " --axis-scale 1,1,0.01 -o " + p("w.fvol"));
  ASSERT_EQ(weighted.code, 0) << weighted.err;
  EXPECT_EQ(weighted.err.find("warning"), std::string::npos) << weighted.err;
  const auto info = nlohmann::json::parse(run("info --json " + p("w.fvol")).out);
  // Unweighted, the fit needs more than twice the functions for the same bound: capped at twice,
  // it misses the bound (exit 1, the file written). The warning comes before the fit.
  const std::uint64_t twice = 2 * info["functions"].get<std::uint64_t>();
  const Result plain = run("encode " + p("atlas.vtp") + " -o " + p("plain.fvol") +
                           " --max-functions " + std::to_string(twice));
  EXPECT_NE(plain.err.find("warning: " + p("atlas.vtp") + ": the samples' spacing differs 100×"),
            std::string::npos)
      << plain.err;
  EXPECT_NE(plain.err.find("--axis-scale 1,1,0.01"), std::string::npos) << plain.err;
  EXPECT_EQ(plain.code, 1) << plain.err;
  EXPECT_NE(plain.err.find("did not meet"), std::string::npos) << plain.err;

  EXPECT_EQ(info["format_version"], 9);  // the default layout, weighted or not
  EXPECT_EQ(info["axis_scale"], nlohmann::json::parse("[1.0, 1.0, 0.01]"));
  EXPECT_NE(run("info " + p("w.fvol")).out.find("axes weighted by 1, 1, 0.01"), std::string::npos);
  const Result verify = run("verify " + p("w.fvol") + " " + p("atlas.vtp"));
  EXPECT_EQ(verify.code, 0) << verify.out << verify.err;
  // Version 4's layout with weights is version 5, for builds 0.5 and later.
  ASSERT_EQ(run("encode " + p("atlas.vtp") + " --axis-scale 1,1,0.01 --format-version 4 -o " +
                p("w5.fvol"))
                .code,
            0);
  EXPECT_EQ(nlohmann::json::parse(run("info --json " + p("w5.fvol")).out)["format_version"], 5);
  EXPECT_EQ(run("verify " + p("w5.fvol") + " " + p("atlas.vtp")).code, 0);
  // A render of the weighted file frames the weighted box.
  const Result render =
      run("render " + p("w.fvol") + " --step 0 --size 32 --samples 32 -o " + p("w.png"));
  EXPECT_EQ(render.code, 0) << render.err;
}

TEST_F(AxisScaleCli, BadWeightsAreOneLineNamingTheFlag) {
  write_atlas("atlas.vtp");
  for (const std::string bad : {"1,0,1", "1,1", "1,1,nan", "1,1,0.01 --format-version 3"}) {
    const Result r =
        run("encode " + p("atlas.vtp") + " --axis-scale " + bad + " -o " + p("x.fvol"));
    EXPECT_NE(r.code, 0) << bad;
    EXPECT_NE(r.err.find("--axis-scale"), std::string::npos) << bad << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(p("x.fvol"))) << bad;
  }
}

}  // namespace

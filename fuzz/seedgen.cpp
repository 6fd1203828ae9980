// fuzz_seedgen: writes the seed inputs in fuzz/corpus/ that the CLI cannot write directly.
//   fuzz_seedgen frame_message OUT_DIR FILE.fvol…   one message per frame of each file: its first
//                                                   three and its first update frame
//   fuzz_seedgen vtk OUT_DIR                        small VTK XML files of every kind and encoding
// The container, raw_series and csv seeds come from `funcvol gen` and `funcvol encode` (see
// scripts/fuzz --help). Built with the fuzz targets (-DFUNCVOL_FUZZ=ON), not run by scripts/fuzz.
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRectilinearGrid.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLRectilinearGridWriter.h>
#include <vtkXMLStructuredGridWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkXMLWriter.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "funcvol/codec/frame_message.h"
#include "funcvol/io/container.h"

namespace fs = std::filesystem;

namespace {

int frame_messages(const fs::path& out, int argc, char** argv) {
  for (int a = 0; a < argc; ++a) {
    funcvol::ContainerReader reader(argv[a]);
    // The first three frames, and the first update frame (mode 4) after them.
    std::vector<std::size_t> picks;
    for (std::size_t i = 0; i < reader.frame_count(); ++i)
      if (i < 3 || (picks.size() == 3 && reader.read_frame(i).mode == funcvol::Mode::Update))
        picks.push_back(i);
    for (std::size_t i : picks) {
      funcvol::StepReport report;
      report.step = i;
      report.fit.functions = static_cast<std::uint32_t>(reader.function_count(i));
      report.fit.seconds = 0.25;
      report.sum_sq_data = 1.5;
      report.value_min = -1;
      report.value_max = 2;
      report.e_th = 0.05;
      report.e_max_abs = 0.125;
      const auto bytes = funcvol::encode_step_message(reader.read_frame(i), report);
      const fs::path file = out / (fs::path(argv[a]).stem().string() + "_" + std::to_string(i));
      std::ofstream(file, std::ios::binary)
          .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    }
  }
  return 0;
}

// A 3×3×2 lattice with a scalar "value" and a 3-vector "velocity" at every point.
template <class Data>
void add_arrays(Data* data, int n) {
  vtkNew<vtkFloatArray> value;
  value->SetName("value");
  vtkNew<vtkDoubleArray> velocity;
  velocity->SetName("velocity");
  velocity->SetNumberOfComponents(3);
  for (int i = 0; i < n; ++i) {
    value->InsertNextValue(0.5f * float(i));
    velocity->InsertNextTuple3(i, -i, 0.25 * i);
  }
  data->GetPointData()->AddArray(value);
  data->GetPointData()->AddArray(velocity);
}

vtkNew<vtkPoints> lattice_points() {
  vtkNew<vtkPoints> points;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) points->InsertNextPoint(0.5 * i, 0.5 * j, k);
  return points;
}

void write(vtkXMLWriter* writer, vtkDataObject* data, const fs::path& file, int mode, bool compress,
           bool encode = true, bool uint64 = false) {
  writer->SetInputData(data);
  writer->SetFileName(file.c_str());
  writer->SetDataMode(mode);
  if (!compress) writer->SetCompressorTypeToNone();
  writer->SetEncodeAppendedData(encode);
  if (uint64) writer->SetHeaderTypeToUInt64();
  if (!writer->Write()) std::fprintf(stderr, "fuzz_seedgen: cannot write %s\n", file.c_str());
}

int vtk_files(const fs::path& out) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(3, 3, 2);
  image->SetSpacing(0.5, 0.5, 1);
  add_arrays(image.Get(), 18);
  {
    vtkNew<vtkXMLImageDataWriter> w;
    write(w, image, out / "image_ascii.vti", vtkXMLWriter::Ascii, false);
  }
  {
    vtkNew<vtkXMLImageDataWriter> w;
    write(w, image, out / "image_appended_raw_uint64.vti", vtkXMLWriter::Appended, false, false,
          true);
  }

  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(lattice_points());
  const vtkIdType hex[8] = {0, 1, 4, 3, 9, 10, 13, 12};
  grid->InsertNextCell(12 /* VTK_HEXAHEDRON */, 8, hex);
  for (vtkIdType v : {vtkIdType(2), vtkIdType(17)}) grid->InsertNextCell(1 /* VTK_VERTEX */, 1, &v);
  add_arrays(grid.Get(), 18);
  {
    vtkNew<vtkXMLUnstructuredGridWriter> w;
    write(w, grid, out / "ugrid_ascii.vtu", vtkXMLWriter::Ascii, false);
  }
  {
    vtkNew<vtkXMLUnstructuredGridWriter> w;
    write(w, grid, out / "ugrid_binary.vtu", vtkXMLWriter::Binary, false);
  }
  {
    vtkNew<vtkXMLUnstructuredGridWriter> w;
    write(w, grid, out / "ugrid_appended_raw.vtu", vtkXMLWriter::Appended, false, false);
  }
  {
    vtkNew<vtkXMLUnstructuredGridWriter> w;
    write(w, grid, out / "ugrid_binary_zlib.vtu", vtkXMLWriter::Binary, true);
  }

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(lattice_points());
  vtkNew<vtkCellArray> verts;
  for (vtkIdType i = 0; i < 18; ++i) verts->InsertNextCell(1, &i);
  poly->SetVerts(verts);
  add_arrays(poly.Get(), 18);
  {
    vtkNew<vtkXMLPolyDataWriter> w;
    write(w, poly, out / "poly_binary.vtp", vtkXMLWriter::Binary, false);
  }

  vtkNew<vtkStructuredGrid> sgrid;
  sgrid->SetDimensions(3, 3, 2);
  sgrid->SetPoints(lattice_points());
  add_arrays(sgrid.Get(), 18);
  {
    vtkNew<vtkXMLStructuredGridWriter> w;
    write(w, sgrid, out / "sgrid_ascii.vts", vtkXMLWriter::Ascii, false);
  }

  vtkNew<vtkRectilinearGrid> rgrid;
  rgrid->SetDimensions(3, 3, 2);
  vtkNew<vtkDoubleArray> xs, ys, zs;
  for (double v : {0.0, 0.5, 1.0}) xs->InsertNextValue(v), ys->InsertNextValue(v);
  for (double v : {0.0, 1.0}) zs->InsertNextValue(v);
  rgrid->SetXCoordinates(xs);
  rgrid->SetYCoordinates(ys);
  rgrid->SetZCoordinates(zs);
  add_arrays(rgrid.Get(), 18);
  {
    vtkNew<vtkXMLRectilinearGridWriter> w;
    write(w, rgrid, out / "rgrid_ascii.vtr", vtkXMLWriter::Ascii, false);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: fuzz_seedgen frame_message OUT_DIR FILE.fvol…\n"
                 "       fuzz_seedgen vtk OUT_DIR\n");
    return 2;
  }
  const std::string what = argv[1];
  const fs::path out = argv[2];
  fs::create_directories(out);
  if (what == "frame_message") return frame_messages(out, argc - 3, argv + 3);
  if (what == "vtk") return vtk_files(out);
  std::fprintf(stderr, "fuzz_seedgen: unknown kind '%s'\n", what.c_str());
  return 2;
}

#include "funcvol/io/vtk_writer.h"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLDataSetWriter.h>
#include <vtkXMLImageDataWriter.h>

#include <algorithm>
#include <fstream>
#include <optional>

#include "funcvol/core/error.h"
#include "funcvol/io/vtk_dataset.h"
#include "funcvol/io/vtk_errors.h"

namespace funcvol {
namespace fs = std::filesystem;

namespace {

// A "TimeValue" field array holding `time`, as ParaView writes into each file of a time series,
// so that a step file read alone still says which time it is.
void set_time_value(vtkDataObject* data, double time) {
  vtkNew<vtkDoubleArray> value;
  value->SetName("TimeValue");
  value->SetNumberOfTuples(1);
  value->SetValue(0, time);
  data->GetFieldData()->AddArray(value);
}

// Writes straight to `file`; callers make it atomic. time: a step of a series (TimeValue).
void write_vti_file(const fs::path& file, const fs::path& shown_as, const Grid& grid,
                    std::span<const float> values, const std::string& name,
                    std::optional<double> time = std::nullopt) {
  const std::string where = shown_as.string();
  if (grid.dims[0] < 1 || grid.dims[1] < 1 || grid.dims[2] < 1)
    throw Error(where + ": grid dimensions " +
                fmt::format("{}x{}x{}", grid.dims[0], grid.dims[1], grid.dims[2]) + " are empty");
  if (values.size() != grid.point_count())
    throw Error(where + ": " + std::to_string(values.size()) + " values for a grid of " +
                std::to_string(grid.point_count()) + " points");
  if (name.empty()) throw Error(where + ": the array needs a name");
  vtkNew<vtkImageData> image;
  image->SetDimensions(grid.dims[0], grid.dims[1], grid.dims[2]);
  image->SetOrigin(grid.origin.x, grid.origin.y, grid.origin.z);
  image->SetSpacing(grid.spacing.x, grid.spacing.y, grid.spacing.z);
  vtkNew<vtkFloatArray> array;
  array->SetName(name.c_str());
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  std::copy(values.begin(), values.end(), array->GetPointer(0));
  image->GetPointData()->SetScalars(array);
  if (time) set_time_value(image, *time);

  VtkErrorCapture capture;
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(file.c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary after the XML header; ParaView reads it
  const int ok = writer->Write();
  capture.throw_if_failed(where, "VTK cannot write it");
  if (!ok) throw Error(where + ": VTK cannot write it");
}

vtkSmartPointer<vtkFloatArray> float_array(std::span<const float> values, const std::string& name) {
  auto array = vtkSmartPointer<vtkFloatArray>::New();
  array->SetName(name.c_str());
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  std::copy(values.begin(), values.end(), array->GetPointer(0));
  return array;
}

// The step's geometry: the mesh file's points and cells without its arrays, or a point cloud.
vtkSmartPointer<vtkDataSet> mesh_geometry(const MeshValues& step) {
  if (step.mesh_file.empty()) {
    auto cloud = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();  // positions are float64 (georeferenced data too)
    points->SetNumberOfPoints(static_cast<vtkIdType>(step.positions.size()));
    vtkNew<vtkCellArray> vertices;
    for (std::size_t i = 0; i < step.positions.size(); ++i) {
      const Vec3& p = step.positions[i];
      points->SetPoint(static_cast<vtkIdType>(i), p.x, p.y, p.z);
      const vtkIdType id = static_cast<vtkIdType>(i);
      vertices->InsertNextCell(1, &id);
    }
    cloud->SetPoints(points);
    cloud->SetVerts(vertices);
    return cloud;
  }
  vtkSmartPointer<vtkDataSet> data = read_vtk_dataset(step.mesh_file);
  data->GetPointData()->Initialize();
  data->GetCellData()->Initialize();
  data->GetFieldData()->Initialize();
  return data;
}

const char* xml_extension(vtkDataSet* data) {
  switch (data->GetDataObjectType()) {
    case VTK_UNSTRUCTURED_GRID:
      return ".vtu";
    case VTK_POLY_DATA:
      return ".vtp";
    case VTK_STRUCTURED_GRID:
      return ".vts";
    case VTK_RECTILINEAR_GRID:
      return ".vtr";
    case VTK_IMAGE_DATA:
    case VTK_STRUCTURED_POINTS:
    case VTK_UNIFORM_GRID:
      return ".vti";
    default:
      return nullptr;
  }
}

std::string xml_attribute(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

void write_pvd_file(const fs::path& file, const fs::path& shown_as,
                    const std::vector<std::pair<double, std::string>>& entries) {
  std::ofstream out(file, std::ios::trunc);
  if (!out) throw Error(shown_as.string() + ": cannot create");
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
  for (const auto& [time, relative] : entries)
    out << fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", time,
                       xml_attribute(relative));
  out << "  </Collection>\n</VTKFile>\n";
  out.close();
  if (!out) throw Error(shown_as.string() + ": write failed (disk full?)");
}

}  // namespace

void write_vti(const fs::path& path, const Grid& grid, std::span<const float> values,
               const std::string& name, bool overwrite) {
  AtomicPath output(path, overwrite);
  write_vti_file(output.temp_path(), path, grid, values, name);
  output.commit();
}

void write_pvd(const fs::path& path,
               const std::vector<std::pair<double, std::string>>& time_and_relative_file,
               bool overwrite) {
  AtomicPath output(path, overwrite);
  write_pvd_file(output.temp_path(), path, time_and_relative_file);
  output.commit();
}

PvdExport::PvdExport(fs::path pvd, bool overwrite)
    : stem_(pvd.stem().string()),
      folder_(pvd.parent_path() / pvd.stem(), overwrite, OutputKind::Directory),
      pvd_(pvd, overwrite) {
  if (stem_.empty()) throw Error(pvd.string() + ": needs a file name");
  std::error_code ec;
  fs::create_directory(folder_.temp_path(), ec);
  if (ec) throw Error(folder_.temp_path().string() + ": cannot create directory: " + ec.message());
  mark_output_directory(folder_.temp_path());
}

void PvdExport::add_step(double time, const Grid& grid, std::span<const float> values,
                         const std::string& name) {
  if (finished_) throw Error(pvd_.target().string() + ": add_step after finish");
  const std::string file = fmt::format("{}_{:04d}.vti", stem_, entries_.size());
  write_vti_file(folder_.temp_path() / file, folder_.target() / file, grid, values, name, time);
  entries_.emplace_back(time, stem_ + "/" + file);
}

std::string PvdExport::add_mesh_step(double time, const MeshValues& step) {
  if (finished_) throw Error(pvd_.target().string() + ": add_mesh_step after finish");
  const std::string source = step.mesh_file.empty() ? "the points" : step.mesh_file;
  if (step.name.empty()) throw Error(pvd_.target().string() + ": the array needs a name");
  if (!step.error.empty() && step.error.size() != step.decoded.size())
    throw Error(pvd_.target().string() + ": " + std::to_string(step.error.size()) + " errors for " +
                std::to_string(step.decoded.size()) + " values");
  vtkSmartPointer<vtkDataSet> data = mesh_geometry(step);
  const vtkIdType count = step.cell_data ? data->GetNumberOfCells() : data->GetNumberOfPoints();
  if (std::size_t(count) != step.decoded.size())
    throw Error(source + ": " + std::to_string(count) + (step.cell_data ? " cells" : " points") +
                " for " + std::to_string(step.decoded.size()) + " decoded values");
  const char* extension = xml_extension(data);
  if (!extension) throw Error(source + ": a dataset type VTK's XML writers do not take");
  vtkDataSetAttributes* attributes = step.cell_data
                                         ? static_cast<vtkDataSetAttributes*>(data->GetCellData())
                                         : static_cast<vtkDataSetAttributes*>(data->GetPointData());
  attributes->SetScalars(float_array(step.decoded, step.name));
  if (!step.error.empty()) attributes->AddArray(float_array(step.error, step.name + "_error"));
  set_time_value(data, time);

  const std::string file = fmt::format("{}_{:04d}{}", stem_, entries_.size(), extension);
  const fs::path shown = folder_.target() / file;
  VtkErrorCapture capture;
  vtkNew<vtkXMLDataSetWriter> writer;
  writer->SetInputData(data);
  writer->SetFileName((folder_.temp_path() / file).c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  const int ok = writer->Write();
  capture.throw_if_failed(shown.string(), "VTK cannot write it");
  if (!ok) throw Error(shown.string() + ": VTK cannot write it");
  entries_.emplace_back(time, stem_ + "/" + file);
  return stem_ + "/" + file;
}

void PvdExport::finish() {
  if (finished_) return;
  if (entries_.empty()) throw Error(pvd_.target().string() + ": no steps to export");
  write_pvd_file(pvd_.temp_path(), pvd_.target(), entries_);
  folder_.commit();  // the steps first: a .pvd never names files that are not there yet
  pvd_.commit();
  finished_ = true;
}

}  // namespace funcvol

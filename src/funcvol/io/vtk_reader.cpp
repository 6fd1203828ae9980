// The VTK family: XML image data / unstructured grid / poly data / structured / rectilinear files
// and legacy .vtk files of any dataset type (.pvd collections of them: pvd_reader.cpp).
#include <vtkCellCenters.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkDataSetReader.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLRectilinearGridReader.h>
#include <vtkXMLStructuredGridReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include "funcvol/core/error.h"
#include "funcvol/io/series_sources.h"
#include "funcvol/io/vtk_dataset.h"
#include "funcvol/io/vtk_errors.h"
#include "funcvol/io/vtk_precheck.h"

namespace funcvol {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

template <class Reader>
vtkSmartPointer<vtkDataSet> run_reader(const fs::path& file) {
  auto reader = vtkSmartPointer<Reader>::New();
  reader->SetFileName(file.c_str());
  reader->Update();
  return vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
}

vtkSmartPointer<vtkDataSet> read_dataset(const fs::path& file) {
  if (!fs::exists(file)) throw Error(file.string() + ": no such file");
  if (!fs::is_regular_file(file)) throw Error(file.string() + ": not a regular file");
  const std::string ext = lower_extension(file);
  // VTK trusts the sizes an XML file declares (vtk_precheck.h): check them first.
  if (ext == ".vti" || ext == ".vtu" || ext == ".vtp" || ext == ".vts" || ext == ".vtr")
    precheck_vtk_xml_file(file);
  VtkErrorCapture capture;
  vtkSmartPointer<vtkDataSet> data;
  if (ext == ".vti")
    data = run_reader<vtkXMLImageDataReader>(file);
  else if (ext == ".vtu")
    data = run_reader<vtkXMLUnstructuredGridReader>(file);
  else if (ext == ".vtp")
    data = run_reader<vtkXMLPolyDataReader>(file);
  else if (ext == ".vts")
    data = run_reader<vtkXMLStructuredGridReader>(file);
  else if (ext == ".vtr")
    data = run_reader<vtkXMLRectilinearGridReader>(file);
  else if (ext == ".vtk")
    data = run_reader<vtkDataSetReader>(file);
  else
    throw Error(file.string() + ": not a VTK data file (.vti .vtu .vtp .vts .vtr .vtk)");
  capture.throw_if_failed(file.string(), "VTK cannot read it");
  if (!data) throw Error(file.string() + ": VTK read no dataset from it");
  if (data->GetNumberOfPoints() == 0) throw Error(file.string() + ": no points");
  return data;
}

// The arrays a user could name, for "field not found" messages.
std::string list_arrays(vtkDataSet* data) {
  std::string list;
  auto add = [&](vtkDataSetAttributes* attributes, const char* kind) {
    std::string part;
    for (int i = 0; i < attributes->GetNumberOfArrays(); ++i) {
      vtkDataArray* array = attributes->GetArray(i);
      if (!array || !array->GetName()) continue;
      if (!part.empty()) part += ", ";
      part += array->GetName();
      if (array->GetNumberOfComponents() > 1)
        part += " (" + std::to_string(array->GetNumberOfComponents()) + " components)";
    }
    if (part.empty()) return;
    if (!list.empty()) list += "; ";
    list += std::string(kind) + " " + part;
  };
  add(data->GetPointData(), "point data");
  add(data->GetCellData(), "cell data");
  return list.empty() ? "none" : list;
}

vtkDataArray* first_named_array(vtkDataSetAttributes* attributes) {
  for (int i = 0; i < attributes->GetNumberOfArrays(); ++i) {
    vtkDataArray* array = attributes->GetArray(i);
    if (array && array->GetName()) return array;
  }
  return nullptr;
}

struct ChosenArray {
  vtkDataArray* array = nullptr;
  bool cell_data = false;
};

ChosenArray choose_array(vtkDataSet* data, const FieldSpec& field, const fs::path& file) {
  ChosenArray chosen;
  if (field.name.empty()) {
    chosen.array = first_named_array(data->GetPointData());
    if (!chosen.array) {
      chosen.array = first_named_array(data->GetCellData());
      chosen.cell_data = true;
    }
    if (!chosen.array) throw Error(file.string() + ": no point-data or cell-data arrays");
  } else {
    chosen.array = data->GetPointData()->GetArray(field.name.c_str());
    if (!chosen.array) {
      chosen.array = data->GetCellData()->GetArray(field.name.c_str());
      chosen.cell_data = true;
    }
    if (!chosen.array)
      throw Error(file.string() + ": field '" + field.name +
                  "' not found; available: " + list_arrays(data));
  }
  const int components = chosen.array->GetNumberOfComponents();
  if (components > 1 && !field.magnitude) {
    const std::string name = chosen.array->GetName();
    throw Error(file.string() + ": field '" + name + "' has " + std::to_string(components) +
                " components; add ':magnitude' (field '" + name + ":magnitude') to use its length");
  }
  return chosen;
}

std::vector<float> array_values(vtkDataArray* array, bool magnitude, const fs::path& file) {
  const vtkIdType count = array->GetNumberOfTuples();
  const int components = array->GetNumberOfComponents();
  // An inverted extent gives a negative count (VTK does not refuse it).
  if (count < 0 || components < 1)
    throw Error(file.string() + ": array '" + excerpt(array->GetName() ? array->GetName() : "") +
                "' has " + std::to_string(count) + " tuples of " + std::to_string(components) +
                " components");
  if (auto* floats = vtkArrayDownCast<vtkFloatArray>(array);
      floats && components == 1 && !magnitude)
    return std::vector<float>(floats->GetPointer(0), floats->GetPointer(0) + count);  // fast path
  std::vector<float> values(static_cast<std::size_t>(count));
  std::vector<double> tuple(static_cast<std::size_t>(components));
  for (vtkIdType i = 0; i < count; ++i) {
    if (components == 1 && !magnitude) {
      values[static_cast<std::size_t>(i)] = static_cast<float>(array->GetComponent(i, 0));
      continue;
    }
    array->GetTuple(i, tuple.data());
    double sum = 0;
    for (double c : tuple) sum += c * c;
    values[static_cast<std::size_t>(i)] = static_cast<float>(std::sqrt(sum));
  }
  return values;
}

// Image data without rotation maps onto a Grid: point data on its points, cell data on the grid
// of cell centres (a flat axis stays flat).
std::optional<Grid> image_grid(vtkDataSet* data, bool cell_data) {
  auto* image = vtkImageData::SafeDownCast(data);
  if (!image || (image->GetDirectionMatrix() && !image->GetDirectionMatrix()->IsIdentity()))
    return std::nullopt;
  int extent[6];
  image->GetExtent(extent);
  const double* origin = image->GetOrigin();
  const double* spacing = image->GetSpacing();
  Grid grid;
  for (int a = 0; a < 3; ++a) {
    const int points = extent[2 * a + 1] - extent[2 * a] + 1;
    grid.spacing[a] = spacing[a];
    grid.origin[a] = origin[a] + extent[2 * a] * spacing[a];
    grid.dims[a] = points;
    if (cell_data && points > 1) {
      grid.dims[a] = points - 1;
      grid.origin[a] += 0.5 * spacing[a];
    }
  }
  return grid;
}

PointSet explicit_positions(vtkDataSet* data, bool cell_data) {
  PointSet points;
  if (cell_data) {
    vtkNew<vtkDoubleArray> centres;
    centres->SetNumberOfComponents(3);
    centres->SetNumberOfTuples(data->GetNumberOfCells());
    vtkCellCenters::ComputeCellCenters(data, centres);
    points.positions.resize(static_cast<std::size_t>(centres->GetNumberOfTuples()));
    for (vtkIdType i = 0; i < centres->GetNumberOfTuples(); ++i) {
      const double* c = centres->GetTuple3(i);
      points.positions[static_cast<std::size_t>(i)] = Vec3{c[0], c[1], c[2]};
    }
    return points;
  }
  points.positions.resize(static_cast<std::size_t>(data->GetNumberOfPoints()));
  if (auto* point_set = vtkPointSet::SafeDownCast(data); point_set && point_set->GetPoints()) {
    if (auto* xyz = vtkArrayDownCast<vtkFloatArray>(point_set->GetPoints()->GetData())) {
      const float* f = xyz->GetPointer(0);  // fast path: float32 points, as most writers store
      for (std::size_t i = 0; i < points.positions.size(); ++i)
        points.positions[i] = Vec3{f[3 * i], f[3 * i + 1], f[3 * i + 2]};
      return points;
    }
  }
  double p[3];
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i) {
    data->GetPoint(i, p);
    points.positions[static_cast<std::size_t>(i)] = Vec3{p[0], p[1], p[2]};  // float64 kept
  }
  return points;
}

struct Part {
  PointSet points;
  std::vector<float> values;
  std::optional<double> time_value;  // a "TimeValue" field-data array, as ParaView writes
  std::string array_name;            // the array read (the first named one when none was asked)
  bool cell_data = false;            // the array is cell data (positions: cell centres)
};

Part read_part(const fs::path& file, const FieldSpec& field, bool points_only) {
  vtkSmartPointer<vtkDataSet> data = read_dataset(file);
  if (points_only) {
    Part part;
    if (std::optional<Grid> grid = image_grid(data, false))
      part.points = PointSet::from_grid(*grid);
    else
      part.points = explicit_positions(data, false);
    part.values.assign(part.points.size(), 0.f);
    return part;
  }
  const ChosenArray chosen = choose_array(data, field, file);
  Part part;
  part.values = array_values(chosen.array, field.magnitude, file);
  part.array_name = chosen.array->GetName();
  part.cell_data = chosen.cell_data;
  if (std::optional<Grid> grid = image_grid(data, chosen.cell_data))
    part.points = PointSet::from_grid(*grid);
  else
    part.points = explicit_positions(data, chosen.cell_data);
  if (vtkDataArray* time = data->GetFieldData()->GetArray("TimeValue");
      time && time->GetNumberOfTuples() > 0)
    part.time_value = time->GetComponent(0, 0);
  return part;
}

class VtkSeries final : public Series {
 public:
  VtkSeries(std::vector<VtkStep> steps, FieldSpec field, bool points_only, std::string description)
      : steps_(std::move(steps)),
        field_(std::move(field)),
        points_only_(points_only),
        description_(std::move(description)) {}

  std::size_t step_count() const override { return steps_.size(); }
  std::vector<std::string> input_files() const override {
    std::vector<std::string> files;
    for (const VtkStep& s : steps_)
      for (const fs::path& f : s.files) files.push_back(f.string());
    return files;
  }
  std::string field_name() const override { return field_.to_string(); }
  std::string description() const override {
    return description_ + " (" + step_count_text(steps_.size()) + "), field " +
           (field_.name.empty() ? std::string("first point-data array") : field_.to_string());
  }

  Samples read_step(std::size_t i) override {
    if (i >= steps_.size())
      throw Error(description_ + ": step " + std::to_string(i) + " out of range (" +
                  std::to_string(steps_.size()) + " steps)");
    const VtkStep& step = steps_[i];
    Part all = read_part(step.files.front(), field_, points_only_);
    // The first step read names the field for the rest: every step reads the same array, and
    // the file stores its name (field_name()).
    if (field_.name.empty() && !points_only_) field_.name = all.array_name;
    for (std::size_t f = 1; f < step.files.size(); ++f) {  // parts of one step: concatenate
      Part more = read_part(step.files[f], field_, points_only_);
      all.points.grid.reset();
      all.points.positions.insert(all.points.positions.end(), more.points.positions.begin(),
                                  more.points.positions.end());
      all.values.insert(all.values.end(), more.values.begin(), more.values.end());
    }
    Samples samples;
    samples.points = share_points(last_points_, std::move(all.points));
    last_points_ = samples.points;
    samples.values = std::move(all.values);
    samples.time = step.has_time ? step.time : all.time_value.value_or(double(i));
    samples.source = step.files.front().string();
    if (step.files.size() == 1) {
      samples.mesh_file = samples.source;
      samples.cell_data = all.cell_data;
    }
    samples.validate();
    return samples;
  }

 private:
  std::vector<VtkStep> steps_;
  FieldSpec field_;
  bool points_only_ = false;
  std::string description_;
  std::shared_ptr<const PointSet> last_points_;
};

}  // namespace

vtkSmartPointer<vtkDataSet> read_vtk_dataset(const fs::path& file) { return read_dataset(file); }

bool is_vtk_data_file(const fs::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".vti" || ext == ".vtu" || ext == ".vtp" || ext == ".vts" || ext == ".vtr" ||
         ext == ".vtk";
}

std::unique_ptr<Series> open_vtk_series(std::vector<VtkStep> steps, const ReadOptions& options,
                                        std::string description) {
  if (steps.empty()) throw Error(description + ": no steps");
  return std::make_unique<VtkSeries>(std::move(steps), FieldSpec::parse(options.field),
                                     options.points_only, std::move(description));
}

}  // namespace funcvol

// .pvd: ParaView's XML collection of datasets over time (<DataSet timestep= part= file=>); and
// partitioned VTK files — .pvtu .pvtp .pvti .pvts .pvtr (<Piece Source=>) and .vtm multiblock
// files (<DataSet file=>) — whose pieces are one step.
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUtilities.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>

#include "funcvol/core/error.h"
#include "funcvol/io/series_sources.h"
#include "funcvol/io/vtk_errors.h"

namespace funcvol {
namespace fs = std::filesystem;

namespace {

vtkSmartPointer<vtkXMLDataElement> read_xml(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw Error(file.string() + ": no such file");
  vtkSmartPointer<vtkXMLDataElement> root;
  {
    VtkErrorCapture capture;
    root.TakeReference(vtkXMLUtilities::ReadElementFromFile(file.c_str()));
    capture.throw_if_failed(file.string(), "not valid XML");
  }
  if (!root) throw Error(file.string() + ": not valid XML");
  return root;
}

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// Every attribute `attribute` of elements named `element` below `e`, depth first, in order.
void collect(vtkXMLDataElement* e, const char* element, const char* attribute,
             std::vector<std::string>& out) {
  for (int i = 0; i < e->GetNumberOfNestedElements(); ++i) {
    vtkXMLDataElement* child = e->GetNestedElement(i);
    if (std::string(child->GetName() ? child->GetName() : "") == element)
      if (const char* value = child->GetAttribute(attribute); value && *value)
        out.emplace_back(value);
    collect(child, element, attribute, out);
  }
}

void add_pieces(const fs::path& file, int depth, std::vector<fs::path>& out) {
  if (depth > 4) throw Error(file.string() + ": partitioned files nested too deep");
  const vtkSmartPointer<vtkXMLDataElement> root = read_xml(file);
  const bool multiblock = lower_extension(file) == ".vtm";
  std::vector<std::string> sources;
  collect(root, multiblock ? "DataSet" : "Piece", multiblock ? "file" : "Source", sources);
  if (sources.empty())
    throw Error(file.string() + (multiblock ? ": a multiblock file naming no DataSet files"
                                            : ": a partitioned file naming no Piece sources"));
  for (const std::string& source : sources) {
    const fs::path piece = file.parent_path() / source;
    if (is_partitioned_vtk_file(piece))
      add_pieces(piece, depth + 1, out);
    else
      out.push_back(piece);
  }
}

}  // namespace

bool is_partitioned_vtk_file(const fs::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".pvtu" || ext == ".pvtp" || ext == ".pvti" || ext == ".pvts" || ext == ".pvtr" ||
         ext == ".vtm";
}

std::vector<fs::path> partitioned_pieces(const fs::path& file) {
  std::vector<fs::path> pieces;
  add_pieces(file, 0, pieces);
  return pieces;
}

std::vector<fs::path> step_files(const fs::path& file) {
  return is_partitioned_vtk_file(file) ? partitioned_pieces(file) : std::vector<fs::path>{file};
}

std::vector<VtkStep> read_pvd(const fs::path& pvd) {
  const vtkSmartPointer<vtkXMLDataElement> root = read_xml(pvd);
  const char* type = root->GetAttribute("type");
  if (std::string(root->GetName() ? root->GetName() : "") != "VTKFile" || !type ||
      std::string(type) != "Collection")
    throw Error(pvd.string() +
                ": not a ParaView collection (expected <VTKFile type=\"Collection\">)");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  if (!collection) throw Error(pvd.string() + ": no <Collection> element");

  std::vector<VtkStep> steps;
  std::map<double, std::size_t> step_of_time;
  int entries = 0;
  for (int e = 0; e < collection->GetNumberOfNestedElements(); ++e) {
    vtkXMLDataElement* dataset = collection->GetNestedElement(e);
    if (std::string(dataset->GetName() ? dataset->GetName() : "") != "DataSet") continue;
    const char* file = dataset->GetAttribute("file");
    if (!file || !*file)
      throw Error(pvd.string() + ": DataSet entry " + std::to_string(entries) + " has no file");
    double time = entries;  // no timestep attribute: entries count as 0, 1, 2, …
    if (const char* timestep = dataset->GetAttribute("timestep")) {
      char* end = nullptr;
      time = std::strtod(timestep, &end);
      if (end == timestep || *end != '\0' || !std::isfinite(time))
        throw Error(pvd.string() + ": DataSet " + file + ": timestep '" + timestep +
                    "' is not a number");
    }
    ++entries;
    const fs::path path = pvd.parent_path() / file;
    auto [it, added] = step_of_time.try_emplace(time, steps.size());
    if (added) steps.push_back(VtkStep{{}, time, true});
    for (fs::path& piece : step_files(path))  // parts of one timestep, in file order
      steps[it->second].files.push_back(std::move(piece));
  }
  if (steps.empty()) throw Error(pvd.string() + ": no DataSet entries");
  std::stable_sort(steps.begin(), steps.end(),
                   [](const VtkStep& a, const VtkStep& b) { return a.time < b.time; });
  return steps;
}

}  // namespace funcvol

// .pvd: ParaView's XML collection of datasets over time (<DataSet timestep= part= file=>).
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUtilities.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "funcvol/core/error.h"
#include "funcvol/io/series_sources.h"
#include "funcvol/io/vtk_errors.h"

namespace funcvol {
namespace fs = std::filesystem;

std::vector<VtkStep> read_pvd(const fs::path& pvd) {
  if (!fs::is_regular_file(pvd)) throw Error(pvd.string() + ": no such file");
  vtkSmartPointer<vtkXMLDataElement> root;
  {
    VtkErrorCapture capture;
    root.TakeReference(vtkXMLUtilities::ReadElementFromFile(pvd.c_str()));
    capture.throw_if_failed(pvd.string(), "not valid XML");
  }
  if (!root) throw Error(pvd.string() + ": not valid XML");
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
    steps[it->second].files.push_back(path);  // parts of one timestep, in file order
  }
  if (steps.empty()) throw Error(pvd.string() + ": no DataSet entries");
  std::stable_sort(steps.begin(), steps.end(),
                   [](const VtkStep& a, const VtkStep& b) { return a.time < b.time; });
  return steps;
}

}  // namespace funcvol

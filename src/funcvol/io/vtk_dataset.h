// io/vtk_dataset: internal to io/. A VTK data file read whole (.vti .vtu .vtp .vts .vtr, legacy
// .vtk), after the precheck that keeps VTK from trusting a file's declared sizes; for the series
// reader and for writing decoded values back onto a user's mesh.
#pragma once
#include <vtkDataSet.h>
#include <vtkSmartPointer.h>

#include <filesystem>

namespace funcvol {

// Throws Error naming the file when it is missing, not a VTK data file, corrupt or has no points.
vtkSmartPointer<vtkDataSet> read_vtk_dataset(const std::filesystem::path& file);

}  // namespace funcvol

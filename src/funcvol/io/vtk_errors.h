// io/vtk_errors: internal to io/. Keeps VTK quiet (nothing on stdout/stderr) and collects what it
// would have printed, so a failed VTK read or write becomes one funcvol::Error line that names the
// file. vtkObject::GlobalWarningDisplayOff() is not enough: it also stops VTK from reporting errors
// to observers, so a failure could only be guessed from an empty output.
// This header names no VTK type; vtk_errors.cpp installs a silent vtkOutputWindow once.
#pragma once
#include <string>
#include <vector>

namespace funcvol {

// Collects VTK error messages raised on this thread while it is alive; when captures nest, the
// innermost one gets them.
class VtkErrorCapture {
 public:
  VtkErrorCapture();
  ~VtkErrorCapture();
  VtkErrorCapture(const VtkErrorCapture&) = delete;
  VtkErrorCapture& operator=(const VtkErrorCapture&) = delete;

  bool failed() const { return !errors_.empty(); }
  // The most telling message, on one line, without VTK's "ERROR: In file, line" and
  // "vtkClass (0x…):" prefixes; "" when nothing failed.
  std::string message() const;
  // Throws Error "FILE: WHAT: message" when VTK reported an error.
  void throw_if_failed(const std::string& file, const std::string& what) const;

  void add(std::string error) { errors_.push_back(std::move(error)); }

 private:
  std::vector<std::string> errors_;
  VtkErrorCapture* outer_ = nullptr;
};

}  // namespace funcvol

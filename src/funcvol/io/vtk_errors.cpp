#include "funcvol/io/vtk_errors.h"

#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>

#include <mutex>

#include "funcvol/core/error.h"

namespace funcvol {

namespace {

thread_local VtkErrorCapture* current_capture = nullptr;

class SilentOutputWindow : public vtkOutputWindow {
 public:
  static SilentOutputWindow* New();
  vtkTypeMacro(SilentOutputWindow, vtkOutputWindow) void DisplayText(const char*) override {}
  void DisplayErrorText(const char* text) override {
    if (current_capture && text) current_capture->add(text);
  }
  void DisplayWarningText(const char*) override {}
  void DisplayGenericWarningText(const char*) override {}
  void DisplayDebugText(const char*) override {}
};
vtkStandardNewMacro(SilentOutputWindow);

void install_silent_output() {
  static std::once_flag once;
  std::call_once(once, [] {
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
    vtkNew<SilentOutputWindow> window;
    vtkOutputWindow::SetInstance(window);
  });
}

// "ERROR: In ./IO/x.cxx, line 5\nvtkFoo (0x1234): Error reading dimensions!\n\n" → the text.
std::string clean(const std::string& raw) {
  std::string text = raw;
  if (text.rfind("ERROR: In ", 0) == 0) {
    const std::size_t newline = text.find('\n');
    text = newline == std::string::npos ? std::string() : text.substr(newline + 1);
  }
  const std::size_t prefix = text.find("): ");
  if (prefix != std::string::npos && text.rfind("vtk", 0) == 0) text = text.substr(prefix + 3);
  const std::size_t newline = text.find('\n');
  if (newline != std::string::npos) text = text.substr(0, newline);
  while (!text.empty() && (text.back() == ' ' || text.back() == '.' || text.back() == '!'))
    text.pop_back();
  return text;
}

bool is_pipeline_noise(const std::string& raw) {
  return raw.find("vtkExecutive.cxx") != std::string::npos ||
         raw.find("vtkDemandDrivenPipeline.cxx") != std::string::npos ||
         raw.find("vtkStreamingDemandDrivenPipeline.cxx") != std::string::npos;
}

}  // namespace

VtkErrorCapture::VtkErrorCapture() : outer_(current_capture) {
  install_silent_output();
  current_capture = this;
}

VtkErrorCapture::~VtkErrorCapture() {
  current_capture = outer_;  // an inner capture owns what it caught
}

std::string VtkErrorCapture::message() const {
  for (const std::string& e : errors_)
    if (!is_pipeline_noise(e)) return clean(e);
  return errors_.empty() ? std::string() : clean(errors_.front());
}

void VtkErrorCapture::throw_if_failed(const std::string& file, const std::string& what) const {
  if (failed()) throw Error(file + ": " + what + ": " + message());
}

}  // namespace funcvol

// fuzz target `vtk_header`: precheck_vtk_xml (io/vtk_precheck.h), which refuses a VTK XML file
// whose header declares sizes (extents, point and cell counts, array lengths, offsets) the file
// cannot hold. A file it passes then goes through the real reader (open_series: VTK's XML readers)
// with every step read: the precheck's promise is that what it passes VTK reads without crashing,
// hanging or allocating far beyond the file. The input is the file's bytes; the extension the
// reader needs is taken from the dataset element the text names (.vtu if none).
#include <string>

#include "funcvol/io/series_reader.h"
#include "funcvol/io/vtk_precheck.h"
#include "fuzz_common.h"
#include "fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const funcvol::fuzz::fs::path dir = [] {
    auto p = funcvol::fuzz::scratch_path("vtk_header");
    funcvol::fuzz::fs::create_directories(p);
    return p;
  }();
  const std::string_view bytes = funcvol::fuzz::as_text(data, size);
  const funcvol::fuzz::fs::path file =
      dir / (std::string("input") + funcvol::fuzz::vtk_extension_for(bytes));
  try {
    funcvol::precheck_vtk_xml(bytes, file.string());
  } catch (const funcvol::Error& e) {
    funcvol::fuzz::rejected(e);
    return 0;  // the correct rejection
  }
  funcvol::fuzz::write_file(file, bytes);
  try {
    auto series = funcvol::open_series(file.string());
    for (std::size_t i = 0; i < series->step_count(); ++i) (void)series->read_step(i);
  } catch (const funcvol::Error& e) {
    funcvol::fuzz::rejected(e);  // the correct rejection
  }
  std::error_code ec;
  funcvol::fuzz::fs::remove(file, ec);
  return 0;
}

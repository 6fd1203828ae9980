// io/vtk_precheck: a VTK XML file's declared sizes, checked against the file before VTK reads it.
// VTK 9.1 trusts them: an extent whose point count overflows crashes inside
// vtkXMLDataParser::ReadCompressedData, and a 15 KB file whose compressed-block header claims
// 10⁹ blocks makes it allocate gigabytes. This reads only the XML markup and each array's binary
// header (raw or base64): extents and point/cell counts must fit 64 bits, component counts be
// sane, every header fit in the file, uncompressed data fit in the file, compressed data decode
// to at most what its compressor can expand the file to, and the whole not exceed the memory
// budget. It does not validate the XML as VTK would; what passes is handed to VTK.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "funcvol/core/size_limits.h"

namespace funcvol {

// Throws Error "NAME: …" naming the first declared size the bytes cannot hold.
void precheck_vtk_xml(std::string_view bytes, const std::string& name,
                      const MemoryBudget& budget = {});
// Maps `file` (no copy) and checks it as above.
void precheck_vtk_xml_file(const std::filesystem::path& file, const MemoryBudget& budget = {});

}  // namespace funcvol

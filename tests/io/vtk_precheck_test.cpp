// io/vtk_precheck: files VTK's own writers make (every data mode, encoding, compressor and header
// width) pass and read; crafted headers that crashed VTK 9.1 or made it allocate gigabytes are
// refused with a line naming the file, before VTK sees them.
#include "funcvol/io/vtk_precheck.h"

#include <gtest/gtest.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRectilinearGrid.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLRectilinearGridWriter.h>

#include "funcvol/io/series_reader.h"
#include "io_test_support.h"

namespace funcvol::test {
namespace {

void write_image(const fs::path& file, int mode, bool encode, bool compress, bool wide) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(7, 5, 3);
  vtkNew<vtkFloatArray> values;
  values->SetName("T");
  for (int i = 0; i < 7 * 5 * 3; ++i) values->InsertNextValue(float(i % 11) * 0.5f);
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(file.c_str());
  writer->SetDataMode(mode);
  writer->SetEncodeAppendedData(encode);
  if (!compress) writer->SetCompressorTypeToNone();
  if (wide) writer->SetHeaderTypeToUInt64();
  ASSERT_EQ(writer->Write(), 1);
}

// A rectilinear grid's <Coordinates> hold nx, ny, nz values, not one per point.
TEST(VtkPrecheck, RectilinearGridCoordinatesPass) {
  TempDir dir;
  vtkNew<vtkRectilinearGrid> grid;
  grid->SetDimensions(4, 3, 2);
  vtkNew<vtkDoubleArray> x, y, z;
  for (int i = 0; i < 4; ++i) x->InsertNextValue(i * 0.5);
  for (int i = 0; i < 3; ++i) y->InsertNextValue(i * 0.25);
  for (int i = 0; i < 2; ++i) z->InsertNextValue(i * 2.0);
  grid->SetXCoordinates(x);
  grid->SetYCoordinates(y);
  grid->SetZCoordinates(z);
  vtkNew<vtkFloatArray> values;
  values->SetName("T");
  for (int i = 0; i < 24; ++i) values->InsertNextValue(float(i));
  grid->GetPointData()->SetScalars(values);
  int n = 0;
  for (int mode : {vtkXMLWriter::Ascii, vtkXMLWriter::Binary, vtkXMLWriter::Appended})
    for (bool compress : {false, true}) {
      std::string name = std::to_string(n++);
      name += ".vtr";
      vtkNew<vtkXMLRectilinearGridWriter> writer;
      writer->SetInputData(grid);
      writer->SetFileName((dir / name).c_str());
      writer->SetDataMode(mode);
      if (!compress) writer->SetCompressorTypeToNone();
      ASSERT_EQ(writer->Write(), 1);
      EXPECT_NO_THROW(precheck_vtk_xml_file(dir / name)) << read_text(dir / name).substr(0, 600);
    }
}

TEST(VtkPrecheck, EveryLayoutVtkWritesPassesAndReads) {
  TempDir dir;
  int n = 0;
  for (int mode : {vtkXMLWriter::Ascii, vtkXMLWriter::Binary, vtkXMLWriter::Appended})
    for (bool encode : {false, true})
      for (bool compress : {false, true})
        for (bool wide : {false, true}) {
          // Appended piece by piece: GCC 12 gives a false -Wrestrict for `"f" + std::string&&`.
          std::string name = std::to_string(n++);
          name += ".vti";
          const fs::path file = dir / name;
          write_image(file, mode, encode, compress, wide);
          SCOPED_TRACE(read_text(file).substr(0, 400));
          EXPECT_NO_THROW(precheck_vtk_xml_file(file));
          const Samples s = open_series(file.string())->read_step(0);
          ASSERT_EQ(s.values.size(), 105u);
          EXPECT_EQ(s.values[13], 1.0f);
        }
}

// The file `funcvol gen --format vti` writes (appended raw, zlib), with parts replaced.
std::string appended_file(const std::string& extent, const std::string& header) {
  return R"(<VTKFile type="ImageData" version="0.1" byte_order="LittleEndian" header_type="UInt32" compressor="vtkZLibDataCompressor">
  <ImageData WholeExtent=")" +
         extent + R"(" Origin="0 0 0" Spacing="1 1 1">
    <Piece Extent=")" +
         extent + R"(">
      <PointData Scalars="T">
        <DataArray type="Float32" Name="T" format="appended" offset="0"/>
      </PointData>
    </Piece>
  </ImageData>
  <AppendedData encoding="raw">
   _)" + header +
         "\n  </AppendedData>\n</VTKFile>\n";
}

std::string le32(std::initializer_list<std::uint32_t> words) {
  std::string s;
  for (std::uint32_t w : words)
    for (int b = 0; b < 4; ++b) s.push_back(char((w >> (8 * b)) & 0xff));
  return s;
}

std::string refusal(const std::string& bytes, std::uint64_t budget = 0) {
  try {
    precheck_vtk_xml(bytes, "x.vti", MemoryBudget{budget, "max_memory"});
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(VtkPrecheck, CraftedSizesAreRefusedBeforeVtkReadsThem) {
  // 2 × 2 × 2 points: one zlib block of 32 bytes, 10 compressed.
  const std::string ok = appended_file("0 1 0 1 0 1", le32({1, 32, 32, 10}) + std::string(10, 'z'));
  EXPECT_EQ(refusal(ok), "");
  const std::pair<std::string, std::string> cases[] = {
      // An extent whose point count overflows VTK's int (crashed in ReadCompressedData).
      {appended_file("0 2147483647 0 2147483647 0 3", le32({1, 32, 32, 10})),
       "is not a valid range"},
      // 10⁹ blocks in a 15 KB file (VTK allocated 8.2 GB for their sizes).
      {appended_file("0 1 0 1 0 1", le32({1000000000, 32, 32})), "1000000000 blocks"},
      {appended_file("0 1 0 1 0 1", le32({1, 32, 32, 4000})), "run past the end of the file"},
      {appended_file("0 1 0 1 0 1", le32({1, 64, 64, 10}) + std::string(10, 'z')),
       "decodes to 64 bytes, its tuples need 32"},
      {appended_file("0 9999 0 9999 0 9999", le32({1, 32, 32, 10})), "its arrays needs 3.64 TiB"},
      {appended_file("0 1 0 x 0 1", ""), "\"x\" is not an integer"},
      {appended_file("0 1 0 1 0", ""), "needs 6 integers"},
  };
  for (const auto& [bytes, expected] : cases) {
    const std::string message = refusal(bytes);
    EXPECT_EQ(message.rfind("x.vti: ", 0), 0u) << message;
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
  EXPECT_NE(refusal(ok, 16).find("its arrays needs 32 bytes, more than the memory limit"),
            std::string::npos);
  // VTK reads from the byte after the first one past the tag, '_' or not (fuzz-found: it then
  // read a block header the check had not seen).
  std::string stray = ok;
  stray.replace(stray.find("   _"), 4, "   x_");
  EXPECT_NE(refusal(stray).find("AppendedData does not start with '_'"), std::string::npos);
}

TEST(VtkPrecheck, ReaderRefusesACraftedFileWithOneLine) {
  TempDir dir;
  write_text(dir / "bad.vti", appended_file("0 1 0 1 0 1", le32({1000000000, 32, 32})));
  const std::string message = error_of([&] { open_series(dir.str("bad.vti"))->read_step(0); });
  EXPECT_EQ(message.rfind(dir.str("bad.vti") + ": ", 0), 0u) << message;
  EXPECT_NE(message.find("blocks"), std::string::npos) << message;
}

}  // namespace
}  // namespace funcvol::test

// Inputs found by the libFuzzer targets in fuzz/ (scripts/fuzz), kept as regressions: every file
// in tests/data/fuzz-regressions/TARGET/ must be read or rejected with funcvol::Error — never a
// crash, a hang or another exception (VTK files: refused by the precheck, see below). The seed
// corpora in fuzz/corpus/TARGET/ run too and, being valid files, must be read without error. Each
// check does what the fuzz target does, so a reproducer fails here the way it failed there (a
// memory error crashes this test; the sanitizers of the fuzz build are needed to see undefined
// behaviour that does not crash).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "../../fuzz/fuzz_inputs.h"
#include "funcvol/codec/frame_message.h"
#include "funcvol/codec/sequence.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "funcvol/io/series_reader.h"
#include "funcvol/io/vtk_precheck.h"

namespace funcvol {
namespace {

namespace fs = std::filesystem;

const fs::path kSourceDir = FUNCVOL_SOURCE_DIR;

// The files in dir, sorted (none when dir does not exist).
std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}
std::vector<fs::path> seeds(const char* target) {
  return files_in(kSourceDir / "fuzz/corpus" / target);
}
std::vector<fs::path> regressions(const char* target) {
  return files_in(kSourceDir / "tests/data/fuzz-regressions" / target);
}

std::vector<std::uint8_t> read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class F>
void expect_read_or_error(F&& read) {
  try {
    read();
  } catch (const Error&) {
    // the correct rejection
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw " << typeid(e).name() << " (not funcvol::Error): " << e.what();
  } catch (...) {
    ADD_FAILURE() << "threw something that is not a std::exception";
  }
}

TEST(FuzzRegression, ContainerSeedsAreReadAndReproducersRejected) {
  const auto valid = seeds("container");
  ASSERT_FALSE(valid.empty()) << "no seeds in fuzz/corpus/container";
  for (const fs::path& file : valid) {
    SCOPED_TRACE(file.string());
    EXPECT_NO_THROW(fuzz::read_container(file));
  }
  for (const fs::path& file : regressions("container")) {
    SCOPED_TRACE(file.string());
    expect_read_or_error([&] { fuzz::read_container(file); });
  }
}

TEST(FuzzRegression, FrameMessageSeedsDecodeAndReproducersAreRejected) {
  const auto valid = seeds("frame_message");
  ASSERT_FALSE(valid.empty()) << "no seeds in fuzz/corpus/frame_message";
  for (const fs::path& file : valid) {
    SCOPED_TRACE(file.string());
    const auto bytes = read_bytes(file);
    EXPECT_NO_THROW((void)decode_step_message(bytes, file.string()));
  }
  for (const fs::path& file : regressions("frame_message")) {
    SCOPED_TRACE(file.string());
    const auto bytes = read_bytes(file);
    expect_read_or_error([&] { (void)decode_step_message(bytes, file.string()); });
  }
}

// As fuzz/fuzz_vtk_header.cpp (fuzz/fuzz_inputs.h): the precheck, then VTK's reader through
// open_series (whose vtk_reader runs the precheck again) on a copy named with the extension the
// target gives it.
void read_vtk(const fs::path& file, const fs::path& scratch_dir) {
  const auto bytes = read_bytes(file);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  precheck_vtk_xml(text, file.string());
  const fs::path copy = scratch_dir / (std::string("input") + fuzz::vtk_extension_for(text));
  std::ofstream(copy, std::ios::binary).write(text.data(), std::streamsize(text.size()));
  auto series = open_series(copy.string());
  for (std::size_t i = 0; i < series->step_count(); ++i) (void)series->read_step(i);
}

TEST(FuzzRegression, VtkSeedsAreReadAndReproducersRejected) {
  const auto valid = seeds("vtk_header");
  ASSERT_FALSE(valid.empty()) << "no seeds in fuzz/corpus/vtk_header";
  const fs::path dir =
      fs::temp_directory_path() / ("funcvol_fuzz_regression_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const fs::path& file : valid) {
    SCOPED_TRACE(file.string());
    EXPECT_NO_THROW(read_vtk(file, dir));
  }
  // Every VTK reproducer so far is a file whose header declares more than it holds, which VTK
  // 9.1 trusts (allocating gigabytes, or crashing): the precheck must refuse it, so VTK never
  // sees it. A future reproducer the precheck rightly passes (a bug in vtk_reader.cpp itself)
  // belongs in a check of read_vtk that expects funcvol::Error, as for the container.
  for (const fs::path& file : regressions("vtk_header")) {
    SCOPED_TRACE(file.string());
    const auto bytes = read_bytes(file);
    EXPECT_THROW(precheck_vtk_xml({reinterpret_cast<const char*>(bytes.data()), bytes.size()},
                                  file.string()),
                 Error);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace funcvol

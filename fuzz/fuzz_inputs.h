// What a fuzz target does with one input, shared with tests/io/fuzz_regression_test.cpp so that a
// reproducer kept as a regression is read there exactly as the target read it.
#pragma once
#include <algorithm>
#include <filesystem>
#include <string_view>
#include <vector>

#include "funcvol/codec/sequence.h"
#include "funcvol/io/container.h"

namespace funcvol::fuzz {

// A .fvol file: open, every frame in order and backwards, read_sequence, then a small evaluation of
// the decoded Sequence (a few steps at one point, a few points through the BSP tree, and the META
// grid with its dims cut to ≤ 6 per axis, so a valid file's large grid does not cost seconds per
// input; a huge grid is the size limits' business, core/size_limits). Throws funcvol::Error on a
// bad file.
inline void read_container(const std::filesystem::path& file) {
  ContainerReader reader(file);
  for (std::size_t i = 0; i < reader.frame_count(); ++i) {
    (void)reader.function_count(i);
    (void)reader.read_frame(i);
  }
  // Out of order too (version 6 then decodes the frame's group from its I-frame).
  for (std::size_t i = reader.frame_count(); i-- > 0;) (void)reader.read_frame(i);
  const Sequence sequence = read_sequence(file);
  const Box3& b = sequence.info.world_bounds;
  const Vec3 centre = 0.5 * b.lo + 0.5 * b.hi;
  const std::vector<Vec3> points = {b.lo, centre, b.hi};
  Grid grid;
  if (!sequence.info.grids.empty()) {
    grid = sequence.info.grids.front();
    for (int& d : grid.dims) d = std::min(d, 6);
  } else {
    grid.dims = {3, 3, 3};
    grid.origin = b.lo;
    grid.spacing = 0.5 * (b.hi - b.lo);
  }
  for (std::size_t t = 0; t < std::min<std::size_t>(sequence.size(), 8); ++t) {
    (void)sequence.evaluate(t, centre);
    (void)sequence.evaluate(t, points);
    (void)sequence.evaluate_grid(t, grid);
  }
}

// The extension VTK's reader needs for a VTK XML text, from the dataset element it names.
inline const char* vtk_extension_for(std::string_view text) {
  const std::string_view head = text.substr(0, 4096);
  if (head.find("<ImageData") != head.npos) return ".vti";
  if (head.find("<PolyData") != head.npos) return ".vtp";
  if (head.find("<StructuredGrid") != head.npos) return ".vts";
  if (head.find("<RectilinearGrid") != head.npos) return ".vtr";
  return ".vtu";
}

}  // namespace funcvol::fuzz

// data/samples: one time step of scattered (or gridded) samples, in the data's own units and
// coordinates. Knows nothing of encoding. Positions are shared between steps when they do not
// move (std::shared_ptr to a const PointSet); gradients are filled by data/gradients.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "funcvol/core/vec3.h"

namespace funcvol {

// A regular grid: point (i, j, k) is origin + (i·sx, j·sy, k·sz), index i + nx·(j + ny·k).
struct Grid {
  std::array<int, 3> dims{0, 0, 0};
  Vec3 origin;
  Vec3 spacing{1, 1, 1};

  std::size_t point_count() const {
    return std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
  }
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims[0]) * (std::size_t(j) + std::size_t(dims[1]) * k);
  }
  Vec3 position(int i, int j, int k) const {
    return {origin.x + i * spacing.x, origin.y + j * spacing.y, origin.z + k * spacing.z};
  }
  Box3 bounds() const {
    Box3 b;
    b.expand(origin);
    b.expand(position(dims[0] - 1, dims[1] - 1, dims[2] - 1));
    return b;
  }
  friend bool operator==(const Grid&, const Grid&) = default;
};

struct PointSet {
  std::vector<Vec3> positions;  // world coordinates, float64 as read (georeferenced data too)
  std::optional<Grid> grid;     // set when positions are exactly this grid, x fastest

  std::size_t size() const { return positions.size(); }
  Box3 bounds() const;
  static PointSet from_grid(const Grid& grid);
};

struct Samples {
  std::shared_ptr<const PointSet> points;
  std::vector<float> values;     // one per point, in the data's units
  std::vector<Vec3f> gradients;  // ∇Y per point (data units per world unit); may be empty
  double time = 0;               // the step's time value (from the series), not its index
  std::string source;            // file (or generator) it came from, for messages
  // The one VTK file whose points (or, with cell_data, cell centres) these positions are, in the
  // file's order: what `export --mesh` writes the decoded field back onto. Empty when the step
  // is not one VTK file (a raw series, CSV, several parts).
  std::string mesh_file;
  bool cell_data = false;

  std::size_t size() const { return values.size(); }
  // Throws Error naming `source` on count mismatch, empty input or a NaN/Inf value or position.
  void validate() const;
};

}  // namespace funcvol

// render/pframe_cache: P-frame rendering as paper §4.3 and Fig. 3. f(t − 1) — the I-frame of
// t's group plus the P-frames before t — is evaluated once into a 3D grid (the paper's "render to
// 3D texture") and kept; stepping forward within the group adds only the new frame's functions,
// so a P-frame's render evaluates its own few functions plus one trilinear lookup per sample. A
// jump backwards, into another group, or a new I-frame rebuilds it. The grid is the input's grid
// by default (the paper: "the grid size depends on the original input data"), else 128 points
// along the data's longest side. Its values are in the data's units (offset included).
// Must not render; knows nothing of cameras or files.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "funcvol/codec/sequence.h"
#include "funcvol/render/value_grid.h"

namespace funcvol {

struct PFrameCacheOptions {
  // Grid points along the data box's longest side; 0: the input's grid (SequenceInfo::grids),
  // else kDefaultResolution.
  int resolution = 0;
  static constexpr int kDefaultResolution = 128;
  MemoryBudget memory;    // the grid (float) and its running sum (double): 12 bytes per node
  void validate() const;  // 0 or 2..1024
};

// What prepare() did, for the benchmark and the viewer's status line.
struct CacheUpdate {
  enum class Kind : std::uint8_t { NotNeeded, Reused, Extended, Rebuilt };
  Kind kind = Kind::NotNeeded;
  std::size_t frames_added = 0;       // frames splatted into the grid by this call
  std::uint64_t functions_added = 0;  // functions splatted (an update's old ones count, negated)
  double seconds = 0;
  std::string brief() const;  // "rebuilt: 3 frames, 512 functions, 0.02 s"
};

class PFrameCache {
 public:
  explicit PFrameCache(PFrameCacheOptions options = {});

  // Makes the grid hold f(t − 1) of `sequence` when t is a P-frame (else NotNeeded and the grid
  // is left as it is). One cache serves one Sequence; the grid is laid out on the first call.
  // Throws Error when t is out of range.
  CacheUpdate prepare(const Sequence& sequence, std::size_t t);

  // f(t − 1) of the last prepared P-frame t; a snapshot: later prepare() calls never change a
  // grid that someone still holds (they copy it first).
  std::shared_ptr<const ValueGrid> grid() const { return grid_; }
  // Frames [iframe, through] are in the grid; nothing before the first P-frame.
  std::optional<std::size_t> iframe() const { return iframe_; }
  std::optional<std::size_t> through() const { return through_; }
  // The grid's nodes in world coordinates (what prepare() samples).
  const Grid& world_grid() const { return world_; }

 private:
  void lay_out(const SequenceInfo& info);
  // Splats frame `frame`'s change of f into the grid; returns the functions splatted.
  std::size_t add_frame(const Sequence& sequence, std::size_t frame);

  PFrameCacheOptions options_;
  Grid world_;
  std::vector<double> sum_;  // Σ φ over the frames in the grid, per node (exact incremental adds)
  std::shared_ptr<ValueGrid> grid_;
  std::optional<std::size_t> iframe_, through_;
};

}  // namespace funcvol

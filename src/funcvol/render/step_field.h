// render/step_field: from an encoded Sequence to the RenderField of one step, the way the
// paper renders it (§4.2–4.3, Fig. 3): an I-frame evaluates its own functions; a P-frame
// evaluates its own functions on top of the cached f(t − 1) (or, without the cache, every
// function from its I-frame on, as Eq. 2 does). Global or through a BSP tree / octree. The
// builder keeps the P-frame cache between calls, so stepping forward through a group extends it.
// Knows nothing of cameras, images or files.
#pragma once
#include <array>
#include <optional>
#include <span>

#include "funcvol/codec/sequence.h"
#include "funcvol/render/pframe_cache.h"
#include "funcvol/render/render_field.h"
#include "funcvol/spatial/hierarchy.h"

namespace funcvol {

struct StepFieldOptions {
  // The spatial hierarchy a sample goes through; nullopt: global rendering (all functions).
  std::optional<HierarchyType> hierarchy = HierarchyType::Bsp;
  int max_per_cell = HierarchyOptions{}.max_per_cell;  // M_max; the cutoff is the file's
  int max_level = HierarchyOptions{}.max_level;        // L_max
  bool use_cache = true;  // P-frames through the cache of f(t − 1) (§4.3)
  PFrameCacheOptions cache;
  void validate() const;
};

struct StepField {
  RenderField field;
  FrameType type = FrameType::I;
  std::size_t functions = 0;  // evaluated per step: Table 3's "number of functions DE"
  CacheUpdate cache;          // what the cache did for this step
  double seconds = 0;         // building the hierarchy and the field (and the cache update)
};

class StepFieldBuilder {
 public:
  explicit StepFieldBuilder(StepFieldOptions options = {});
  // Throws Error when t is out of range. One builder serves one Sequence.
  StepField build(const Sequence& sequence, std::size_t t);
  // The field at any `time` between the first step's and the last's (codec/continuous_time.h):
  // one sum of functions, without the cache (type: the frame at or before `time`). Throws Error
  // when time is outside the series or its frames' times do not increase.
  StepField build_at_time(const Sequence& sequence, double time);
  const StepFieldOptions& options() const { return options_; }
  const PFrameCache& cache() const { return cache_; }

 private:
  RenderField make_field(std::span<const Gaussian> functions, FieldSetup setup,
                         double cutoff) const;
  StepFieldOptions options_;
  PFrameCache cache_;
};

// The data's box in the unit frame (where rays sample).
Box3 unit_box(const SequenceInfo& info);
// The values step t spans as encoded: [offset, offset + scale] of its I-frame (max normalisation:
// [0, max]; range: [min, max]) — the transfer function's default range.
std::array<double, 2> encoded_value_range(const Sequence& sequence, std::size_t t);

}  // namespace funcvol

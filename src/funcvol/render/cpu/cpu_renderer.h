// render/cpu/cpu_renderer: the reference volume renderer (paper §4): emission–absorption ray
// casting (S samples per box diagonal along each ray) and view-aligned slicing (S planes
// perpendicular to the view direction, composited front to back in order), both front-to-back
// with the transfer function's opacity corrected for the step length, and early ray termination.
// Through a hierarchical RenderField, samples in index voxels whose every value is transparent
// are skipped — ray casting jumps to the voxel's exit, slicing does not evaluate the plane there
// — which changes no pixel. Rows are rendered in blocks on all threads; each pixel depends on
// nothing else, so the image is identical for any thread count. No GL, no files.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

#include "funcvol/render/cpu/render_field.h"
#include "funcvol/render/image.h"
#include "funcvol/render/scene.h"

namespace funcvol {

enum class RenderMethod : std::uint8_t { RayCast = 0, Slice = 1 };
const char* to_string(RenderMethod method);
RenderMethod parse_render_method(std::string_view name);  // "raycast" | "slice"; throws Error

struct RenderOptions {
  int width = 600;  // the paper's Table 3 viewport
  int height = 600;
  RenderMethod method = RenderMethod::RayCast;
  // Ray casting: the step is the box diagonal / samples (a ray through the whole diagonal takes
  // `samples` samples). Slicing: this many planes across the box's depth along the view.
  int samples = 256;  // Table 3: 256 ray samples, 256 slices
  // Stop a ray once its accumulated opacity reaches this; ≥ 1 never stops early.
  double termination_opacity = 0.99;
  // Skip transparent index voxels of a hierarchical field (exact; off only to measure it).
  bool skip_empty = true;
  int threads = 0;        // 0: the process default (core/parallel.h)
  void validate() const;  // throws Error naming the option
};

struct RenderStats {
  std::uint64_t rays = 0;           // pixels whose ray meets the data box
  std::uint64_t samples = 0;        // samples evaluated
  std::uint64_t skipped = 0;        // sample positions passed over in transparent voxels/blocks
  std::uint64_t culled = 0;         // samples whose cached value stays transparent (not evaluated)
  std::uint64_t support_tests = 0;  // functions tested per sample, summed
  std::uint64_t terminated = 0;     // rays stopped by early termination
  double seconds = 0;
  std::string brief() const;
};

// Draws `field` as seen by scene.camera (world coordinates; the field's frame() maps them to the
// unit frame). Throws Error on bad options or an invalid camera.
Image render_cpu(const Scene& scene, const RenderField& field, const RenderOptions& options,
                 RenderStats* stats = nullptr);

}  // namespace funcvol

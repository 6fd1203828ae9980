// render/render_options: what a renderer is asked to do with a field (image size, method, samples,
// early termination) and what it reports having done. Shared by both backends, so that one
// options struct and one stats struct drive the CPU reference renderer and the GL renderer alike.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "funcvol/core/encoding.h"

namespace funcvol {

// Emission–absorption ray casting, or view-aligned slicing composited front to back.
enum class RenderMethod : std::uint8_t { RayCast = 0, Slice = 1 };
template <>
struct EnumNames<RenderMethod> {
  static constexpr std::array<std::string_view, 2> names{"raycast", "slice"};
};
RenderMethod parse_render_method(std::string_view name);  // "raycast" | "slice"; throws Error

struct RenderOptions {
  int width = 600;  // the paper's Table 3 viewport
  int height = 600;
  RenderMethod method = RenderMethod::RayCast;
  // Ray casting: the step is the box diagonal / samples (a ray through the whole diagonal takes
  // `samples` samples). Slicing: this many planes across the box's depth along the view.
  int samples = 256;  // Table 3: 256 ray samples, 256 slices
  // Shift each pixel's samples (ray casting) or planes (slicing) by its ray_jitter
  // (render/ray.h) against banding on thin layers; off: t = k·Δ, planes at (k + ½)·spacing.
  bool jitter = true;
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
  double seconds = 0;               // the draw (GL: until glFinish, without the read-back)
  std::string brief() const;
};

}  // namespace funcvol

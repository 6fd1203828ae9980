#include "funcvol/render/cpu/cpu_renderer.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/render/cpu/compositing.h"

namespace funcvol {

namespace {
// Rows per parallel block: enough pixels to amortise a slicing block's plane loop, small enough
// to balance the uneven cost of rows (the funnel is in the middle of the image).
constexpr int kRowsPerBlock = 4;
}  // namespace

Image render_cpu(const Scene& scene, const RenderField& field, const RenderOptions& options,
                 RenderStats* stats) {
  options.validate();
  scene.validate();
  const auto start = std::chrono::steady_clock::now();
  // Ray casting: each sample stands for one step, kReferenceSamples/S reference steps
  // (transfer_function.h); slicing works its ratio out per pixel.
  const Shading shading(scene.transfer_function,
                        float(double(kReferenceSamples) / options.samples));
  const EmptySpace empty(field, shading, options.skip_empty);
  const cpu_detail::Frame frame{scene,
                                field,
                                options,
                                shading,
                                empty,
                                PixelRays(scene.camera, options.width, options.height),
                                length(field.domain().extent())};
  Image image(options.width, options.height, scene.background);
  const std::size_t blocks = std::size_t((options.height + kRowsPerBlock - 1) / kRowsPerBlock);
  std::vector<cpu_detail::BlockStats> block_stats(blocks);
  parallel_blocks(
      std::size_t(options.height),
      [&](std::size_t y0, std::size_t y1, std::size_t b) {
        if (options.method == RenderMethod::RayCast)
          cpu_detail::raycast_rows(frame, int(y0), int(y1), image, block_stats[b]);
        else
          cpu_detail::slice_rows(frame, int(y0), int(y1), image, block_stats[b]);
      },
      kRowsPerBlock, options.threads);
  if (stats) {
    *stats = {};
    for (const auto& s : block_stats) {
      stats->rays += s.rays;
      stats->samples += s.samples;
      stats->skipped += s.skipped;
      stats->culled += s.culled;
      stats->support_tests += s.support_tests;
      stats->terminated += s.terminated;
    }
    stats->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return image;
}

Image CpuRenderer::render(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  if (!field_) throw Error("render: no field set");
  return render_cpu(scene, *field_, options, stats);
}

}  // namespace funcvol

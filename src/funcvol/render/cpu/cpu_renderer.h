// render/cpu/cpu_renderer: the reference volume renderer (paper §4): emission–absorption ray
// casting (S samples per box diagonal along each ray) and view-aligned slicing (S planes
// perpendicular to the view direction, composited front to back in order), both front-to-back
// with the transfer function's opacity corrected for the step length, and early ray termination.
// Through a hierarchical RenderField, samples in index voxels whose every value is transparent
// are skipped — ray casting jumps to the voxel's exit, slicing does not evaluate the plane there
// — which changes no pixel. Rows are rendered in blocks on all threads; each pixel depends on
// nothing else, so the image is identical for any thread count. No GL, no files.
#pragma once
#include <string>

#include "funcvol/render/image.h"
#include "funcvol/render/render_field.h"
#include "funcvol/render/render_options.h"
#include "funcvol/render/renderer.h"
#include "funcvol/render/scene.h"

namespace funcvol {

// Draws `field` as seen by scene.camera (view coordinates, world ⊙ axis_scale; the field's frame()
// maps them to the unit frame). Throws Error on bad options or an invalid camera.
Image render_cpu(const Scene& scene, const RenderField& field, const RenderOptions& options,
                 RenderStats* stats = nullptr);

// render_cpu() behind the Renderer interface. The field set must outlive the draws.
class CpuRenderer final : public Renderer {
 public:
  void set_field(const RenderField& field) override { field_ = &field; }
  Image render(const Scene& scene, const RenderOptions& options,
               RenderStats* stats = nullptr) override;
  std::string description() const override { return "cpu (reference renderer)"; }

 private:
  const RenderField* field_ = nullptr;
};

}  // namespace funcvol

// The GL renderer against the CPU reference renderer on the same fields and scenes: ray casting
// and slicing, global and hierarchical, an I-frame and a P-frame drawn over the cached f(t − 1).
// Runs on whatever EGL gives (Mesa's llvmpipe here, a GPU driver elsewhere).
#include "funcvol/render/gl/gl_renderer.h"
#include "funcvol/render/cpu/cpu_renderer.h"

#include <gtest/gtest.h>

#include "funcvol/render/gl/gl_context.h"
#include "funcvol/render/step_field.h"
#include "render/render_test_support.h"

namespace funcvol {
namespace {

struct Case {
  const char* name;
  RenderMethod method;
  bool hierarchical;
  std::size_t step;
  bool rotated = false;  // half the functions oriented (core/rotation.h)
};

class GlMatchesCpu : public ::testing::TestWithParam<Case> {
 protected:
  static void SetUpTestSuite() { context_ = std::make_unique<gl::HeadlessContext>(); }
  static void TearDownTestSuite() { context_.reset(); }
  static std::unique_ptr<gl::HeadlessContext> context_;
};
std::unique_ptr<gl::HeadlessContext> GlMatchesCpu::context_;

// The field of step t as the renderers get it, stepping forward so that P-frames use the cache.
StepField field_of(const Sequence& s, const Case& c) {
  StepFieldOptions field_options;
  if (!c.hierarchical) field_options.hierarchy.reset();
  field_options.max_per_cell = 8;
  StepFieldBuilder builder(field_options);
  StepField step{};
  for (std::size_t t = 0; t <= c.step; ++t) step = builder.build(s, t);
  return step;
}

// Stated tolerance: PSNR ≥ 100 dB. The two evaluate the same floats in the same order and differ
// by exp()'s last bits and the GL's float camera rays: measured 128.8–130.7 dB on llvmpipe. The
// CPU reference is drawn without early ray termination, which GL slicing (blending) cannot do.
// The bound is shown to reject pictures that are wrong in small ways: the drawn frame's newest
// functions left out (the P-frame's 12): 25–50.4 dB, or the camera 1° off: 43.4–44.5 dB.
constexpr double kGlBoundDb = 100;

TEST_P(GlMatchesCpu, WithinStatedPsnr) {
  const Case c = GetParam();
  // An I-frame of 60 functions and two P-frames of 12 on [−1, 3]³ with a 49³ grid (the cache's).
  const Sequence s = testing::synthetic_sequence(60, 2, 12, 7, c.rotated);
  const StepField step = field_of(s, c);
  Scene scene;
  scene.camera = Camera::framing(s.info.world_bounds, 35, 25);
  const auto range = encoded_value_range(s, c.step);
  scene.transfer_function = TransferFunction::preset("viridis", range[0], range[1]);
  RenderOptions options;
  options.width = options.height = 96;
  options.samples = 96;
  options.method = c.method;
  options.termination_opacity = 2;  // off: blending cannot stop early
  const Image cpu = render_cpu(scene, step.field, options);
  gl::GlRenderer gl_renderer;
  gl_renderer.upload(step.field);
  const Image gpu = gl_renderer.render(scene, options);
  const double db = psnr(cpu, gpu);
  RecordProperty("psnr_db", std::to_string(db));
  std::printf("%s: PSNR %.1f dB, max |Δ| %.4f (%s)\n", c.name, db, max_difference(cpu, gpu),
              context_->renderer().c_str());
  EXPECT_GE(db, kGlBoundDb);

  // Wrong pictures the bound must reject.
  Sequence dropped = s;
  auto& newest = dropped.frames[c.step].functions;
  newest.resize(newest.size() - 12);
  const StepField without = field_of(dropped, c);
  gl::GlRenderer wrong_field;
  wrong_field.upload(without.field);
  const double db_dropped = psnr(cpu, wrong_field.render(scene, options));
  Scene turned = scene;
  turned.camera = Camera::framing(s.info.world_bounds, 36, 25);
  const double db_turned = psnr(cpu, gl_renderer.render(turned, options));
  std::printf("  newest 12 functions dropped: %.1f dB; camera 1° off: %.1f dB\n", db_dropped,
              db_turned);
  EXPECT_LT(db_dropped, kGlBoundDb);
  EXPECT_LT(db_turned, kGlBoundDb);
  // Not a blank picture on both sides: the volume covers a good part of the image.
  int coloured = 0;
  for (const Rgb& p : cpu.pixels)
    coloured += std::abs(p.r - scene.background.r) + std::abs(p.g - scene.background.g) > 0.05f;
  EXPECT_GT(coloured, int(cpu.pixels.size() / 10));
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, GlMatchesCpu,
    ::testing::Values(Case{"raycast_global_iframe", RenderMethod::RayCast, false, 0},
                      Case{"raycast_bsp_iframe", RenderMethod::RayCast, true, 0},
                      Case{"raycast_bsp_pframe_cache", RenderMethod::RayCast, true, 2},
                      Case{"raycast_global_pframe_cache", RenderMethod::RayCast, false, 2},
                      Case{"slice_global_iframe", RenderMethod::Slice, false, 0},
                      Case{"slice_bsp_pframe_cache", RenderMethod::Slice, true, 2},
                      Case{"raycast_bsp_oriented", RenderMethod::RayCast, true, 0, true},
                      Case{"raycast_global_oriented_pframe", RenderMethod::RayCast, false, 2,
                           true}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(GlContext, ReportsAnOpenGL45Renderer) {
  gl::HeadlessContext context;
  EXPECT_FALSE(context.renderer().empty());
  EXPECT_EQ(context.version().rfind("4.", 0), 0u) << context.version();
}

}  // namespace
}  // namespace funcvol

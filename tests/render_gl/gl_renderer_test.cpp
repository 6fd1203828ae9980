// The GL renderer against the CPU reference renderer on the same fields and scenes: ray casting
// and slicing, global and hierarchical, an I-frame and a P-frame drawn over the cached f(t − 1).
// Runs on whatever EGL gives (Mesa's llvmpipe here, a GPU driver elsewhere).
#include "funcvol/render/gl/gl_renderer.h"

#include <gtest/gtest.h>

#include <random>

#include "funcvol/render/cpu/step_field.h"
#include "funcvol/render/gl/gl_context.h"

namespace funcvol {
namespace {

std::vector<Gaussian> random_gaussians(int n, unsigned seed, float s_lo, float s_hi, float w_lo) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.1f, 0.9f), s(s_lo, s_hi), w(w_lo, 1.0f);
  std::vector<Gaussian> gs;
  for (int i = 0; i < n; ++i) gs.push_back({w(rng), {u(rng), u(rng), u(rng)}, {s(rng), s(rng), s(rng)}});
  return gs;
}

// An I-frame and two P-frames on the world box [−1, 3]³ with a 33³ input grid (the cache's).
Sequence sequence() {
  Sequence s;
  s.info.domain.origin = {-1, -1, -1};
  s.info.domain.scale = 4;
  s.info.world_bounds.expand({-1, -1, -1});
  s.info.world_bounds.expand({3, 3, 3});
  Grid g;
  g.dims = {33, 33, 33};
  g.origin = {-1, -1, -1};
  g.spacing = {4.0 / 32, 4.0 / 32, 4.0 / 32};
  s.info.grids = {g};
  Frame i;
  i.offset = 2;
  i.scale = 5;
  i.functions = random_gaussians(60, 7, 0.05f, 0.2f, -0.2f);
  s.frames.push_back(i);
  for (unsigned p = 1; p <= 2; ++p) {
    Frame f;
    f.type = FrameType::P;
    f.mode = Mode::Residual;
    f.functions = random_gaussians(12, 7 + 31 * p, 0.04f, 0.1f, -0.6f);
    for (Gaussian& x : f.functions) x.weight *= 0.3f;
    s.frames.push_back(f);
  }
  return s;
}

struct Case {
  const char* name;
  RenderMethod method;
  bool hierarchical;
  std::size_t step;
};

class GlMatchesCpu : public ::testing::TestWithParam<Case> {
 protected:
  static void SetUpTestSuite() { context_ = std::make_unique<gl::HeadlessContext>(); }
  static void TearDownTestSuite() { context_.reset(); }
  static std::unique_ptr<gl::HeadlessContext> context_;
};
std::unique_ptr<gl::HeadlessContext> GlMatchesCpu::context_;

// Stated tolerance: PSNR ≥ 35 dB (the bound). The two evaluate the same floats in the
// same order; they differ by exp()'s last bits, the GL's float camera rays, and — for slicing —
// early ray termination, which blending cannot do (the CPU stops at 99 % opacity).
TEST_P(GlMatchesCpu, WithinStatedPsnr) {
  const Case c = GetParam();
  const Sequence s = sequence();
  StepFieldOptions field_options;
  if (!c.hierarchical) field_options.hierarchy.reset();
  field_options.max_per_cell = 8;
  StepFieldBuilder builder(field_options);
  StepField step{};
  for (std::size_t t = 0; t <= c.step; ++t) step = builder.build(s, t);  // step forward: the cache
  Scene scene;
  scene.camera = Camera::framing(s.info.world_bounds, 35, 25);
  const auto range = encoded_value_range(s, c.step);
  scene.transfer_function = TransferFunction::preset("viridis", range[0], range[1]);
  RenderOptions options;
  options.width = options.height = 96;
  options.samples = 96;
  options.method = c.method;
  const Image cpu = render_cpu(scene, step.field, options);
  gl::GlRenderer gl_renderer;
  gl_renderer.upload(step.field);
  const Image gpu = gl_renderer.render(scene, options);
  const double db = psnr(cpu, gpu);
  RecordProperty("psnr_db", std::to_string(db));
  std::printf("%s: PSNR %.1f dB, max |Δ| %.4f (%s)\n", c.name, db, max_difference(cpu, gpu),
              context_->renderer().c_str());
  EXPECT_GE(db, 35.0);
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
                      Case{"slice_bsp_pframe_cache", RenderMethod::Slice, true, 2}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(GlContext, ReportsAnOpenGL45Renderer) {
  gl::HeadlessContext context;
  EXPECT_FALSE(context.renderer().empty());
  EXPECT_EQ(context.version().rfind("4.", 0), 0u) << context.version();
}

}  // namespace
}  // namespace funcvol

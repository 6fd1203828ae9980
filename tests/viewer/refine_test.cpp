// BandedRefine: the full picture drawn band by band (scissored draw() calls spread over frames)
// is the very picture one draw() makes, bit for bit, for ray casting and slicing — the
// assumption refine.h rests on (each pixel depends only on its own ray; the renderer keeps the
// caller's scissor box). Runs on whatever EGL gives (Mesa's llvmpipe here).
#ifdef FUNCVOL_HAVE_VIEWER
#include "refine.h"

#include <gtest/gtest.h>

#include <random>

#include "funcvol/render/gl/gl_api.h"
#include "funcvol/render/gl/gl_context.h"
#include "funcvol/render/step_field.h"

namespace funcvol::viewer {
namespace {

Sequence sequence() {
  Sequence s;
  s.info.world_bounds.expand({0, 0, 0});
  s.info.world_bounds.expand({1, 1, 1});
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.2f, 0.8f), sigma(0.05f, 0.15f);
  Frame f;
  for (int i = 0; i < 30; ++i)
    f.functions.push_back({u(rng), {u(rng), u(rng), u(rng)}, {sigma(rng), sigma(rng), sigma(rng)}});
  s.frames = {f};
  return s;
}

std::vector<float> texels(unsigned texture, int width, int height) {
  std::vector<float> rgba(std::size_t(width) * height * 4);
  glGetTextureImage(texture, 0, GL_RGBA, GL_FLOAT, GLsizei(rgba.size() * sizeof(float)),
                    rgba.data());
  return rgba;
}

TEST(BandedRefine, BandsAddUpToExactlyOneWholeDrawing) {
  gl::HeadlessContext context;
  const Sequence s = sequence();
  StepFieldBuilder builder;
  const StepField step = builder.build(s, 0);
  Scene scene;
  scene.camera = Camera::framing(s.info.world_bounds, 40, 25);
  scene.transfer_function = TransferFunction::preset("viridis", 0, 1.5);
  gl::GlRenderer renderer;
  renderer.upload(step.field);
  for (RenderMethod method : {RenderMethod::RayCast, RenderMethod::Slice}) {
    RenderOptions options;
    options.width = 50;
    options.height = 37;  // not a multiple of any band height
    options.samples = 48;
    options.method = method;
    renderer.draw(scene, options);
    const std::vector<float> whole = texels(renderer.colour_texture(), 50, 37);
    // Something else in the texture first, as when a reduced picture was there.
    RenderOptions other = options;
    other.samples = 7;
    renderer.draw(scene, other);
    BandedRefine refine;
    refine.start(options, -1);
    int calls = 0;
    while (!refine.step(renderer, scene, /*budget=*/0.0)) ++calls;
    EXPECT_GT(calls, 3) << "a zero budget must still draw, one small band per call";
    EXPECT_FALSE(refine.active());
    EXPECT_DOUBLE_EQ(refine.progress(), 1.0);
    EXPECT_EQ(texels(renderer.colour_texture(), 50, 37), whole) << to_string(method);
    GLboolean scissor = GL_TRUE;
    glGetBooleanv(GL_SCISSOR_TEST, &scissor);
    EXPECT_FALSE(scissor);  // left as found
  }
}

}  // namespace
}  // namespace funcvol::viewer
#endif

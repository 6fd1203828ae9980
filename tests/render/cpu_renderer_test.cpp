// The CPU renderer against analytic expectations and an independent ray integrator.
#include "funcvol/render/cpu/cpu_renderer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "funcvol/core/error.h"
#include "funcvol/render/step_field.h"
#include "render/render_test_support.h"

namespace funcvol {
namespace {

using testing::unit_cube;

// One isotropic Gaussian at the centre of the unit cube (world = unit), seen along −x.
struct OneGaussian {
  Gaussian g{1.0f, {0.5f, 0.5f, 0.5f}, {0.12f, 0.12f, 0.12f}};
  Scene scene;
  RenderField field;
  OneGaussian() {
    FieldSetup setup;
    setup.box = unit_cube();
    field = RenderField::global(std::span(&g, 1), setup);
    scene.camera = Camera::framing(unit_cube(), 0, 0);
    const ColourPoint colour[] = {{0, {0, 0, 0}}, {1, {1, 1, 1}}};
    const OpacityPoint opacity[] = {{0, 0}, {1, 0.2}};
    scene.transfer_function = TransferFunction("ramp", colour, opacity, 0, 1);
    scene.background = {0, 0, 0};
  }
};

TEST(CpuRenderer, SingleGaussianIsSymmetricAndBrightestThroughItsCentre) {
  const OneGaussian s;
  for (RenderMethod method : {RenderMethod::RayCast, RenderMethod::Slice}) {
    RenderOptions o;
    o.width = o.height = 65;  // odd: pixel 32 is the image centre
    o.samples = 200;
    o.method = method;
    const Image img = render_cpu(s.scene, s.field, o);
    const float centre = img.at(32, 32).r;
    EXPECT_GT(centre, 0.2f) << to_string(method);
    for (int y = 0; y < 65; ++y)
      for (int x = 0; x < 65; ++x) {
        const float v = img.at(x, y).r;
        // The view along −x of a sphere is symmetric under both mirrors and under the swap of
        // the image axes (a quarter turn about the view axis).
        EXPECT_NEAR(v, img.at(64 - x, y).r, 2e-3) << x << "," << y;
        EXPECT_NEAR(v, img.at(x, 64 - y).r, 2e-3) << x << "," << y;
        EXPECT_NEAR(v, img.at(y, x).r, 2e-3) << x << "," << y;
        if (x != 32 || y != 32) {
          EXPECT_LT(v, centre) << x << "," << y;
        }
      }
    // Brightness falls off with the distance from the centre along a row.
    for (int x = 33; x < 64; ++x) EXPECT_LE(img.at(x, 32).r, img.at(x - 1, 32).r + 1e-6f);
    EXPECT_FLOAT_EQ(img.at(0, 0).r, 0);  // the corner ray misses the box: background
  }
}

TEST(CpuRenderer, RayCastingEqualsAReferenceIntegratorWrittenFromTheDefinitions) {
  const OneGaussian s;
  RenderOptions o;
  o.width = o.height = 33;
  o.samples = 97;             // not 256: the opacity correction is exercised
  o.termination_opacity = 2;  // no early termination in the reference either
  const Image img = render_cpu(s.scene, s.field, o);
  for (int y = 0; y < 33; y += 4)
    for (int x = 0; x < 33; x += 4) {
      const Rgb ref = testing::reference_pixel(s.scene.camera, x, y, 33, unit_cube(), {s.g}, 0, 1,
                                               s.scene.transfer_function, 97, s.scene.background);
      // Float samples, a table of τ at the fixed ratio (interpolated in α', not in α): 1e-3.
      EXPECT_NEAR(img.at(x, y).r, ref.r, 1e-3) << x << "," << y;
      EXPECT_NEAR(img.at(x, y).g, ref.g, 1e-3) << x << "," << y;
    }
}

TEST(CpuRenderer, OpacityCorrectionMakesThePictureIndependentOfTheSampleCount) {
  const OneGaussian s;
  RenderOptions coarse, fine;
  coarse.width = coarse.height = fine.width = fine.height = 48;
  coarse.samples = 128;
  fine.samples = 512;
  const Image a = render_cpu(s.scene, s.field, coarse), b = render_cpu(s.scene, s.field, fine);
  // Without the correction the 512-sample image would be about 4× as opaque (≈ 12 dB).
  EXPECT_GT(psnr(a, b), 40.0);
}

TEST(CpuRenderer, SlicingAndRayCastingAgreeOnTheSameScene) {
  const OneGaussian s;
  RenderOptions ray, slice;
  ray.width = ray.height = slice.width = slice.height = 48;
  slice.method = RenderMethod::Slice;
  const Image a = render_cpu(s.scene, s.field, ray), b = render_cpu(s.scene, s.field, slice);
  EXPECT_GT(psnr(a, b), 40.0);           // the same integral, sampled on shells vs planes
  EXPECT_GT(max_difference(a, b), 0.0);  // …but not the same samples
}

TEST(CpuRenderer, TheImageDoesNotDependOnTheThreadCount) {
  FieldSetup setup;
  setup.box = unit_cube();
  setup.base.offset = -0.1;
  const auto gs = testing::random_gaussians(60, 5);
  const RenderField field = RenderField::global(gs, setup);
  Scene scene;
  scene.camera = Camera::framing(unit_cube(), 40, 25);
  scene.transfer_function = TransferFunction::preset("cool-warm", -0.2, 1.0);
  for (RenderMethod m : {RenderMethod::RayCast, RenderMethod::Slice}) {
    RenderOptions one, two;
    one.width = one.height = two.width = two.height = 40;
    one.method = two.method = m;
    one.threads = 1;
    two.threads = 2;
    EXPECT_EQ(max_difference(render_cpu(scene, field, one), render_cpu(scene, field, two)), 0.0);
  }
}

TEST(CpuRenderer, EarlyTerminationStopsOpaqueRaysAndChangesLittle) {
  OneGaussian s;
  const OpacityPoint opaque[] = {{0, 0}, {0.05, 0.6}, {1, 0.9}};
  const ColourPoint colour[] = {{0, {1, 0.5, 0}}, {1, {1, 1, 1}}};
  s.scene.transfer_function = TransferFunction("opaque", colour, opaque, 0, 1);
  RenderOptions early, full;
  early.width = early.height = full.width = full.height = 32;
  full.termination_opacity = 2;
  RenderStats se, sf;
  const Image a = render_cpu(s.scene, s.field, early, &se);
  const Image b = render_cpu(s.scene, s.field, full, &sf);
  EXPECT_GT(se.terminated, 0u);
  EXPECT_EQ(sf.terminated, 0u);
  EXPECT_LT(se.samples, sf.samples);
  EXPECT_LT(max_difference(a, b), 0.011);  // what is left after α ≥ 0.99 is at most 1 %
}

TEST(CpuRenderer, OptionsAreValidated) {
  const OneGaussian s;
  RenderOptions o;
  o.samples = 0;
  EXPECT_THROW(render_cpu(s.scene, s.field, o), Error);
  o = {};
  o.width = 0;
  EXPECT_THROW(render_cpu(s.scene, s.field, o), Error);
  o = {};
  o.termination_opacity = 0;
  EXPECT_THROW(render_cpu(s.scene, s.field, o), Error);
  EXPECT_EQ(parse_render_method("slice"), RenderMethod::Slice);
  EXPECT_THROW(parse_render_method("splat"), Error);
}

// Axis weights (encode --axis-scale): the same functions on a world stretched 100× along z,
// with z weighted by 0.01, are the same unit field; cameras frame the weighted (view) box, so
// the picture is the unstretched one — through the I-frame and through the P-frame cache,
// whose grid spacing is weighted too.
TEST(CpuRenderer, WeightedAxesDrawTheUnweightedPictureOfTheSameUnitField) {
  const Sequence plain = testing::synthetic_sequence(20, 2, 3, 3);
  Sequence stretched = plain;
  Domain& d = stretched.info.domain;
  d.axis_scale = {1, 1, 0.01};
  d.origin.z *= 100;
  stretched.info.world_bounds.lo.z *= 100;
  stretched.info.world_bounds.hi.z *= 100;
  stretched.info.grids[0].origin.z *= 100;
  stretched.info.grids[0].spacing.z *= 100;
  const Box3 view = d.view_box(stretched.info.world_bounds);
  EXPECT_NEAR(view.lo.z, plain.info.world_bounds.lo.z, 1e-12);
  EXPECT_NEAR(view.hi.z, plain.info.world_bounds.hi.z, 1e-12);
  for (std::size_t t : {std::size_t(0), std::size_t(2)}) {
    StepFieldBuilder a, b;
    const StepField fa = a.build(plain, t), fb = b.build(stretched, t);
    for (RenderMethod m : {RenderMethod::RayCast, RenderMethod::Slice}) {
      Scene sa, sb;
      sa.camera = Camera::framing(plain.info.world_bounds, 30, 20);
      sb.camera = Camera::framing(view, 30, 20);
      sa.transfer_function = sb.transfer_function = TransferFunction::preset("cool-warm", 1, 6);
      RenderOptions o;
      o.width = o.height = 40;
      o.method = m;
      const Image ia = render_cpu(sa, fa.field, o), ib = render_cpu(sb, fb.field, o);
      EXPECT_LT(max_difference(ia, ib), 1e-4) << "step " << t;
      EXPECT_GT(max_difference(ia, Image(40, 40)), 0.1);  // the picture shows something
    }
  }
}

// A thin slab (a 3-D Bénard cell: 1 × 1 × 0.04) of a constant field seen at a slant: with every
// ray sampled at the same distances from the eye, the number of samples inside the slab jumps
// in bands, so a pixel's error against a 4096-sample rendering is its neighbour's (measured, ray
// casting: correlation 0.68); with the per-pixel jitter the error is noise, uncorrelated between
// neighbours (0.015), of no larger size. Slicing's planes likewise.
TEST(CpuRenderer, JitterTurnsThinSlabBandsIntoNoise) {
  Box3 slab;
  slab.expand({0, 0, 0});
  slab.expand({1, 1, 0.04});
  FieldSetup setup;
  setup.box = slab;
  setup.base.offset = 0.5;
  const RenderField field = RenderField::global({}, setup);
  Scene scene;
  scene.camera = Camera::framing(slab, 20, 35);
  const ColourPoint colour[] = {{0, {1, 1, 1}}, {1, {1, 1, 1}}};
  const OpacityPoint opacity[] = {{0, 0.05}, {1, 0.05}};
  scene.transfer_function = TransferFunction("flat", colour, opacity, 0, 1);
  scene.background = {0, 0, 0};
  for (RenderMethod method : {RenderMethod::RayCast, RenderMethod::Slice}) {
    SCOPED_TRACE(to_string(method));
    RenderOptions o;
    o.width = o.height = 96;
    o.method = method;
    o.samples = 4096;
    o.jitter = false;
    const Image truth = render_cpu(scene, field, o);
    o.samples = 48;
    const Image banded = render_cpu(scene, field, o);
    o.jitter = true;
    const Image jittered = render_cpu(scene, field, o);
    // Over the slab's pixels: the error's RMS and its correlation with the next pixel's.
    struct Stats {
      double rms, neighbour;
    };
    auto stats = [&](const Image& img) {
      double sxy = 0, sxx = 0;
      int n = 0;
      for (int y = 0; y < 96; ++y)
        for (int x = 0; x + 1 < 96; ++x) {
          if (truth.at(x, y).r < 0.05f || truth.at(x + 1, y).r < 0.05f) continue;  // off the slab
          const double a = img.at(x, y).r - truth.at(x, y).r;
          const double b = img.at(x + 1, y).r - truth.at(x + 1, y).r;
          sxy += a * b;
          sxx += a * a;
          ++n;
        }
      EXPECT_GT(n, 500);
      return Stats{std::sqrt(sxx / n), sxy / sxx};
    };
    const Stats b = stats(banded), j = stats(jittered);
    EXPECT_GT(b.rms, 0.01) << "no bands to remove: the test would not see them";
    EXPECT_GT(b.neighbour, 0.5);
    EXPECT_LT(std::abs(j.neighbour), 0.1) << "banded " << b.neighbour;
    EXPECT_LT(j.rms, 1.2 * b.rms);
  }
}

}  // namespace
}  // namespace funcvol

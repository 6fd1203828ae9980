// Hierarchical rendering (BSP tree, octree) against global rendering of the same functions, and
// empty-space skipping against no skipping: the same pictures.
#include <gtest/gtest.h>

#include "funcvol/render/cpu/cpu_renderer.h"
#include "funcvol/render/pframe_cache.h"
#include "funcvol/spatial/hierarchy.h"
#include "render/render_test_support.h"

namespace funcvol {
namespace {

using testing::unit_cube;

struct Fixture {
  std::vector<Gaussian> functions = testing::random_gaussians(120, 21, 0.02f, 0.07f);
  Scene scene;
  Fixture() {
    scene.camera = Camera::framing(unit_cube(), 35, 25);
    // Transparent below 20 % of the range: much of the cube is empty space to skip.
    scene.transfer_function = TransferFunction::preset("viridis", 0, 2);
  }
  RenderField global(FieldBase base = {}) const {
    FieldSetup setup;
    setup.box = unit_cube();
    setup.scale = 0.8;
    setup.base = std::move(base);
    return RenderField::global(functions, setup);
  }
  RenderField hierarchical(HierarchyType type, FieldBase base = {}) const {
    HierarchyOptions h;
    h.type = type;
    h.max_per_cell = 8;
    FieldSetup setup;
    setup.box = unit_cube();
    setup.scale = 0.8;
    setup.base = std::move(base);
    return RenderField::hierarchical(Hierarchy(functions, unit_cube(), h), setup);
  }
};

RenderOptions small(RenderMethod method) {
  RenderOptions o;
  o.width = o.height = 64;
  o.samples = 160;
  o.method = method;
  return o;
}

// Samples are summed over the leaf's list in function order — the same floats the global sum
// adds, minus exact zeros — so the pictures agree to float rounding (stated tolerance 1e-5).
TEST(HierarchicalRender, BspAndOctreeEqualGlobalRenderingPixelForPixel) {
  const Fixture f;
  const RenderField global = f.global();
  for (RenderMethod m : {RenderMethod::RayCast, RenderMethod::Slice}) {
    RenderStats sg;
    const Image g = render_cpu(f.scene, global, small(m), &sg);
    for (HierarchyType type : {HierarchyType::Bsp, HierarchyType::Octree}) {
      RenderStats sh;
      const Image h = render_cpu(f.scene, f.hierarchical(type), small(m), &sh);
      EXPECT_LE(max_difference(g, h), 1e-5) << to_string(m) << " " << to_string(type);
      EXPECT_GT(sh.skipped, 0u) << "nothing skipped: the test would not test skipping";
      EXPECT_LT(sh.support_tests, sg.support_tests / 10);
    }
  }
}

TEST(HierarchicalRender, SkippingEmptySpaceChangesNoPixel) {
  // Also with oriented functions, whose bound over a voxel uses A's smallest eigenvalue.
  for (bool rotated : {false, true}) {
    Fixture f;
    if (rotated) testing::rotate_some(f.functions, 8);
    const RenderField field = f.hierarchical(HierarchyType::Bsp);
    for (RenderMethod m : {RenderMethod::RayCast, RenderMethod::Slice}) {
      RenderOptions skip = small(m), all = small(m);
      all.skip_empty = false;
      RenderStats ss, sa;
      const Image a = render_cpu(f.scene, field, skip, &ss),
                  b = render_cpu(f.scene, field, all, &sa);
      EXPECT_EQ(max_difference(a, b), 0.0) << to_string(m);
      EXPECT_GT(ss.skipped, sa.samples / 10) << to_string(m);
      // Every sample position is either evaluated or passed over, and the same rays end early.
      EXPECT_EQ(ss.samples + ss.skipped, sa.samples) << to_string(m);
      EXPECT_EQ(sa.skipped, 0u);
    }
  }
}

// Over a cached grid (a P-frame): skipped voxels use the cache's range, culled samples the
// cached value itself; global rendering over the same grid is the reference.
TEST(HierarchicalRender, OverACachedGridEqualsGlobalRenderingAndCullsSamples) {
  const Fixture f;
  auto grid = std::make_shared<ValueGrid>();
  grid->dims = {17, 17, 17};
  grid->spacing = {1.0 / 16, 1.0 / 16, 1.0 / 16};
  grid->values.resize(grid->size());
  for (int k = 0; k < 17; ++k)
    for (int j = 0; j < 17; ++j)
      for (int i = 0; i < 17; ++i) {
        const Vec3 p = grid->position(i, j, k);
        grid->values[grid->index(i, j, k)] =
            float(0.8 * std::exp(-8 * dot(p - Vec3{0.3, 0.6, 0.5}, p - Vec3{0.3, 0.6, 0.5})) - 0.3);
      }
  FieldBase base;
  base.grid = grid;
  const RenderField global = f.global(base), bsp = f.hierarchical(HierarchyType::Bsp, base);
  for (RenderMethod m : {RenderMethod::RayCast, RenderMethod::Slice}) {
    RenderStats sh;
    const Image g = render_cpu(f.scene, global, small(m));
    const Image h = render_cpu(f.scene, bsp, small(m), &sh);
    EXPECT_LE(max_difference(g, h), 1e-5) << to_string(m);
    EXPECT_GT(sh.culled, 0u) << to_string(m);
  }
}

TEST(HierarchicalRender, FieldValuesEqualTheTruncatedSum) {
  Fixture f;
  testing::rotate_some(f.functions, 5);  // oriented functions too: the quadratic form
  const RenderField global = f.global(), bsp = f.hierarchical(HierarchyType::Bsp);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0, 1);
  for (int i = 0; i < 3000; ++i) {
    const float x = u(rng), y = u(rng), z = u(rng);
    const double exact = 0.8 * evaluate_sum(f.functions, {x, y, z});
    EXPECT_NEAR(global.value(x, y, z), exact, 1e-5) << i;
    EXPECT_EQ(bsp.value(x, y, z), global.value(x, y, z)) << i;
  }
}

}  // namespace
}  // namespace funcvol

namespace funcvol {
namespace {

// The voxel ranges empty-space skipping relies on hold every value inside each voxel, for thin
// rotated functions too (whose bound is the quadratic form's minimum over the voxel, from a
// tangent plane of the convex form): dense samples of every voxel, against voxel_ranges().
TEST(HierarchicalRender, VoxelRangesHoldEveryValueWithRotatedFunctions) {
  std::vector<Gaussian> functions = testing::random_gaussians(60, 31, 0.01f, 0.12f);
  testing::rotate_some(functions, 12);
  FieldSetup setup;
  setup.box = testing::unit_cube();
  setup.scale = 0.8;
  HierarchyOptions h;
  h.max_per_cell = 8;
  const RenderField field = RenderField::hierarchical(Hierarchy(functions, setup.box, h), setup);
  const int n = field.index_size();
  const auto& lo = field.voxel_origin();
  const auto& size = field.voxel_size();
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> u(0, 1);
  std::size_t tight = 0;
  for (int v = 0; v < n * n * n; ++v) {
    const int vx = v % n, vy = (v / n) % n, vz = v / (n * n);
    const auto range = field.voxel_ranges()[std::size_t(v)];
    for (int s = 0; s < 40; ++s) {
      const float x = lo[0] + (float(vx) + u(rng)) * size[0],
                  y = lo[1] + (float(vy) + u(rng)) * size[1],
                  z = lo[2] + (float(vz) + u(rng)) * size[2];
      const float value = field.value(x, y, z);
      ASSERT_GE(value, range[0]) << "voxel " << v;
      ASSERT_LE(value, range[1]) << "voxel " << v;
    }
    tight += range[1] - range[0] < 0.05f;
  }
  // Not a vacuous bound: most voxels of this sparse field get a narrow range.
  EXPECT_GT(tight, std::size_t(n * n * n) / 4);
}

}  // namespace
}  // namespace funcvol

#include "funcvol/spatial/hierarchy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "funcvol/core/error.h"

namespace funcvol {
namespace {

std::vector<Gaussian> random_functions(int count, unsigned seed, float smin = 0.01f,
                                       float smax = 0.2f, bool rotated = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1), s(smin, smax), w(-1, 1);
  std::normal_distribution<double> n;
  std::vector<Gaussian> gs;
  for (int i = 0; i < count; ++i) {
    gs.push_back({w(rng), {u(rng), u(rng), u(rng)}, {s(rng), s(rng), s(rng)}});
    if (rotated && i % 3 != 0) {  // two of three rotated, the rest axis-aligned
      double q[4] = {n(rng), n(rng), n(rng), n(rng)};
      const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      gs.back().rotation = {float(q[0] / len), float(q[1] / len), float(q[2] / len),
                            float(q[3] / len)};
    }
  }
  return gs;
}

const Box3 kUnit{{0, 0, 0}, {1, 1, 1}};

HierarchyOptions options(HierarchyType type, int max_per_cell, int max_level) {
  HierarchyOptions o;
  o.type = type;
  o.max_per_cell = max_per_cell;
  o.max_level = max_level;
  return o;
}

class BothTypes : public ::testing::TestWithParam<HierarchyType> {};
INSTANTIATE_TEST_SUITE_P(Hierarchy, BothTypes,
                         ::testing::Values(HierarchyType::Bsp, HierarchyType::Octree),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST_P(BothTypes, EvaluationEqualsBruteForceOnRandomAndFacePoints) {
  const auto gs = random_functions(400, 11);
  const Hierarchy h(gs, kUnit, options(GetParam(), 8, 5));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> p(-0.3, 1.3);
  std::uniform_int_distribution<int> plane(0, 32);
  for (int i = 0; i < 20000; ++i) {
    Vec3 x{p(rng), p(rng), p(rng)};
    // Every fourth point sits on a possible split plane of the 2^5 index grid.
    if (i % 4 == 0) {
      x[i % 3] = h.bounds().lo[i % 3] + plane(rng) * h.bounds().extent()[i % 3] / 32;
    }
    ASSERT_EQ(h.evaluate(x), evaluate_sum(gs, x, 1e-3)) << i;  // same order: bit-identical
  }
}

TEST_P(BothTypes, RotatedFunctionsEvaluateAsBruteForce) {
  const auto gs = random_functions(300, 13, 0.01f, 0.2f, true);
  const Hierarchy h(gs, kUnit, options(GetParam(), 8, 5));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> p(-0.3, 1.3);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 x{p(rng), p(rng), p(rng)};
    ASSERT_EQ(h.evaluate(x), evaluate_sum(gs, x, 1e-3)) << i;
  }
}

TEST_P(BothTypes, EveryFunctionIsListedInEveryLeafItsSupportOverlaps) {
  const auto gs = random_functions(300, 5);
  const Hierarchy h(gs, kUnit, options(GetParam(), 6, 4));
  for (std::size_t c = 0; c < h.cells().size(); ++c) {
    const auto ids = h.cell_functions(c);
    ASSERT_TRUE(std::is_sorted(ids.begin(), ids.end()));
    Box3 grown = h.cells()[c].box;
    for (int a = 0; a < 3; ++a) grown.lo[a] -= 1e-6, grown.hi[a] += 1e-6;
    for (std::uint32_t j = 0; j < gs.size(); ++j) {
      const Box3 s = gs[j].support(1e-3);
      const bool listed = std::binary_search(ids.begin(), ids.end(), j);
      if (s.overlaps(h.cells()[c].box)) {
        EXPECT_TRUE(listed) << "cell " << c << " function " << j;
      }
      if (listed) {
        EXPECT_TRUE(s.overlaps(grown)) << "cell " << c << " lists far function " << j;
      }
    }
  }
}

TEST_P(BothTypes, LeavesTileTheBoundsAndStopByTheRules) {
  const auto gs = random_functions(500, 9);
  const int max_per_cell = 10, max_level = 4;
  const Hierarchy h(gs, kUnit, options(GetParam(), max_per_cell, max_level));
  double volume = 0;
  for (std::size_t c = 0; c < h.cells().size(); ++c) {
    const HierarchyCell& cell = h.cells()[c];
    const Vec3 e = cell.box.extent();
    volume += e.x * e.y * e.z;
    EXPECT_EQ(h.cell_at(cell.box.centre()), int(c));
    const bool at_limit = GetParam() == HierarchyType::Octree
                              ? cell.level[0] == max_level
                              : cell.level[0] == max_level && cell.level[1] == max_level &&
                                    cell.level[2] == max_level;
    // A cell may also stop where splitting it parts none of its functions (kMaxFutileSplits
    // in a row): then every function it lists reaches across its centre plane(s).
    bool parts_nothing = true;
    for (std::uint32_t j : h.cell_functions(c))
      for (int a = 0; a < 3; ++a) {
        const double mid = 0.5 * (cell.box.lo[a] + cell.box.hi[a]);
        if (GetParam() == HierarchyType::Bsp && cell.level[a] == max_level) continue;
        parts_nothing = parts_nothing && h.supports()[j].lo[a] <= mid + 1e-9 &&
                        h.supports()[j].hi[a] >= mid - 1e-9;
      }
    EXPECT_TRUE(cell.count <= std::uint32_t(max_per_cell) || at_limit || parts_nothing) << c;
    if (GetParam() == HierarchyType::Octree) {
      EXPECT_TRUE(cell.level[0] == cell.level[1] && cell.level[1] == cell.level[2]);
    }
  }
  const Vec3 b = h.bounds().extent();
  EXPECT_NEAR(volume, b.x * b.y * b.z, 1e-12);
  EXPECT_EQ(h.cell_at({2, 2, 2}), -1);
  EXPECT_EQ(h.evaluate({2, 2, 2}), 0.0);
}

TEST_P(BothTypes, LatticeEqualsPointEvaluation) {
  const auto gs = random_functions(200, 21);
  const Hierarchy h(gs, kUnit, options(GetParam(), 16, 5));
  std::array<std::vector<double>, 3> axes;
  const std::array<int, 3> dims{25, 27, 17};
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < dims[a]; ++i) axes[a].push_back(-0.1 + i * (1.3 / (dims[a] - 1)));
  axes[1][3] = 0.5;                              // a coordinate on the root's split plane
  std::reverse(axes[2].begin(), axes[2].end());  // a decreasing axis works too
  const auto values = h.evaluate_lattice(axes);
  ASSERT_EQ(values.size(), std::size_t(25 * 27 * 17));
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const Vec3 x{axes[0][i], axes[1][j], axes[2][k]};
        ASSERT_EQ(values[i + 25 * (j + 27 * k)], evaluate_sum(gs, x, 1e-3)) << i << " " << j;
      }
}

// Support half-width r along every axis for λ = 1 and cutoff 0.001: r = σ √(2 ln 1000).
Gaussian box_function(Vec3 centre, Vec3 radius) {
  const double k = std::sqrt(2 * std::log(1000.0));
  return {1.0f, to_float(centre), to_float((1 / k) * radius)};
}

// The situation of paper Fig. 4 in 3D, M_max = 3: four small functions in four different
// sub-octants of the (0,0,0) octant and one large function filling the x > 0.5 half's middle.
// Counted by hand — octree: the root's 8 octants (4 of them hold the big one), then the crowded
// octant's 8 (4 hold one small each): 15 cells, 8 stored. BSP: x (5 after the split, y and z
// give 6), then the crowded half x < 0.5 again along x (x, y and z all leave 4, but y and z
// leave all 4 on one side, x two on each): 3 cells, 5 stored.
TEST(Hierarchy, BspStoresFewerFunctionsThanOctreeOnFigure4Situation) {
  const Vec3 small{0.05, 0.05, 0.05};
  const std::vector<Gaussian> gs{
      box_function({0.125, 0.125, 0.125}, small), box_function({0.375, 0.125, 0.125}, small),
      box_function({0.125, 0.375, 0.125}, small), box_function({0.375, 0.375, 0.375}, small),
      box_function({0.75, 0.5, 0.5}, {0.15, 0.4, 0.4})};
  const Hierarchy octree(gs, kUnit, options(HierarchyType::Octree, 3, 4));
  const Hierarchy bsp(gs, kUnit, options(HierarchyType::Bsp, 3, 4));
  EXPECT_EQ(octree.stats().cells, 15u);
  EXPECT_EQ(octree.stats().functions_stored, 8u);
  EXPECT_EQ(bsp.stats().cells, 3u);
  EXPECT_EQ(bsp.stats().functions_stored, 5u);
  EXPECT_EQ(bsp.cells()[0].level, (std::array<std::uint8_t, 3>{2, 0, 0}));
  EXPECT_EQ(bsp.stats().max_per_cell, 2u);
  // The index grid is as fine as the deepest leaf: 2 splits → 4 voxels per side, not 2^L_max.
  EXPECT_EQ(bsp.index_size(), 4);
  EXPECT_EQ(octree.index_size(), 4);
  EXPECT_EQ(bsp.index_grid().size(), 64u);
  EXPECT_LE(bsp.stats().functions_stored, octree.stats().functions_stored);
}

// Table 2's texture bytes (paper Fig. 6), checked where the layout has a closed form: every list
// in one row when the width holds them all; one texel per row at width 1 (each list its own rows);
// in between, at least ⌈stored / width⌉ rows and at most one row more per list.
void expect_texture_bytes(const Hierarchy& h, bool rotated) {
  const HierarchyStats s = h.stats();
  const std::uint64_t stored = std::max<std::uint64_t>(s.functions_stored, 1);
  const std::uint64_t textures = rotated ? 3 : 2;
  const std::uint64_t n = std::uint64_t(h.index_size());
  const std::uint64_t index = n * n * n * 16;
  EXPECT_EQ(h.stats(int(stored) + 5).texture_bytes, textures * stored * 16 + index);
  EXPECT_EQ(h.stats(1).texture_bytes, textures * stored * 16 + index);
  for (int width : {7, 64}) {
    const std::uint64_t w = std::min<std::uint64_t>(std::uint64_t(width), stored);
    const std::uint64_t bytes = h.stats(width).texture_bytes - index;
    ASSERT_EQ(bytes % (textures * w * 16), 0u) << "width " << width;
    const std::uint64_t rows = bytes / (textures * w * 16);
    EXPECT_GE(rows, (stored + w - 1) / w) << "width " << width;
    EXPECT_LE(rows, (stored + w - 1) / w + s.cells) << "width " << width;
  }
}

TEST_P(BothTypes, TextureBytesFollowTheFigure6Layout) {
  const auto gs = random_functions(300, 17);
  const Hierarchy h(gs, kUnit, options(GetParam(), 12, 3));
  expect_texture_bytes(h, false);
  // Rotated functions: a third texture with the quaternions, counted in the texture bytes.
  const auto rotated = random_functions(300, 17, 0.01f, 0.2f, true);
  const Hierarchy hr(rotated, kUnit, options(GetParam(), 12, 3));
  expect_texture_bytes(hr, true);
}

TEST(Hierarchy, EmptyAndDegenerateInputs) {
  const Hierarchy none({}, Box3{}, {});
  EXPECT_EQ(none.stats().cells, 1u);
  EXPECT_EQ(none.evaluate({0.5, 0.5, 0.5}), 0.0);
  expect_texture_bytes(none, false);
  // λ below the cutoff: no support, never listed.
  const std::vector<Gaussian> tiny{{1e-4f, {0.5f, 0.5f, 0.5f}, {0.1f, 0.1f, 0.1f}}};
  const Hierarchy h(tiny, kUnit, {});
  EXPECT_EQ(h.stats().functions, 0u);
  EXPECT_EQ(h.stats().functions_stored, 0u);
}

// Functions that share one point never part, however often their cell is split: the tree must
// stop splitting them instead of doubling their lists at every level (5,000 duplicates used to
// take ~1 MB each). At the unit cube's centre they straddle every centre plane.
TEST_P(BothTypes, CoLocatedFunctionsKeepTheTreeSmall) {
  for (const Vec3 at : {Vec3{0.5, 0.5, 0.5}, Vec3{0.3, 0.7, 0.1}}) {
    const std::vector<Gaussian> same(
        200, Gaussian{1.0f, {float(at.x), float(at.y), float(at.z)}, {0.05f, 0.05f, 0.05f}});
    const Hierarchy h(same, kUnit, options(GetParam(), 32, 6));
    // At most kMaxFutileSplits (2) futile splits in a row: 2² BSP or 8² octree copies.
    EXPECT_LE(h.stats().functions_stored, 64u * same.size()) << at.x;
    EXPECT_LE(h.stats().cells, 4096u) << at.x;
    EXPECT_NEAR(h.evaluate(at), 200.0, 1e-9);
  }
}

TEST(Hierarchy, RejectsAbsurdOptions) {
  EXPECT_THROW(options(HierarchyType::Bsp, 0, 4).validate(), Error);
  EXPECT_THROW(options(HierarchyType::Bsp, 8, 11).validate(), Error);
  EXPECT_THROW(options(HierarchyType::Bsp, 8, -1).validate(), Error);
  EXPECT_THROW(parse_hierarchy_type("kd"), Error);
  EXPECT_EQ(parse_hierarchy_type("octree"), HierarchyType::Octree);
}

}  // namespace
}  // namespace funcvol

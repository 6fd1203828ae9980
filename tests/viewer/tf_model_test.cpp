// TfModel: the editor's rules — points stay ordered and in [0, 1], the curve keeps two ends,
// presets and files replace colours and opacity but keep the range — and every edit rebuilds the
// table the renderer uses.
#include "tf_model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "funcvol/core/error.h"

namespace funcvol::viewer {
namespace {

TEST(TfModel, EditsKeepThePointsOrderedAndRebuildTheTable) {
  TfModel m(TransferFunction::preset("grayscale", 10, 20));
  const auto r0 = m.revision();
  ASSERT_EQ(m.points().size(), 4u);  // default_opacity()
  // Move point 1 past point 2: it stops at point 2's position.
  const double x2 = m.points()[2].x;
  m.move_point(1, 0.95, 2.0);
  EXPECT_DOUBLE_EQ(m.points()[1].x, x2);
  EXPECT_DOUBLE_EQ(m.points()[1].alpha, 1.0);
  EXPECT_GT(m.revision(), r0);
  // The table follows: half-way up the new ramp from (0, 0) to (0.6, 1), at value 13.
  ASSERT_DOUBLE_EQ(x2, 0.6);
  EXPECT_NEAR(m.function().lookup(13).a, 0.5, 1e-3);
  const std::size_t i = m.add_point(0.1, 0.5);
  EXPECT_EQ(i, 1u);
  EXPECT_TRUE(std::is_sorted(m.points().begin(), m.points().end(),
                             [](const auto& a, const auto& b) { return a.x < b.x; }));
  while (m.points().size() > 2) m.remove_point(0);
  m.remove_point(0);
  EXPECT_EQ(m.points().size(), 2u);  // two ends stay
}

TEST(TfModel, PresetsAndFilesKeepTheRangeAndBadInputChangesNothing) {
  TfModel m(TransferFunction::preset("tornado", 0, 5));
  m.set_range(1, 3);
  m.set_preset("viridis");
  EXPECT_EQ(m.function().name(), "viridis");
  EXPECT_DOUBLE_EQ(m.function().lo(), 1);
  EXPECT_DOUBLE_EQ(m.function().hi(), 3);
  EXPECT_THROW(m.set_preset("nope"), Error);
  EXPECT_THROW(m.set_range(3, 1), Error);
  EXPECT_EQ(m.function().name(), "viridis");
  EXPECT_DOUBLE_EQ(m.function().lo(), 1);

  const auto file = std::filesystem::temp_directory_path() /
                    ("funcvol_tf_model_test_" + std::to_string(::getpid()) + ".json");
  m.move_point(3, 1.0, 0.7);
  m.save(file);
  TfModel other(TransferFunction::preset("grayscale", 1, 3));
  other.load(file);
  EXPECT_EQ(other.function().name(), "viridis");
  ASSERT_EQ(other.points().size(), m.points().size());
  EXPECT_NEAR(other.points()[3].alpha, 0.7, 1e-12);
  std::filesystem::remove(file);
  EXPECT_THROW(other.load(file), Error);
}

}  // namespace
}  // namespace funcvol::viewer

// TransferFunction: presets, interpolation, the exact transparency test, and ParaView preset files
// written by hand here.
#include "funcvol/render/transfer_function.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "funcvol/core/error.h"
#include "funcvol/render/colormap.h"

namespace funcvol {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class ParaViewPresetFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("funcvol_tf_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& text) {
    const fs::path p = dir_ / "preset.json";
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

TEST(TransferFunction, InterpolatesLinearlyBetweenControlPointsOverTheValueRange) {
  const ColourPoint colour[] = {{0, {0, 0, 1}}, {0.5, {1, 0, 0}}, {1, {1, 1, 0}}};
  const OpacityPoint opacity[] = {{0, 0}, {1, 0.8}};
  // 5 entries over [10, 20]: entry i sits at 10 + 2.5 i.
  const TransferFunction tf("t", colour, opacity, 10, 20, 5);
  const Rgba mid = tf.lookup(15);
  EXPECT_FLOAT_EQ(mid.r, 1);
  EXPECT_FLOAT_EQ(mid.g, 0);
  EXPECT_FLOAT_EQ(mid.b, 0);
  EXPECT_FLOAT_EQ(mid.a, 0.4f);
  const Rgba q = tf.lookup(11.25);  // half-way between entries 0 and 1
  EXPECT_FLOAT_EQ(q.r, 0.25f);
  EXPECT_FLOAT_EQ(q.b, 0.75f);
  EXPECT_FLOAT_EQ(q.a, 0.1f);
  EXPECT_EQ(tf.lookup(-100), tf.table().front());  // clamped at the ends
  EXPECT_EQ(tf.lookup(100), tf.table().back());
}

TEST(TransferFunction, TransparentIsExactlyWhenEveryLookupInTheRangeHasZeroOpacity) {
  const TransferFunction tf = TransferFunction::preset("viridis", 0, 2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 2.5);
  for (int i = 0; i < 2000; ++i) {
    double a = u(rng), b = a + 0.2 * u(rng) * u(rng);
    if (b < a) std::swap(a, b);
    bool any = false;
    for (int k = 0; k <= 200; ++k) any |= tf.lookup(a + (b - a) * k / 200).a > 0;
    // A claimed-transparent range never holds a visible value. (Sampling can miss a tiny visible
    // piece, so only this direction is certain; the next assertion covers the other.)
    if (tf.transparent(a, b)) {
      EXPECT_FALSE(any) << a << " " << b;
    }
  }
  EXPECT_TRUE(tf.transparent(0, 0.3));  // the ramp starts at 20 % = 0.4
  EXPECT_FALSE(tf.transparent(0.3, 0.5));
  EXPECT_FALSE(tf.transparent(1.9, 1.95));
}

TEST(TransferFunction, PresetsSpanTheirColourMapsAndUnknownNamesAreRefused) {
  for (std::string_view name : TransferFunction::preset_names()) {
    const TransferFunction tf = TransferFunction::preset(name, -1, 1);
    EXPECT_EQ(tf.name(), name);
    EXPECT_EQ(tf.table().front().a, 0);  // the lowest values are always see-through
    EXPECT_GT(tf.table().back().a, 0);
  }
  const TransferFunction viridis = TransferFunction::preset("viridis", 0, 1);
  const auto end = colour(Colormap::Viridis, 1.0);
  EXPECT_NEAR(viridis.lookup(1).r, end[0] / 255.0, 1e-6);
  EXPECT_NEAR(viridis.lookup(1).g, end[1] / 255.0, 1e-6);
  const TransferFunction gray = TransferFunction::preset("grayscale", 0, 1);
  EXPECT_NEAR(gray.lookup(0.5).r, 0.5, 1e-6);
  EXPECT_NEAR(gray.lookup(0.5).g, 0.5, 1e-6);
  try {
    TransferFunction::preset("jet", 0, 1);
    FAIL() << "accepted an unknown preset";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("jet"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("viridis"), std::string::npos);
  }
  EXPECT_THROW(TransferFunction::preset("grayscale", 1, 1), Error);
}

TEST_F(ParaViewPresetFile, ParaViewPresetIsRescaledOntoTheValueRange) {
  // As ParaView writes them: RGBPoints in the preset's own units (here −1 … 3), Points as
  // x, α, midpoint, sharpness.
  const fs::path p = write(R"([
    {"Name": "Other", "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1]},
    {"ColorSpace": "RGB", "Name": "Mine", "NanColor": [1, 1, 0],
     "RGBPoints": [-1, 0, 0, 1,   1, 0, 1, 0,   3, 1, 0, 0],
     "Points": [-1, 0, 0.5, 0,   3, 0.6, 0.5, 0]}
  ])");
  const TransferFunction tf = TransferFunction::load_paraview(p, 100, 200, "Mine");
  EXPECT_EQ(tf.name(), "Mine");
  const Rgba lo = tf.lookup(100), mid = tf.lookup(150), hi = tf.lookup(200);
  EXPECT_FLOAT_EQ(lo.b, 1);
  EXPECT_FLOAT_EQ(lo.a, 0);
  EXPECT_NEAR(mid.g, 1, 1e-2);  // x = 1 of −1…3 is half-way: green (entries 127, 128 straddle it)
  EXPECT_NEAR(mid.a, 0.3, 1e-6);
  EXPECT_FLOAT_EQ(hi.r, 1);
  EXPECT_FLOAT_EQ(hi.a, 0.6f);
  // Without a name the first preset is taken, and without "Points" the default ramp.
  const TransferFunction first = TransferFunction::load_paraview(p, 0, 1);
  EXPECT_EQ(first.name(), "Other");
  EXPECT_EQ(first.lookup(0.1).a, 0);
  EXPECT_GT(first.lookup(1).a, 0);
  EXPECT_EQ(TransferFunction::from_argument(p.string(), 0, 1).name(), "Other");
}

TEST_F(ParaViewPresetFile, BrokenFilesAreRefusedWithTheFileNamed) {
  auto message = [&](const std::string& text) -> std::string {
    const fs::path p = write(text);
    try {
      TransferFunction::load_paraview(p, 0, 1);
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(p.string()), std::string::npos) << m;
      return m;
    }
    ADD_FAILURE() << "accepted: " << text;
    return {};
  };
  EXPECT_NE(message("[{\"Name\": \"x\", \"RGBPoints\": [0, 0, 0").find("JSON"), std::string::npos);
  EXPECT_NE(message("[{\"Name\": \"x\"}]").find("RGBPoints"), std::string::npos);
  EXPECT_NE(message("[{\"RGBPoints\": [0, 0, 0, 0, 1, 1, 1]}]").find("4-tuples"),
            std::string::npos);
  EXPECT_NE(message("[{\"RGBPoints\": [1, 0, 0, 0, 0, 1, 1, 1]}]").find("decrease"),
            std::string::npos);
  EXPECT_NE(message("[{\"RGBPoints\": [0, 0, 0, 2, 1, 1, 1, 1]}]").find("outside"),
            std::string::npos);
  EXPECT_NE(message("[{\"RGBPoints\": [0, 0, 0, 0, 1, 1, 1, 1], \"Points\": [0, 1.5, 0.5, 0]}]")
                .find("opacity"),
            std::string::npos);
  EXPECT_NE(message("[{\"RGBPoints\": [0, \"a\", 0, 0]}]").find("numbers"), std::string::npos);
  EXPECT_NE(message("42").find("array"), std::string::npos);
  EXPECT_THROW(TransferFunction::load_paraview(dir_ / "missing.json", 0, 1), Error);
  const fs::path p = write("[{\"Name\": \"a\", \"RGBPoints\": [0, 0, 0, 0]}]");
  EXPECT_THROW(TransferFunction::load_paraview(p, 0, 1, "b"), Error);
}

// save_paraview → load_paraview over the same range gives the same table, for a preset whose
// colours start inside the range (tornado) and for hand-made points; the file is plain ParaView
// JSON with its positions in data values.
TEST_F(ParaViewPresetFile, SavedPresetLoadsBackToTheSameTable) {
  const ColourPoint colour[] = {{0.1, {0.2f, 0.3f, 0.4f}}, {0.7, {1, 0.5f, 0}}};
  const OpacityPoint opacity[] = {{0, 0}, {0.3, 0.05}, {0.9, 0.6}};
  for (const TransferFunction& tf :
       {TransferFunction::preset("tornado", 3, 11),
        TransferFunction("edited", colour, opacity, -2, 5)}) {
    const fs::path p = dir_ / (tf.name() + ".json");
    tf.save_paraview(p);
    const TransferFunction back = TransferFunction::load_paraview(p, tf.lo(), tf.hi());
    EXPECT_EQ(back.name(), tf.name());
    ASSERT_EQ(back.table().size(), tf.table().size());
    for (std::size_t i = 0; i < tf.table().size(); ++i) {
      const Rgba a = tf.table()[i], b = back.table()[i];
      EXPECT_NEAR(a.r, b.r, 1e-6) << tf.name() << " entry " << i;
      EXPECT_NEAR(a.g, b.g, 1e-6);
      EXPECT_NEAR(a.b, b.b, 1e-6);
      EXPECT_NEAR(a.a, b.a, 1e-6);
    }
    const std::string text = read_text(p);
    EXPECT_NE(text.find("\"RGBPoints\""), std::string::npos);
  }
  // Positions are data values: the edited function's last opacity point sits at −2 + 0.9·7.
  const fs::path p = dir_ / "edited.json";
  const std::string text = read_text(p);
  EXPECT_NE(text.find("4.3"), std::string::npos) << text;
  TransferFunction::preset("grayscale", 0, 1).save_paraview(dir_ / "g.json");
  EXPECT_THROW(TransferFunction::preset("grayscale", 0, 1).save_paraview(dir_ / "g.json", false),
               Error);
  EXPECT_THROW(TransferFunction::preset("grayscale", 0, 1).save_paraview(dir_ / "no/such/g.json"),
               Error);
}

}  // namespace
}  // namespace funcvol

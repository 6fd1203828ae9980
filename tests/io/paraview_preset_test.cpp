// io/paraview_preset: ParaView colormap-preset files written by hand here, read, rescaled, refused
// when broken, and written back.
#include "funcvol/io/paraview_preset.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "funcvol/core/error.h"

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

TEST_F(ParaViewPresetFile, ParaViewPresetIsRescaledOntoTheValueRange) {
  // As ParaView writes them: RGBPoints in the preset's own units (here −1 … 3), Points as
  // x, α, midpoint, sharpness.
  const fs::path p = write(R"([
    {"Name": "Other", "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1]},
    {"ColorSpace": "RGB", "Name": "Mine", "NanColor": [1, 1, 0],
     "RGBPoints": [-1, 0, 0, 1,   1, 0, 1, 0,   3, 1, 0, 0],
     "Points": [-1, 0, 0.5, 0,   3, 0.6, 0.5, 0]}
  ])");
  const TransferFunction tf = load_paraview_preset(p, 100, 200, "Mine");
  EXPECT_EQ(tf.name(), "Mine");
  const Rgba lo = tf.lookup(100), mid = tf.lookup(150), hi = tf.lookup(200);
  EXPECT_FLOAT_EQ(lo.b, 1);
  EXPECT_FLOAT_EQ(lo.a, 0);
  EXPECT_NEAR(mid.g, 1, 1e-2);  // x = 1 of −1…3 is half-way: green (entries 127, 128 straddle it)
  EXPECT_NEAR(mid.a, 0.3, 1e-6);
  EXPECT_FLOAT_EQ(hi.r, 1);
  EXPECT_FLOAT_EQ(hi.a, 0.6f);
  // Without a name the first preset is taken, and without "Points" the default ramp.
  const TransferFunction first = load_paraview_preset(p, 0, 1);
  EXPECT_EQ(first.name(), "Other");
  EXPECT_EQ(first.lookup(0.1).a, 0);
  EXPECT_GT(first.lookup(1).a, 0);
  EXPECT_EQ(transfer_function_from_argument(p.string(), 0, 1).name(), "Other");
}

TEST_F(ParaViewPresetFile, BrokenFilesAreRefusedWithTheFileNamed) {
  auto message = [&](const std::string& text) -> std::string {
    const fs::path p = write(text);
    try {
      load_paraview_preset(p, 0, 1);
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
  EXPECT_THROW(load_paraview_preset(dir_ / "missing.json", 0, 1), Error);
  const fs::path p = write("[{\"Name\": \"a\", \"RGBPoints\": [0, 0, 0, 0]}]");
  EXPECT_THROW(load_paraview_preset(p, 0, 1, "b"), Error);
}

// save_paraview → load_paraview over the same range gives the same table, for a preset whose
// colours start inside the range (tornado) and for hand-made points; the file is plain ParaView
// JSON with its positions in data values.
TEST_F(ParaViewPresetFile, SavedPresetLoadsBackToTheSameTable) {
  const ColourPoint colour[] = {{0.1, {0.2f, 0.3f, 0.4f}}, {0.7, {1, 0.5f, 0}}};
  const OpacityPoint opacity[] = {{0, 0}, {0.3, 0.05}, {0.9, 0.6}};
  for (const TransferFunction& tf : {TransferFunction::preset("tornado", 3, 11),
                                     TransferFunction("edited", colour, opacity, -2, 5)}) {
    const fs::path p = dir_ / (tf.name() + ".json");
    save_paraview_preset(tf, p);
    const TransferFunction back = load_paraview_preset(p, tf.lo(), tf.hi());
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
  save_paraview_preset(TransferFunction::preset("grayscale", 0, 1), dir_ / "g.json");
  EXPECT_THROW(
      save_paraview_preset(TransferFunction::preset("grayscale", 0, 1), dir_ / "g.json", false),
      Error);
  // A missing folder is made, as every writer does; one that cannot be (a file in the way) fails.
  save_paraview_preset(TransferFunction::preset("grayscale", 0, 1), dir_ / "new/sub/g.json");
  EXPECT_TRUE(fs::is_regular_file(dir_ / "new/sub/g.json"));
  EXPECT_THROW(
      save_paraview_preset(TransferFunction::preset("grayscale", 0, 1), dir_ / "g.json/sub/g.json"),
      Error);
}

}  // namespace
}  // namespace funcvol

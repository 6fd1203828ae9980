// `funcvol render` and bench/bench_render end to end, on a small encoded tornado: pictures
// are written, bad input fails with one line naming the file and leaves no output.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "cli/cli_support.h"
#include "funcvol/render/image.h"

namespace fs = std::filesystem;

namespace {

using funcvol::testing::Result;

// Frames 0 I, 1–3 P, 4 I (GOF 4) of a 16³ tornado: under ctest the one its setup test encoded
// (FUNCVOL_RENDER_CLI_DATA, tests/CMakeLists.txt; only read here), else encoded once per process
// (in a directory of the process's own).
class RenderCli : public funcvol::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    if (const char* shared = std::getenv("FUNCVOL_RENDER_CLI_DATA");
        data_.empty() && shared && fs::exists(fs::path(shared) / "t.fvol")) {
      data_ = shared;
      shared_ = true;
    }
    if (data_.empty()) {
      const fs::path dir =
          fs::temp_directory_path() / ("funcvol_RenderCli_data_" + std::to_string(::getpid()));
      fs::remove_all(dir);
      fs::create_directories(dir);
      const std::string cli = FUNCVOL_CLI;
      const std::string cmd = cli + " gen tornado --size 16 --steps 5 -o " + (dir / "t").string() +
                              " >/dev/null && " + cli + " encode " + (dir / "t").string() + " -o " +
                              (dir / "t.fvol").string() + " --normalize max --gof 4 >/dev/null";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
      data_ = dir;
    }
  }
  static void TearDownTestSuite() {
    if (!data_.empty() && !shared_) fs::remove_all(data_);
    data_.clear();
  }
  static std::string file() { return (data_ / "t.fvol").string(); }
  Result run(const std::string& args) { return run_command(std::string(FUNCVOL_CLI) + " " + args); }
  std::size_t entries() const {
    return std::size_t(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}));
  }
  // A PNG read back with libpng, as an Image.
  static funcvol::Image read_png(const std::string& path) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, path.c_str())) {
      ADD_FAILURE() << path << ": " << image.message;
      return {};
    }
    image.format = PNG_FORMAT_RGB;
    std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
    png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr);
    funcvol::Image out(int(image.width), int(image.height));
    for (std::size_t i = 0; i < out.pixels.size(); ++i)
      out.pixels[i] = {rgb[3 * i] / 255.f, rgb[3 * i + 1] / 255.f, rgb[3 * i + 2] / 255.f};
    png_image_free(&image);
    return out;
  }
  static fs::path data_;
  static bool shared_;  // data_ is the setup test's: not ours to remove
};
fs::path RenderCli::data_;
bool RenderCli::shared_ = false;

TEST_F(RenderCli, RendersAStepToAPngThatShowsTheFunnel) {
  const Result r = run("render --no-annotations " + file() +
                       " --step 2 --size 48 --samples 64 -o " + p("a.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("step 2 P"), std::string::npos) << r.out;
  const funcvol::Image img = read_png(p("a.png"));
  ASSERT_EQ(img.width, 48);
  // The corners show the background; the middle column shows the funnel (brighter).
  const funcvol::Rgb corner = img.at(0, 0), middle = img.at(24, 24);
  EXPECT_GT(middle.r + middle.g + middle.b, corner.r + corner.g + corner.b + 0.3f);
  // The BSP tree and the octree only skip functions whose support misses a sample, and sum the
  // rest in the global order: their pictures are the global one, byte for byte.
  for (const std::string method : {"slice", "raycast"}) {
    std::string global;
    for (const std::string h : {"none", "bsp", "octree"}) {
      const Result m =
          run("render --no-annotations " + file() + " --step 4 --size 24 --samples 32 --method " +
              method + " --hierarchy " + h + " -f -o " + p("b.png"));
      ASSERT_EQ(m.code, 0) << method << " " << h << ": " << m.err;
      const std::string png = funcvol::testing::slurp(p("b.png"));
      if (h == "none")
        global = png;
      else
        EXPECT_EQ(png, global) << method << " " << h << " differs from the global picture";
    }
  }
}

TEST_F(RenderCli, StepOutOfRangeFailsNamingTheFileAndWritesNothing) {
  const Result r = run("render --no-annotations " + file() + " --step 5 -o " + p("x.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(file()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("out of range"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(p("x.png")));
  EXPECT_EQ(run("render --no-annotations " + file() + " --steps 3:7 -o " + p("s_%02d.png")).code,
            1);
  EXPECT_EQ(entries(), 0u);
}

// --time at an I-frame's time draws what --step draws there, byte for byte; between steps 3 (P)
// and 4 (I) it draws a blend unlike either; outside the series' times it fails like --step.
TEST_F(RenderCli, TimeBetweenStepsDrawsTheContinuousField) {
  const std::string common = " --size 32 --samples 48 --hierarchy none -o ";
  ASSERT_EQ(run("render --no-annotations " + file() + " --step 4" + common + p("s4.png")).code, 0);
  const Result at = run("render --no-annotations " + file() + " --time 4" + common + p("t4.png"));
  ASSERT_EQ(at.code, 0) << at.err;
  EXPECT_EQ(funcvol::testing::slurp(p("t4.png")), funcvol::testing::slurp(p("s4.png")));
  ASSERT_EQ(
      run("render --no-annotations " + file() + " --step 3 --no-cache" + common + p("s3.png")).code,
      0);
  const Result half =
      run("render --no-annotations " + file() + " --time 3.5" + common + p("t35.png"));
  ASSERT_EQ(half.code, 0) << half.err;
  EXPECT_NE(half.out.find("time 3.5 (step 3 + 0.5)"), std::string::npos) << half.out;
  const std::string mid = funcvol::testing::slurp(p("t35.png"));
  EXPECT_NE(mid, funcvol::testing::slurp(p("s3.png")));
  EXPECT_NE(mid, funcvol::testing::slurp(p("s4.png")));
  const Result late = run("render --no-annotations " + file() + " --time 4.5 -o " + p("x.png"));
  EXPECT_EQ(late.code, 1);
  EXPECT_NE(late.err.find("time 4.5 is outside the series' times [0, 4]"), std::string::npos)
      << late.err;
  EXPECT_FALSE(fs::exists(p("x.png")));
  EXPECT_NE(run("render --no-annotations " + file() + " --time 1 --step 1 -o " + p("x.png")).code,
            0);
}

TEST_F(RenderCli, BadTransferFunctionFileFailsNamingItAndWritesNothing) {
  std::ofstream(p("bad.json")) << "[{\"Name\": \"broken\", \"RGBPoints\": [0, 1, 0]}]";
  const Result r = run("render --no-annotations " + file() + " --step 1 --tf " + p("bad.json") +
                       " -o " + p("x.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(p("bad.json")), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(p("x.png")));
  const Result missing = run("render --no-annotations " + file() + " --step 1 --tf " +
                             p("none.json") + " -o " + p("x.png"));
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find(p("none.json")), std::string::npos) << missing.err;
  const Result unknown =
      run("render --no-annotations " + file() + " --step 1 --tf rainbow -o " + p("x.png"));
  EXPECT_EQ(unknown.code, 1);
  EXPECT_NE(unknown.err.find("rainbow"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(p("x.png")));
}

TEST_F(RenderCli, AParaViewPresetFileIsUsed) {
  std::ofstream(p("red.json")) << R"([{"Name": "red", "RGBPoints": [0, 1, 0, 0, 1, 1, 0, 0],
                                      "Points": [0, 0, 0.5, 0, 1, 1, 0.5, 0]}])";
  const Result r =
      run("render --no-annotations " + file() + " --step 1 --size 32 --samples 64 --tf " +
          p("red.json") + " -o " + p("red.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  const funcvol::Image img = read_png(p("red.png"));
  const funcvol::Rgb c = img.at(16, 16);
  EXPECT_GT(c.r, c.g + 0.2f);  // only red is emitted
  EXPECT_GT(c.r, c.b + 0.2f);
}

#ifdef FUNCVOL_TEST_GL
// The GL backend (headless EGL: llvmpipe here) draws what the CPU reference renderer draws, as
// PNG files, for ray casting and slicing of a P-frame through the cache, early termination off
// (GL slicing blends and cannot stop). Stated bound: ≥ 75 dB in 8 bits (measured: identical for
// ray casting, 89 dB for slicing), shown to reject the GL picture of step 1 instead of 2
// (41–42 dB) and of a camera 1° off (50.5–50.6 dB).
TEST_F(RenderCli, GlBackendDrawsTheCpuPicture) {
  for (const std::string method : {"raycast", "slice"}) {
    const std::string common = " --size 64 --samples 96 --termination 2 --method " + method;
    const Result cpu = run("render --no-annotations " + file() + common +
                           " --step 2 --backend cpu -o " + p("cpu.png"));
    ASSERT_EQ(cpu.code, 0) << cpu.err;
    const std::pair<std::string, bool> gl_cases[] = {
        {" --step 2", true}, {" --step 1", false}, {" --step 2 --azimuth 31", false}};
    for (const auto& [args, right] : gl_cases) {
      const Result gl = run("render --no-annotations " + file() + common + args +
                            " --backend gl -o " + p("gl.png"));
      ASSERT_EQ(gl.code, 0) << gl.err;
      const double db = funcvol::psnr(read_png(p("cpu.png")), read_png(p("gl.png")));
      std::printf("%s%s: PSNR %.1f dB\n", method.c_str(), args.c_str(), db);
      if (right)
        EXPECT_GE(db, 75.0) << method;
      else
        EXPECT_LT(db, 75.0) << method << args;
      fs::remove(p("gl.png"));
    }
    fs::remove(p("cpu.png"));
  }
}
#endif

TEST_F(RenderCli, BadOptionsAndAnUnknownBackendFailBeforeAnyWork) {
  const Result bad =
      run("render --no-annotations " + file() + " --step 1 --backend vulkan -o " + p("x.png"));
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("--backend vulkan: unknown backend"), std::string::npos) << bad.err;
  EXPECT_EQ(
      run("render --no-annotations " + file() + " --step 1 --elevation 90 -o " + p("x.png")).code,
      1);
  EXPECT_EQ(
      run("render --no-annotations " + file() + " --step 1 --range 2 1 -o " + p("x.png")).code, 1);
  EXPECT_EQ(run("render --no-annotations " + file() + " --steps 1:2 -o " + p("nopattern.png")).code,
            1);
  EXPECT_EQ(run("render --no-annotations " + file() + " --steps 2:1 -o " + p("s_%d.png")).code, 1);
  EXPECT_EQ(run("render --no-annotations " + p("missing.fvol") + " --step 0 -o " + p("x.png")).code,
            1);
  EXPECT_EQ(
      run("render --no-annotations " + file() + " --step 1 --method splat -o " + p("x.png")).code,
      2);
  EXPECT_EQ(entries(), 0u);
}

TEST_F(RenderCli, StepsWriteNumberedImagesToAPatternOrADirectory) {
  const std::string opts = " --size 16 --samples 16 ";
  ASSERT_EQ(
      run("render --no-annotations " + file() + " --steps 1:3" + opts + "-o " + p("f_%03d.png"))
          .code,
      0);
  for (const char* f : {"f_001.png", "f_002.png", "f_003.png"}) EXPECT_TRUE(fs::exists(p(f))) << f;
  fs::create_directories(p("frames"));
  const Result d =
      run("render --no-annotations " + file() + " --steps 3:4" + opts + "-o " + p("frames"));
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_TRUE(fs::exists(p("frames/t_0003.png")));
  EXPECT_TRUE(fs::exists(p("frames/t_0004.png")));
  // A run across groups (P-frames 2–3 of the first, then I-frame 4) draws every step as a run of
  // one step would (given one colour scale: a run's default spans all its steps).
  ASSERT_EQ(run("render --no-annotations " + file() + " --steps 2:4 --range 0 0.35" + opts + "-o " +
                p("g_%d.png"))
                .code,
            0);
  ASSERT_EQ(run("render --no-annotations " + file() + " --step 2 --range 0 0.35" + opts + "-o " +
                p("one.png"))
                .code,
            0);
  EXPECT_EQ(funcvol::testing::slurp(p("g_2.png")), funcvol::testing::slurp(p("one.png")));
  // An existing image is not replaced without --force, and nothing else is written either.
  const Result again =
      run("render --no-annotations " + file() + " --steps 0:1" + opts + "-o " + p("f_%03d.png"));
  EXPECT_EQ(again.code, 1);
  EXPECT_NE(again.err.find("f_001.png"), std::string::npos) << again.err;
  EXPECT_FALSE(fs::exists(p("f_000.png")));
}

// A P-frame through the cache against the same P-frame evaluated from all its frames, on real
// encoded data. Stated bound: PSNR ≥ 40 dB with a 64-point cache (the 16³ input grid itself is
// too coarse for the residual functions, which is the paper's own caveat in §4.3).
TEST_F(RenderCli, CachedPFrameLooksLikeDirectEvaluation) {
  const std::string opts = " --size 96 --samples 128 ";
  ASSERT_EQ(run("render --no-annotations " + file() + " --step 3" + opts + "--cache-size 64 -o " +
                p("c.png"))
                .code,
            0);
  ASSERT_EQ(
      run("render --no-annotations " + file() + " --step 3" + opts + "--no-cache -o " + p("d.png"))
          .code,
      0);
  EXPECT_GE(funcvol::psnr(read_png(p("c.png")), read_png(p("d.png"))), 40.0);
}

#ifdef FUNCVOL_BENCH_RENDER
// bench/bench_render (paper Table 3): the columns and rows, and a step out of range refused.
TEST_F(RenderCli, BenchRenderPrintsTable3Columns) {
  const std::string bench = FUNCVOL_BENCH_RENDER;
  const Result r = run_command(bench + " " + file() +
                               " --steps 2,4 --size 24 --samples 24 "
                               "--min-seconds 0 --ie " +
                               file());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* column : {"GR-DE slc", "HR-DE slc", "GR-DE ray", "HR-DE ray", "HR-IE slc",
                             "backend: cpu", "GeForce GTX 295"})
    EXPECT_NE(r.out.find(column), std::string::npos) << column << "\n" << r.out;
  EXPECT_NE(r.out.find("ours       2    P"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ours       4    I"), std::string::npos) << r.out;
  EXPECT_EQ(run_command(bench + " " + file() + " --steps 9").code, 1);
}
#endif

}  // namespace

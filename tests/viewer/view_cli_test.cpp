// `funcvol view` end to end, under Xvfb (Mesa's llvmpipe behind GLX, no GPU): a scripted session's
// screenshots are the pictures `funcvol render --backend cpu` makes of the same views, within a
// stated PSNR; --screenshot renders one frame and exits; a missing or corrupt file, a bad script
// or no display give one line on stderr and a non-zero exit, and the process ends (every run is
// under `timeout`, so a window left open fails the test instead of hanging it).
#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <random>

#include "cli/cli_support.h"
#include "funcvol/io/container.h"
#include "funcvol/render/image.h"

namespace funcvol {
namespace {

using testing::Result;

// Stated tolerance: ≥ 75 dB between the viewer's screenshot and the CPU renderer's PNG, with
// early ray termination off on both sides (GL slicing blends and cannot stop early): measured
// 89 dB to identical. Shown to reject the CPU picture of the neighbouring step (48–55 dB).
constexpr double kMinPsnr = 75.0;

std::vector<Gaussian> random_gaussians(int n, unsigned seed, float s_lo, float s_hi, float w_lo) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.15f, 0.85f), s(s_lo, s_hi), w(w_lo, 1.0f);
  std::vector<Gaussian> gs;
  for (int i = 0; i < n; ++i)
    gs.push_back({w(rng), {u(rng), u(rng), u(rng)}, {s(rng), s(rng), s(rng)}});
  return gs;
}

// An I-frame and three P-frames on the world box [−1, 3]³ with a 17³ input grid (the cache's):
// written directly, so the test needs no encoder run.
Sequence test_sequence() {
  Sequence s;
  s.info.domain.origin = {-1, -1, -1};
  s.info.domain.scale = 4;
  s.info.world_bounds.expand({-1, -1, -1});
  s.info.world_bounds.expand({3, 3, 3});
  Grid g;
  g.dims = {17, 17, 17};
  g.origin = {-1, -1, -1};
  g.spacing = {0.25, 0.25, 0.25};
  s.info.grids = {g};
  s.info.source = "view_cli_test";
  s.info.field = "f";
  s.info.settings.quant_budget = 0;  // random float32 functions: format version 1
  Frame i;
  i.offset = 2;
  i.scale = 5;
  i.functions = random_gaussians(40, 11, 0.06f, 0.2f, 0.2f);
  s.frames.push_back(i);
  for (unsigned p = 1; p <= 3; ++p) {
    Frame f;
    f.type = FrameType::P;
    f.mode = Mode::Residual;
    f.time = p;
    f.offset = 2;
    f.scale = 5;
    f.functions = random_gaussians(6, 11 + 17 * p, 0.05f, 0.1f, -0.5f);
    for (Gaussian& x : f.functions) x.weight *= 0.4f;
    s.frames.push_back(f);
  }
  return s;
}

Image read_png(const std::string& file) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, file.c_str())) return {};
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
  const bool ok = png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr);
  Image out(int(image.width), int(image.height));
  png_image_free(&image);
  if (!ok) return {};
  for (std::size_t p = 0; p < out.pixels.size(); ++p)
    out.pixels[p] = {rgb[3 * p] / 255.f, rgb[3 * p + 1] / 255.f, rgb[3 * p + 2] / 255.f};
  return out;
}

// Pixels that differ from the corner (the background): the picture is not empty.
int coloured_pixels(const Image& image) {
  int n = 0;
  const Rgb bg = image.pixels.front();
  for (const Rgb& p : image.pixels) n += std::abs(p.r - bg.r) + std::abs(p.g - bg.g) > 0.05f;
  return n;
}

class ViewCommand : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    write_sequence(p("s.fvol"), test_sequence(), true);
  }
  // The CLI; a view that never exits is killed after a minute (exit code 124).
  Result cli(const std::string& args) {
    return run_command("timeout 120 " + std::string(FUNCVOL_CLI) + " " + args);
  }
  // `funcvol view` on a fresh virtual display. xvfb-run -a picks a free display number, which
  // can race with another test starting one at the same moment: try again then. funcvol's exit
  // status comes back through a file, because xvfb-run replaces it with its own when its cleanup
  // races another display's ("problem while cleaning up temporary directory").
  Result view(const std::string& args) {
    Result r;
    const std::string status = p("view.status");
    for (int attempt = 0; attempt < 3; ++attempt) {
      std::filesystem::remove(status);
      r = run_command("timeout 120 xvfb-run -a -s '-screen 0 640x480x24' sh -c '" +
                      std::string(FUNCVOL_CLI) + " view " + args + "; echo $? > " + status + "'");
      if (r.err.find("Xvfb failed to start") == std::string::npos) break;
    }
    std::ifstream in(status);
    int code = 0;
    if (in >> code) {
      r.code = code;
      const std::string noise = "xvfb-run: error: problem while cleaning up temporary directory\n";
      if (const auto at = r.err.find(noise); at != std::string::npos) r.err.erase(at, noise.size());
    }
    return r;
  }
  bool skip_without_viewer() {
#ifndef FUNCVOL_HAVE_VIEWER
    return true;
#else
    return false;
#endif
  }
  void SkipUnlessRunnable() {
    if (skip_without_viewer()) GTEST_SKIP() << "this build has no viewer (FUNCVOL_VIEWER off)";
    // The one allowed skip: CI installs xvfb (scripts/install-deps).
    if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0)
      GTEST_SKIP() << "xvfb-run is not installed (scripts/install-deps installs xvfb)";
  }
  void expect_same_picture(const std::string& viewer_png, const std::string& cpu_png, int size,
                           const std::string& wrong_png = {}) {
    const Image a = read_png(viewer_png), b = read_png(cpu_png);
    if (!wrong_png.empty()) {
      const double wrong = psnr(read_png(wrong_png), a);
      std::printf("%s vs %s (a wrong picture): PSNR %.1f dB\n", viewer_png.c_str(),
                  wrong_png.c_str(), wrong);
      EXPECT_LT(wrong, kMinPsnr) << wrong_png;
    }
    ASSERT_EQ(a.width, size) << viewer_png;
    ASSERT_EQ(a.height, size) << viewer_png;
    ASSERT_EQ(b.width, size) << cpu_png;
    const double db = psnr(b, a);
    std::printf("%s vs %s: PSNR %.1f dB\n", viewer_png.c_str(), cpu_png.c_str(), db);
    EXPECT_GE(db, kMinPsnr) << viewer_png;
    EXPECT_GT(coloured_pixels(b), size * size / 10) << "an empty picture proves nothing";
  }
};

TEST_F(ViewCommand, ScriptedScreenshotsAreWhatTheCpuRendererDraws) {
  SkipUnlessRunnable();
  std::ofstream(p("script.txt")) << "# P-frame through the cache, sliced through the BSP tree\n"
                                    "step 3\nmethod slice\nhierarchy bsp\n"
                                    "screenshot "
                                 << p("slice.png")
                                 << "\n"
                                    "# back a step, ray cast, global\n"
                                    "step 2\nmethod raycast\nhierarchy none\n"
                                    "screenshot "
                                 << p("raycast.png")
                                 << "\n"
                                    "status\nquit\n";
  const std::string options = " --size 96 --samples 96 --tf viridis --termination 2";
  const Result r = view(p("s.fvol") + options + " --script " + p("script.txt"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("step 2/3 P"), std::string::npos) << r.out;  // the status line
  // The CPU reference, stepping through all steps (one colour scale, as the viewer's).
  ASSERT_EQ(cli("render --no-annotations " + p("s.fvol") + " --backend cpu --steps 0:3 -o " +
                p("cpu_slice") + "/ --method slice --hierarchy bsp" + options)
                .code,
            0);
  ASSERT_EQ(cli("render --no-annotations " + p("s.fvol") + " --backend cpu --steps 0:3 -o " +
                p("cpu_ray") + "/ --method raycast --hierarchy none" + options)
                .code,
            0);
  expect_same_picture(p("slice.png"), p("cpu_slice/s_0003.png"), 96, p("cpu_slice/s_0002.png"));
  expect_same_picture(p("raycast.png"), p("cpu_ray/s_0002.png"), 96, p("cpu_ray/s_0003.png"));
}

// The window as the user sees it: the panels in a strip left of the volume, which is drawn at
// --size whole (rows between the title and the colour bar are the volume's screenshot), with
// the title above and the transfer function's colours along the bar below.
TEST_F(ViewCommand, PanelsKeepOffTheVolumeWhichCarriesTitleAndColourBar) {
  SkipUnlessRunnable();
  // (a wait: an auto-sized ImGui window shows from its second frame on)
  std::ofstream(p("script.txt")) << "step 1\nscreenshot " << p("volume.png")
                                 << "\nwait 0.3\nwindow-shot " << p("window.png") << "\nquit\n";
  const Result r =
      view(p("s.fvol") + " --size 200 --samples 64 --tf viridis --script " + p("script.txt"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const Image volume = read_png(p("volume.png")), window = read_png(p("window.png"));
  ASSERT_EQ(volume.width, 200);
  constexpr int kStrip = 356;  // viewer_app.h kPanelStrip
  ASSERT_EQ(window.width, 200 + kStrip);
  ASSERT_EQ(window.height, 200);
  EXPECT_GT(coloured_pixels(volume), 2000);
  // Rows 30..140: the volume, pixel for pixel (to the 8-bit rounding of the two read-backs).
  double worst = 0;
  for (int y = 30; y < 140; ++y)
    for (int x = 0; x < 200; ++x) {
      const Rgb a = volume.at(x, y), b = window.at(kStrip + x, y);
      worst = std::max({worst, double(std::abs(a.r - b.r)), double(std::abs(a.g - b.g)),
                        double(std::abs(a.b - b.b))});
    }
  EXPECT_LE(worst, 1.5 / 255);
  // The panel is in the strip: its light text is there, left of the volume.
  int panel_ink = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < kStrip; ++x) panel_ink += window.at(x, y).r > 0.6f;
  EXPECT_GT(panel_ink, 100);
  // The title's ink above the volume's rows; the bar's middle shows viridis at mid-range.
  int title_ink = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = kStrip; x < kStrip + 200; ++x) title_ink += window.at(x, y).r > 0.6f;
  EXPECT_GT(title_ink, 30);
  bool found = false;
  for (int y = 140; y < 200 && !found; ++y) {
    const Rgb c = window.at(kStrip + 100, y);
    found = std::abs(c.r - 33 / 255.f) < 0.05f && std::abs(c.g - 145 / 255.f) < 0.05f &&
            std::abs(c.b - 140 / 255.f) < 0.05f;
  }
  EXPECT_TRUE(found) << "no viridis(0.5) in the colour bar's column";
}

TEST_F(ViewCommand, ScreenshotOptionDrawsOneFrameAndExits) {
  SkipUnlessRunnable();
  const std::string options =
      " --size 64 --samples 64 --tf viridis --azimuth 120 --elevation -30 --termination 2";
  Result r = view(p("s.fvol") + " --step 1 --screenshot " + p("one.png") + options);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(cli("render --no-annotations " + p("s.fvol") + " --backend cpu --steps 0:3 -o " +
                p("cpu") + "/" + options)
                .code,
            0);
  expect_same_picture(p("one.png"), p("cpu/s_0001.png"), 64, p("cpu/s_0002.png"));
  // An existing file is not replaced without --force, and nothing opens before that is known.
  r = view(p("s.fvol") + " --screenshot " + p("one.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("exists; use --force"), std::string::npos) << r.err;
  EXPECT_EQ(view(p("s.fvol") + " --screenshot " + p("one.png") + " --force --size 32").code, 0);
  EXPECT_EQ(read_png(p("one.png")).width, 32);
}

TEST_F(ViewCommand, SavedTransferFunctionDrawsTheSamePictureInTheRenderer) {
  SkipUnlessRunnable();
  std::ofstream(p("script.txt")) << "tf magma\nrange 2.5 4\nsave-tf " << p("tf.json") << "\n"
                                 << "screenshot " << p("shot.png") << "\nquit\n";
  const std::string options = " --size 64 --samples 64 --hierarchy octree --termination 2";
  ASSERT_EQ(view(p("s.fvol") + options + " --script " + p("script.txt")).code, 0);
  ASSERT_EQ(cli("render --no-annotations " + p("s.fvol") + " --backend cpu --step 0 -o " +
                p("cpu.png") + " --tf " + p("tf.json") + " --range 2.5 4" + options)
                .code,
            0);
  expect_same_picture(p("shot.png"), p("cpu.png"), 64);
}

TEST_F(ViewCommand, MissingOrCorruptFilesFailWithOneLineAndNoWindow) {
  SkipUnlessRunnable();
  auto one_line_naming = [&](const Result& r, const std::string& file) {
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  one_line_naming(view(p("missing.fvol")), p("missing.fvol"));
  std::ofstream(p("garbage.fvol")) << "this is not a funcvol container";
  one_line_naming(view(p("garbage.fvol")), p("garbage.fvol"));
  // A real file cut short.
  const std::string whole = testing::slurp(p("s.fvol"));
  std::ofstream(p("cut.fvol"), std::ios::binary) << whole.substr(0, whole.size() / 2);
  one_line_naming(view(p("cut.fvol")), p("cut.fvol"));
  // A bad script is refused before the window opens; a command that fails later names its line.
  std::ofstream(p("bad.txt")) << "step 1\nfly away\n";
  Result r = view(p("s.fvol") + " --script " + p("bad.txt"));
  one_line_naming(r, p("bad.txt") + ":2: unknown command 'fly'");
  std::ofstream(p("late.txt")) << "step 1\ntf " << p("nope.json") << "\nquit\n";
  r = view(p("s.fvol") + " --script " + p("late.txt"));
  one_line_naming(r, p("late.txt") + ":2: " + p("nope.json"));
  r = view(p("s.fvol") + " --step 9");
  one_line_naming(r, "--step 9");
}

TEST_F(ViewCommand, WithoutADisplayItSaysSo) {
  if (skip_without_viewer()) GTEST_SKIP() << "this build has no viewer (FUNCVOL_VIEWER off)";
  const Result r = run_command("env -u DISPLAY -u WAYLAND_DISPLAY timeout 60 " +
                               std::string(FUNCVOL_CLI) + " view " + p("s.fvol"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
  // A display that is not there: GLFW's own reason, on one line.
  const Result gone = run_command("env DISPLAY=:4093 timeout 60 " + std::string(FUNCVOL_CLI) +
                                  " view " + p("s.fvol"));
  EXPECT_EQ(gone.code, 1);
  EXPECT_NE(gone.err.find("cannot initialise GLFW"), std::string::npos) << gone.err;
  EXPECT_EQ(std::count(gone.err.begin(), gone.err.end(), '\n'), 1) << gone.err;
}

TEST_F(ViewCommand, HelpListsTheViewerOptions) {
  const Result r = cli("view --help");
  EXPECT_EQ(r.code, 0);
  for (const char* option : {"--script", "--screenshot", "--step", "--method", "--fixed-quality"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  // A build without the viewer keeps the command and says why it cannot run.
  if (skip_without_viewer()) {
    const Result v = cli("view " + p("s.fvol"));
    EXPECT_EQ(v.code, 1);
    EXPECT_NE(v.err.find("built without the viewer"), std::string::npos) << v.err;
  }
}

}  // namespace
}  // namespace funcvol

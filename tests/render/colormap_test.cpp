// render/colormap against matplotlib itself: Debian's python3 writes matplotlib's colours at
// 1,001 values of t (and the bins' edges) into a CSV, and colour() must be within 1/255 of each;
// the transfer-function presets built from the maps likewise.
#include "funcvol/render/colormap.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "funcvol/render/transfer_function.h"

namespace funcvol {
namespace {

struct Reference {
  double t;
  double rgb[3];  // matplotlib's colour × 255
};

// matplotlib's colours of `name` at the t values it is asked for, read back from its own CSV.
std::vector<Reference> matplotlib_colours(const std::string& name) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("funcvol_colormap_" + name + "_" + std::to_string(getpid()) + ".csv");
  const std::string script =
      "import sys, numpy as np, matplotlib; from matplotlib import colormaps\n"
      "t = np.unique(np.concatenate([np.linspace(0, 1, 1001), np.arange(257) / 256,\n"
      "                              np.arange(256) / 256 + 0.5 / 256]).clip(0, 1))\n"
      "c = colormaps[sys.argv[1]](t)[:, :3] * 255\n"
      "np.savetxt(sys.argv[2], np.column_stack([t, c]), delimiter=',', fmt='%.17g')\n";
  const auto script_file = file.string() + ".py";
  std::ofstream(script_file) << script;
  const std::string command =
      "/usr/bin/python3 " + script_file + " " + name + " " + file.string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::filesystem::remove(script_file);
  EXPECT_EQ(status, 0) << "matplotlib (Debian's python3-matplotlib) did not run";
  std::vector<Reference> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    Reference r{};
    char comma;
    ss >> r.t >> comma >> r.rgb[0] >> comma >> r.rgb[1] >> comma >> r.rgb[2];
    out.push_back(r);
  }
  std::filesystem::remove(file);
  return out;
}

void expect_matplotlib(Colormap map, const std::string& name) {
  const std::vector<Reference> reference = matplotlib_colours(name);
  ASSERT_GT(reference.size(), 1000u);
  double worst = 0;
  for (const Reference& r : reference) {
    const auto c = colour(map, r.t);
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(c[k] - r.rgb[k]));
  }
  EXPECT_LE(worst, 1.0) << name << ": worst difference " << worst << "/255";
  // The transfer-function preset interpolates the map between bin centres and is resampled into
  // its own 256-entry table at i/255: within 1.5/255 of matplotlib (measured 1.34 for viridis).
  const TransferFunction tf = TransferFunction::preset(name, 0, 1);
  double worst_tf = 0;
  for (const Reference& r : reference) {
    const Rgba c = tf.lookup(r.t);
    const double rgb[3] = {c.r, c.g, c.b};
    for (int k = 0; k < 3; ++k) worst_tf = std::max(worst_tf, std::abs(255 * rgb[k] - r.rgb[k]));
  }
  EXPECT_LE(worst_tf, 1.5) << name << " preset: worst difference " << worst_tf << "/255";
}

TEST(Colormap, ViridisIsMatplotlibs) { expect_matplotlib(Colormap::Viridis, "viridis"); }
TEST(Colormap, MagmaIsMatplotlibs) { expect_matplotlib(Colormap::Magma, "magma"); }

TEST(Colormap, GrayscaleAndOutOfRange) {
  EXPECT_EQ(colour(Colormap::Grayscale, 0.5), (std::array<std::uint8_t, 3>{128, 128, 128}));
  EXPECT_EQ(colour(Colormap::Viridis, -3), colour(Colormap::Viridis, 0));
  EXPECT_EQ(colour(Colormap::Viridis, 7), colour(Colormap::Viridis, 1));
  EXPECT_EQ(colour(Colormap::Viridis, std::nan("")), colour(Colormap::Viridis, 0));
}

}  // namespace
}  // namespace funcvol

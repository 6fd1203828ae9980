// `mpirun -n 2 funcvol encode`: the file rank 0 writes is the file one process writes (with
// --no-smooth-iframes, as ranks encode groups apart), byte for byte, with the same summary and
// per-step statistics (timings aside); a rank that fails ends the whole job with one line naming
// the file and leaves no output. Skipped in builds without MPI.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/cli_support.h"
#include "funcvol/codec/distributed_encode.h"

namespace fs = std::filesystem;

namespace {

using funcvol::testing::Result;
using funcvol::testing::slurp;

class MpiEncode : public funcvol::testing::TempDirTest {
 protected:
  void SetUp() override {
#ifndef FUNCVOL_MPIEXEC
    GTEST_SKIP() << "built without MPI (FUNCVOL_MPI=OFF)";
#endif
    TempDirTest::SetUp();
  }
  Result run(const std::string& args) { return run_command(std::string(FUNCVOL_CLI) + " " + args); }
  // Two single-threaded ranks; -q keeps mpirun's own notices out of stderr.
  Result mpirun(const std::string& args) {
#ifdef FUNCVOL_MPIEXEC
    std::string launcher = std::string(FUNCVOL_MPIEXEC) + " -q --oversubscribe -n 2";
    if (geteuid() == 0) launcher += " --allow-run-as-root";
    return run_command(launcher + " " + FUNCVOL_CLI + " --threads 1 " + args);
#else
    (void)args;
    return {};
#endif
  }
  // The summary line without its timing fields (s=, peak_mb=), which differ between any two runs.
  static std::string untimed(const std::string& summary) {
    return summary.substr(0, summary.find(" s="));
  }
  // The stats CSV without its seconds column (found by its header).
  static std::string without_seconds(const std::string& csv) {
    std::istringstream in(csv);
    std::string line, out;
    std::size_t column = std::string::npos;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::istringstream fields(line);
      for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
      if (column == std::string::npos)
        column = std::size_t(std::find(cells.begin(), cells.end(), "seconds") - cells.begin());
      for (std::size_t c = 0; c < cells.size(); ++c)
        if (c != column) out += cells[c] + ",";
      out += "\n";
    }
    return out;
  }
  void expect_same_encode(const std::string& input, const std::string& options) {
    // (Several ranks encode groups apart, so they never smooth I-frames: one process without.)
    const Result one = run("--threads 1 encode " + input + " -o " + p("one.fvol") + " --stats " +
                           p("one.csv") + " --reproducible --no-smooth-iframes " + options);
    ASSERT_EQ(one.code, 0) << one.err;
    const Result two = mpirun("encode " + input + " -o " + p("two.fvol") + " --stats " +
                              p("two.csv") + " --reproducible " + options);
    ASSERT_EQ(two.code, 0) << two.err;
    const std::string a = slurp(p("one.fvol")), b = slurp(p("two.fvol"));
    ASSERT_GT(a.size(), 100u);
    EXPECT_TRUE(a == b) << options << ": " << a.size() << " vs " << b.size() << " bytes";
    EXPECT_EQ(untimed(one.out), untimed(two.out));
    EXPECT_NE(two.out.find("steps=10 "), std::string::npos) << two.out;
    EXPECT_EQ(without_seconds(slurp(p("one.csv"))), without_seconds(slurp(p("two.csv"))));
    // Ranks say that they did not smooth (the default), where one process would have: DE.
    const std::string said =
        "\rfuncvol: warning: " + std::string(funcvol::kUnsmoothedWarning) + "\n";
    EXPECT_EQ(two.err, options.find("--temporal ie") == std::string::npos ? said : "");
    for (const char* f : {"one.fvol", "two.fvol", "one.csv", "two.csv"}) fs::remove(p(f));
  }
};

TEST_F(MpiEncode, TwoRanksWriteTheBytesOfOneProcess) {
  ASSERT_EQ(run("gen gaussians --size 12 --steps 10 -o " + p("g")).code, 0);
  expect_same_encode(p("g"), "--gof 3");  // four groups: 0–2, 3–5, 6–8, 9
  expect_same_encode(p("g"), "--gof 2 --mpi-assign blocks");
  expect_same_encode(p("g"), "--temporal ie --normalize max");
  expect_same_encode(p("g"), "--gof 3 --basis oriented");  // rotations travel in frame messages
}

TEST_F(MpiEncode, AFailingRankEndsTheJobWithOneLineAndNoOutput) {
  ASSERT_EQ(run("gen gaussians --size 10 --steps 8 --format vti -o " + p("v")).code, 0);
  // Step 6 opens group 3 of GOF 2, rank 1's (round-robin: g mod 2); VTK reads steps lazily, so
  // only rank 1 meets the broken file.
  const fs::path bad = fs::path(p("v")) / "gaussians" / "gaussians_0006.vti";
  ASSERT_TRUE(fs::exists(bad));
  fs::resize_file(bad, 300);
  const Result r = mpirun("encode " + p("v") + "/gaussians.pvd -o " + p("out.fvol") +
                          " --gof 2 --no-smooth-iframes");
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.err.rfind("funcvol: rank 1: " + bad.string() + ": ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out, "");
  for (const auto& e : fs::directory_iterator(dir_))  // no output, no temporary
    EXPECT_EQ(e.path().filename(), "v") << e.path();
}

TEST_F(MpiEncode, AnExistingOutputIsRefusedBeforeAnyWork) {
  ASSERT_EQ(run("gen gaussians --size 8 --steps 4 -o " + p("g")).code, 0);
  { std::ofstream(p("out.fvol")) << "keep"; }
  const Result r = mpirun("encode " + p("g") + " -o " + p("out.fvol"));
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.err, "funcvol: " + p("out.fvol") + ": exists; use --force to overwrite\n");
  EXPECT_EQ(slurp(p("out.fvol")), "keep");
}

}  // namespace

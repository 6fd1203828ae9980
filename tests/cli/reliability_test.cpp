// The CLI on careless or hostile use (issue "Reliability"): each case here once crashed, hung,
// replaced something it must not, or left files behind. Every one must end in one line on stderr,
// a non-zero exit, and the file system as it was.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli/cli_support.h"
#include "funcvol/io/container.h"

namespace fs = std::filesystem;

namespace {

using funcvol::testing::Result;
using funcvol::testing::slurp;

class Reliability : public funcvol::testing::TempDirTest {
 protected:
  Result run(const std::string& args) { return run_command(std::string(FUNCVOL_CLI) + " " + args); }
  void make_tornado() {
    ASSERT_EQ(run("gen tornado --size 8 --steps 3 -o " + p("t")).code, 0);
    ASSERT_EQ(run("encode " + p("t") + " -o " + p("t.fvol")).code, 0);
  }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& e : fs::directory_iterator(dir_)) n.push_back(e.path().filename());
    std::sort(n.begin(), n.end());
    return n;
  }
  static std::size_t lines(const std::string& s) {
    return std::size_t(std::count(s.begin(), s.end(), '\n'));
  }
};

// "-1" for an unsigned option was read as 2⁶⁴ − 1: render --step -1 looped forever.
TEST_F(Reliability, NegativeNumbersForUnsignedOptionsAreRefused) {
  make_tornado();
  for (const std::string& args :
       {"render " + p("t.fvol") + " --step -1 -o " + p("x.png"),
        "eval " + p("t.fvol") + " --step -2 --points " + p("p.csv") + " -o " + p("v.csv"),
        "encode " + p("t") + " -o " + p("y.fvol") + " --max-functions -5",
        "hierarchy " + p("t.fvol") + " --step -1", "gen tornado --seed -1 -o " + p("g")}) {
    SCOPED_TRACE(args);
    const Result r = run(args);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("must not be negative"), std::string::npos) << r.err;
  }
  EXPECT_EQ(names(), (std::vector<std::string>{"t", "t.fvol"}));
}

// --steps 0:4000000000 checked its outputs step by step for 88 s before the range.
TEST_F(Reliability, StepRangeIsCheckedAgainstTheFileFirst) {
  make_tornado();
  const Result r = run("render " + p("t.fvol") + " --steps 0:4000000000 -o " + p("f_%04d.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("step 4000000000 is past the last step, 2 (--steps)"), std::string::npos)
      << r.err;
  EXPECT_EQ(names(), (std::vector<std::string>{"t", "t.fvol"}));
}

TEST_F(Reliability, AFileWithoutStepsSaysSo) {
  funcvol::Sequence empty;
  empty.info.domain.scale = 1;
  funcvol::write_sequence(p("z.fvol"), empty, false);
  for (const std::string& args :
       {"render " + p("z.fvol") + " --step 0 -o " + p("x.png"),
        "eval " + p("z.fvol") + " --step 0 --points " + p("p.csv") + " -o " + p("v.csv")}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("step 0 out of range (the file holds no steps)"), std::string::npos)
        << r.err;
  }
}

// --force replaced whatever was at -o (as root, /dev/null became a regular file) and emptied
// directories gen did not write; an input could be its own output.
TEST_F(Reliability, ForceReplacesOnlyOurOwnRegularFilesAndDirectories) {
  make_tornado();
  ASSERT_EQ(::mkfifo(p("fifo").c_str(), 0600), 0);
  Result r = run("encode " + p("t") + " -o " + p("fifo") + " --force");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(p("fifo"))));

  fs::create_directories(p("mine"));
  std::ofstream(p("mine/notes.txt")) << "keep\n";
  r = run("gen tornado --size 4 --steps 1 -o " + p("mine") + " --force");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("a directory funcvol did not write"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(p("mine/notes.txt")), "keep\n");
  // What gen wrote, gen may replace.
  EXPECT_EQ(run("gen tornado --size 4 --steps 2 -o " + p("t") + " --force").code, 0);

  ASSERT_EQ(run("gen tornado --size 4 --steps 1 -o " + p("v") + " --format vti").code, 0);
  const std::string vti = p("v/tornado/tornado_0000.vti");
  const std::string before = slurp(vti);
  r = run("encode " + vti + " -o " + vti + " --force");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is also an input"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(vti), before);

  r = run("encode " + p("t") + " -o " + p("s.json") + " --stats " + p("s.json"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("named as two outputs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(p("s.json")));
}

// Allowed-but-huge sizes ended in "internal error" (exit 3) or the OOM killer.
TEST_F(Reliability, HugeRequestsAreRefusedWithTheSizeTheyNeed) {
  make_tornado();
  const std::pair<std::string, std::string> cases[] = {
      {"gen tornado --size 2048 -o " + p("big"), "gen tornado --size 2048 needs 384 GiB"},
      {"--max-memory 64M export " + p("t.fvol") + " --grid 2048 -o " + p("e.pvd"),
       "exporting a 2048×2048×2048 grid needs 192 GiB, more than the memory limit of 64.0 MiB "
       "(--max-memory)"},
      {"--max-memory 100M render " + p("t.fvol") + " --step 0 --size 16384 -o " + p("r.png"),
       "a 16384×16384 image needs 12.0 GiB"},
      {"--max-memory lots render " + p("t.fvol") + " --step 0 -o " + p("r.png"),
       "--max-memory lots: expected a size"},
  };
  for (const auto& [args, expected] : cases) {
    SCOPED_TRACE(args);
    const auto start = std::chrono::steady_clock::now();
    const Result r = run(args);
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  }
  EXPECT_EQ(names(), (std::vector<std::string>{"t", "t.fvol"}));
}

// One 100× spike in a group's first step made every later step's e_th, in the group's units,
// fall below the support cutoff: "cutoff must be in (0, e_th)", naming neither file nor step.
TEST_F(Reliability, ASpikeInTheFirstStepStillEncodes) {
  ASSERT_EQ(run("gen gaussians --size 10 --steps 4 -o " + p("g")).code, 0);
  fs::path first;
  for (const auto& e : fs::directory_iterator(p("g")))
    if (e.path().filename().string().find("0000.f32") != std::string::npos) first = e.path();
  ASSERT_FALSE(first.empty());
  {
    std::fstream f(first, std::ios::in | std::ios::out | std::ios::binary);
    float v = 0;
    f.seekg(4 * 500);
    f.read(reinterpret_cast<char*>(&v), 4);
    v = 100 * (std::abs(v) + 1);
    f.seekp(4 * 500);
    f.write(reinterpret_cast<const char*>(&v), 4);
  }
  const Result r = run("encode " + p("g") + " -o " + p("g.fvol"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(run("verify " + p("g.fvol") + " " + p("g")).code, 0);
}

// SIGINT, SIGTERM or SIGHUP in the middle of an encode left ".t.fvol.tmp.PID" behind.
TEST_F(Reliability, InterruptedRunsLeaveNoTemporaries) {
  ASSERT_EQ(run("gen turbulence --size 32 --steps 40 -o " + p("turb")).code, 0);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    SCOPED_TRACE(sig);
    const pid_t child = ::fork();
    if (child == 0) {
      ::execl(FUNCVOL_CLI, FUNCVOL_CLI, "--threads", "1", "encode", p("turb").c_str(), "-o",
              p("turb.fvol").c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ASSERT_GT(child, 0);
    // Wait for the temporary to appear, then interrupt.
    const std::string temp = p(".turb.fvol.tmp." + std::to_string(child));
    for (int i = 0; i < 400 && !fs::exists(temp); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    ASSERT_TRUE(fs::exists(temp));
    ::kill(child, sig);
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_EQ(names(), (std::vector<std::string>{"turb"}));
  }
}

}  // namespace

// End-to-end tests of scripts/report (the figure script of bench/): PNGs with the PNG signature
// from a stats file written here, sweep values from file names, and one-line errors that name
// the file, with a non-zero exit. Skipped where /usr/bin/python3 lacks matplotlib.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/cli_support.h"

#ifndef FUNCVOL_PYTHON
#define FUNCVOL_PYTHON "/usr/bin/python3"
#endif

namespace fs = std::filesystem;

namespace {

using funcvol::testing::Result;
using funcvol::testing::slurp;

bool has_png_signature(const fs::path& p) {
  static constexpr std::array<unsigned char, 8> signature{0x89, 'P',  'N',  'G',
                                                          '\r', '\n', 0x1a, '\n'};
  const std::string bytes = slurp(p);
  if (bytes.size() < signature.size()) return false;
  for (std::size_t i = 0; i < signature.size(); ++i)
    if (static_cast<unsigned char>(bytes[i]) != signature[i]) return false;
  return true;
}

// Three steps of a DE encoding (I, P, P) and the same steps as IE, in funcvol's stats format.
const char* const kHeader =
    "step,time,frame,mode,new_functions,evaluated_functions,one_point_functions,e_max_prev,"
    "e_rms_prev,e_max_curr,e_rms_curr,points,met_threshold,seconds\n";
const char* const kDeRows =
    "0,0,I,3,120,120,1,-1,-1,0.0498,0.0181,4096,1,0.41\n"
    "1,1,P,1,12,132,0,0.31,0.021,0.0495,0.0180,4096,1,0.015\n"
    "2,2,P,1,0,132,0,0.04,0.017,0.0490,0.0170,4096,1,0.002\n";
const char* const kIeRows =
    "0,0,I,3,120,120,1,-1,-1,0.0498,0.0181,4096,1,0.41\n"
    "1,1,I,3,125,125,0,-1,-1,0.0497,0.0179,4096,1,0.43\n"
    "2,2,I,3,131,131,2,-1,-1,0.0499,0.0175,4096,1,0.45\n";

class Report : public funcvol::testing::TempDirTest {
 protected:
  void SetUp() override {
    if (std::system(FUNCVOL_PYTHON " -c 'import matplotlib, numpy' >/dev/null 2>&1") != 0)
      GTEST_SKIP() << FUNCVOL_PYTHON << " lacks matplotlib; scripts/report cannot draw";
    TempDirTest::SetUp();
  }
  Result report(const std::string& args) {
    return run_command(std::string(FUNCVOL_PYTHON) + " " + FUNCVOL_SOURCE_DIR + "/scripts/report " +
                       args);
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return p(name);
  }
};

TEST_F(Report, DrawsPngFiguresFromStatsFiles) {
  const std::string de = write("de.csv", std::string(kHeader) + kDeRows);
  const std::string ie = write("ie.csv", std::string(kHeader) + kIeRows);
  const Result r = report(ie + " " + de + " --labels IE,DE -o " + p("figures"));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"functions_rms.png", "seconds.png", "cumulative.png"}) {
    EXPECT_TRUE(fs::exists(dir_ / "figures" / name)) << name << "\n" << r.out;
    EXPECT_TRUE(has_png_signature(dir_ / "figures" / name)) << name;
    EXPECT_GT(fs::file_size(dir_ / "figures" / name), 10000u) << name << " is suspiciously small";
  }
}

// Stats with the frame kind and bytes (format version 4 encodes) also draw bytes per step by
// kind; an unknown kind is an error naming the file, line and column.
TEST_F(Report, StatsWithKindsDrawBytesPerStepByKind) {
  const std::string header =
      std::string(kHeader).substr(0, std::strlen(kHeader) - 1) + ",kind,updated,removed,bytes\n";
  const std::string rows =
      "0,0,I,3,120,120,1,-1,-1,0.0498,0.0181,4096,1,0.41,independent,0,0,640\n"
      "1,1,P,4,2,120,0,0.31,0.021,0.0495,0.0180,4096,1,0.015,update,5,1,61\n"
      "2,2,P,1,0,120,0,0.04,0.017,0.0490,0.0170,4096,1,0.002,skip,0,0,35\n";
  const std::string stats = write("rate.csv", header + rows);
  const Result r = report(stats + " -o " + p("figures"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has_png_signature(dir_ / "figures" / "bytes.png")) << r.out;
  // Older stats files, without the columns, draw the other figures only.
  const std::string old = write("old.csv", std::string(kHeader) + kDeRows);
  ASSERT_EQ(report(old + " -o " + p("old")).code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "old" / "bytes.png"));
  std::string wrong = rows;
  wrong.replace(wrong.find("skip"), 4, "jump");
  const Result bad = report(write("bad.csv", header + wrong) + " -o " + p("bad"));
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("bad.csv: line 4: column 'kind': 'jump'"), std::string::npos) << bad.err;
}

TEST_F(Report, ReadsJsonStatsLikeCsv) {
  const std::string json = R"({"steps": [
    {"step": 0, "frame": "I", "new_functions": 10, "evaluated_functions": 10,
     "e_rms_curr": 0.02, "seconds": 0.1, "met_threshold": true},
    {"step": 1, "frame": "P", "new_functions": 2, "evaluated_functions": 12,
     "e_rms_curr": 0.019, "seconds": 0.01, "met_threshold": true}],
    "summary": "steps=2 functions=12"})";
  const Result r = report(write("de.json", json) + " -o " + p("figures"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has_png_signature(dir_ / "figures" / "functions_rms.png"));
}

TEST_F(Report, GofSweepTakesTheGofFromTheFileNames) {
  std::string files;
  for (const char* name : {"de_gof04.csv", "de_gof08.csv", "de_gof16.csv"})
    files += write(name, std::string(kHeader) + kDeRows) + " ";
  const Result r = report("--gof-sweep " + files + "-o " + p("sweep"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has_png_signature(dir_ / "sweep" / "gof_sweep.png"));
  // The printed table has one row per file with its GOF and the total of new_functions (132).
  for (const char* gof : {" 4 ", " 8 ", " 16 "})
    EXPECT_NE(r.out.find(gof), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("132"), std::string::npos) << r.out;
}

TEST_F(Report, MissingFileExitsNonZeroNamingTheFile) {
  const std::string missing = p("no_such_stats.csv");
  const Result r = report(missing + " -o " + p("figures"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "want one line, got: " << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "figures" / "functions_rms.png"));
}

TEST_F(Report, FileWithoutStatsColumnsIsRejectedNamingTheColumn) {
  const std::string bad = write("bad.csv", "step,frame\n0,I\n");
  const Result r = report(bad + " -o " + p("figures"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("new_functions"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "want one line, got: " << r.err;
}

TEST_F(Report, SweepWithoutValuesInNamesAsksForValues) {
  const std::string file = write("run.csv", std::string(kHeader) + kDeRows);
  const Result r = report("--eth-sweep " + file + " -o " + p("sweep"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--values"), std::string::npos) << r.err;
  const Result ok = report("--eth-sweep " + file + " --values 0.05 -o " + p("sweep"));
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(has_png_signature(dir_ / "sweep" / "eth_sweep.png"));
}

}  // namespace

// End-to-end tests of the funcvol binary: exit codes, one-line errors naming the file, no partial
// output, and numbers checked against independent computations (the generator's formula, VTK's
// own reader).
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLImageDataReader.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_support.h"
#include "funcvol/data/generators.h"
#include "funcvol/data/turbulence.h"
#include "funcvol/io/container.h"

namespace fs = std::filesystem;

namespace {

using funcvol::testing::Result;
using funcvol::testing::slurp;

class Cli : public funcvol::testing::TempDirTest {
 protected:
  Result run(const std::string& args) { return run_command(std::string(FUNCVOL_CLI) + " " + args); }
  // Files in dir_ other than the ones a test made on purpose.
  std::size_t entries() const {
    return std::size_t(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}));
  }
  // `eval` of fuzz/corpus/container/NAME.fvol at `step` and `points` gives the bytes of
  // REF/NAME_stepSTEP.f32 (200 float32 values), as an earlier release wrote them.
  void expect_release_values(const std::string& name, int step, const fs::path& ref,
                             const fs::path& points) {
    const fs::path corpus = fs::path(FUNCVOL_SOURCE_DIR) / "fuzz/corpus/container";
    const std::string stem = name + "_step" + std::to_string(step);
    const Result r =
        run("eval " + (corpus / (name + ".fvol")).string() + " --step " + std::to_string(step) +
            " --points " + points.string() + " -o " + p(stem + ".f32"));
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string expected = slurp(ref / (stem + ".f32"));
    ASSERT_EQ(expected.size(), 200u * 4) << stem;
    EXPECT_TRUE(slurp(p(stem + ".f32")) == expected)
        << stem << ": values differ from the earlier release's";
  }
};

TEST_F(Cli, ResultsDoNotDependOnTheThreadCount) {
  ASSERT_EQ(run("gen tornado --size 14 --steps 2 -o " + p("t")).code, 0);
  ASSERT_EQ(run("--threads 1 encode " + p("t") + " -o " + p("one.fvol")).code, 0);
  ASSERT_EQ(run("encode " + p("t") + " -o " + p("two.fvol") + " --threads 2").code, 0);
  const funcvol::Sequence a = funcvol::read_sequence(p("one.fvol"));
  const funcvol::Sequence b = funcvol::read_sequence(p("two.fvol"));
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t t = 0; t < a.frames.size(); ++t) {
    const auto& fa = a.frames[t].functions;
    const auto& fb = b.frames[t].functions;
    ASSERT_EQ(fa.size(), fb.size()) << "step " << t;
    EXPECT_EQ(std::memcmp(fa.data(), fb.data(), fa.size() * sizeof(fa[0])), 0) << "step " << t;
    EXPECT_EQ(a.frames[t].stats.e_max_curr, b.frames[t].stats.e_max_curr);
  }
}

// --reproducible stores 0 for the per-step encode times, the file's only varying bytes: two
// encodes of the same input, with different thread counts, are then the same file. Without it
// they differ (the times are real).
TEST_F(Cli, ReproducibleEncodesAreByteIdentical) {
  ASSERT_EQ(run("gen gaussians --size 10 --steps 3 -o " + p("g")).code, 0);
  ASSERT_EQ(run("--threads 1 encode " + p("g") + " -o " + p("a.fvol") + " --reproducible").code, 0);
  ASSERT_EQ(run("--threads 2 encode " + p("g") + " -o " + p("b.fvol") + " --reproducible").code, 0);
  ASSERT_EQ(run("--threads 2 encode " + p("g") + " -o " + p("c.fvol")).code, 0);
  EXPECT_TRUE(slurp(p("a.fvol")) == slurp(p("b.fvol")));
  EXPECT_FALSE(slurp(p("a.fvol")) == slurp(p("c.fvol")));
  for (const funcvol::Frame& f : funcvol::read_sequence(p("a.fvol")).frames)
    EXPECT_EQ(f.stats.seconds, 0);
}

// Streaming: the encoder holds one step (plus f(t−1)), so 40 steps of 64,000 points need no more
// memory than 4 do. Stated bound: peak(40 steps) ≤ peak(4 steps) · 1.1 + 4 MB. Keeping every
// step's values and gradients would add ≥ 40 × 64,000 × 16 bytes ≈ 41 MB and fail it.
TEST_F(Cli, EncoderMemoryDoesNotGrowWithTheNumberOfSteps) {
  auto peak_mb = [](const std::string& line) {
    const auto at = line.find("peak_mb=");
    return at == std::string::npos ? -1.0 : std::stod(line.substr(at + 8));
  };
  ASSERT_EQ(run("gen gaussians --size 40 --steps 4 -o " + p("g4")).code, 0);
  ASSERT_EQ(run("gen gaussians --size 40 --steps 40 -o " + p("g40")).code, 0);
  // Under AddressSanitizer freed blocks wait in a quarantine (256 MB) whose fill grows with the
  // bytes allocated, not the bytes held: without it the sanitized peak measures ours again.
#if defined(__SANITIZE_ADDRESS__)
  const std::string env = "ASAN_OPTIONS=\"$ASAN_OPTIONS:quarantine_size_mb=0\" ";
#else
  const std::string env;
#endif
  auto encode = [&](const std::string& in) {
    return run_command(env + FUNCVOL_CLI + " --threads 1 encode " + p(in) + " -o " +
                       p(in + ".fvol"));
  };
  const Result short_run = encode("g4");
  const Result long_run = encode("g40");
  ASSERT_EQ(short_run.code, 0) << short_run.err;
  ASSERT_EQ(long_run.code, 0) << long_run.err;
  const double a = peak_mb(short_run.out), b = peak_mb(long_run.out);
  ASSERT_GT(a, 0) << short_run.out;
  EXPECT_LE(b, a * 1.1 + 4) << "4 steps: " << a << " MB, 40 steps: " << b << " MB";
}

// Scattered points in CSV (moving between steps, temperature-like offset): gradients come from
// the nearest-neighbour planes, and verify re-checks e_th on every point from the file.
TEST_F(Cli, ScatteredCsvSeriesEncodesAndVerifies) {
  std::uint32_t seed = 12345;
  auto uniform = [&seed] { return (seed = seed * 1664525u + 1013904223u) / 4294967296.0; };
  for (int t = 0; t < 2; ++t) {
    std::ofstream f(p("sc_" + std::to_string(t) + ".csv"));
    f << "x,y,z,T\n";
    for (int i = 0; i < 3000; ++i) {
      const double x = uniform(), y = uniform(), z = uniform();
      const double d2 = (x - 0.4 - 0.05 * t) * (x - 0.4 - 0.05 * t) / 0.02 +
                        (y - 0.5) * (y - 0.5) / 0.03 + (z - 0.5) * (z - 0.5) / 0.05;
      f << x << "," << y << "," << z << "," << 300 + 2 * std::exp(-d2) << "\n";
    }
  }
  const std::string glob = "'" + p("sc_*.csv") + "'";
  Result enc = run("encode " + glob + " -o " + p("sc.fvol"));
  ASSERT_EQ(enc.code, 0) << enc.err;
  EXPECT_NE(enc.out.find("steps=2 "), std::string::npos) << enc.out;
  Result ver = run("verify " + p("sc.fvol") + " " + glob);
  EXPECT_EQ(ver.code, 0) << ver.out << ver.err;
}

TEST_F(Cli, HelpAndVersionExitZero) {
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("encode --help").code, 0);
  EXPECT_NE(run("--help").out.find("encode"), std::string::npos);
  EXPECT_EQ(run("--version").code, 0);
  EXPECT_EQ(run("").code, 2);  // a subcommand is required
  EXPECT_EQ(run("encode").code, 2);
}

// Every option that takes a value says what it is when not given: its default after "=", a
// "default: …" in its text, or REQUIRED; choices are listed as {a,b}. Read from every
// subcommand's --help (options are entries starting "  -" and run to the next one).
TEST_F(Cli, EveryHelpShowsDefaultsAndChoices) {
  const std::string top = run("--help").out;
  std::vector<std::string> commands;
  for (const char* c : {"gen", "encode", "info", "verify", "eval", "export", "slice", "render",
                        "hierarchy", "view"})
    if (top.find(std::string("  ") + c) != std::string::npos) commands.push_back(c);
  ASSERT_GE(commands.size(), 9u) << top;
  for (const std::string& c : commands) {
    const std::string help = run(c + " --help").out;
    std::vector<std::string> entries;
    std::istringstream lines(help);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("  -", 0) == 0)
        entries.push_back(line);
      else if (!entries.empty() && line.rfind("      ", 0) == 0)
        entries.back() += " " + line;
      else if (!line.empty() && line[0] != ' ')
        entries.emplace_back();  // a new section ends the entry
    }
    int with_value = 0;
    for (const std::string& e : entries) {
      if (e.empty()) continue;
      const std::string head = e.substr(0, e.find("  ", 2));
      const bool takes_value =
          head.find(" TEXT") != std::string::npos || head.find(" INT") != std::string::npos ||
          head.find(" UINT") != std::string::npos || head.find("FLOAT") != std::string::npos;
      if (!takes_value) continue;
      ++with_value;
      EXPECT_TRUE(head.find('=') != std::string::npos || e.find("default") != std::string::npos ||
                  e.find("Default") != std::string::npos ||
                  e.find("REQUIRED") != std::string::npos ||
                  e.find("is required") != std::string::npos)
          << c << ": " << e;
    }
    if (c != "info") {  // info takes a file and --json alone
      EXPECT_GT(with_value, 0) << c;
    }
  }
  EXPECT_NE(run("render --help").out.find("--method TEXT:{raycast,slice}=raycast"),
            std::string::npos);
}

// --abs: the bound in data units, stored in the file, checked by verify from the file alone and
// reported in both vocabularies (relative and absolute) by encode, info and verify.
TEST_F(Cli, AnAbsoluteBoundIsStoredVerifiedAndReported) {
  ASSERT_EQ(run("gen heating --size 12 --steps 4 -o " + p("h")).code, 0);
  Result enc = run("encode " + p("h") + " --abs 0.05 -o " + p("h.fvol"));
  ASSERT_EQ(enc.code, 0) << enc.err;
  const auto at = enc.out.find("emax_abs=");
  ASSERT_NE(at, std::string::npos) << enc.out;
  EXPECT_LE(std::stod(enc.out.substr(at + 9)), 0.05);
  Result ver = run("verify " + p("h.fvol") + " " + p("h"));
  EXPECT_EQ(ver.code, 0) << ver.out << ver.err;
  EXPECT_NE(ver.out.find("|error| ≤ 0.05: ok"), std::string::npos) << ver.out;
  const auto j = nlohmann::json::parse(run("info --json " + p("h.fvol")).out);
  EXPECT_EQ(j["abs_error"], 0.05);
  EXPECT_EQ(j["e_th"], 0.0);
  EXPECT_LE(j["e_max_abs"].get<double>(), 0.05);
  for (const auto& f : j["frames"])  // null only where a mode-2 frame stores its group's scale
    if (f["mode"] != 2) {
      EXPECT_DOUBLE_EQ(f["e_max_abs"].get<double>(),
                       f["e_max"].get<double>() * f["scale"].get<double>());
    }
  // Without --abs, no absolute bound is stored: null.
  ASSERT_EQ(run("encode " + p("h") + " -o " + p("r.fvol")).code, 0);
  EXPECT_TRUE(nlohmann::json::parse(run("info --json " + p("r.fvol")).out)["abs_error"].is_null());
}

TEST_F(Cli, AMistypedCommandNamesTheNearestOne) {
  Result r = run("--threads 2 encdoe x -o y.fvol");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "funcvol: unknown command 'encdoe'; did you mean 'encode'? (commands: gen, encode, "
            "info, eval, export, verify, slice, hierarchy, render, view)\n");
  r = run("plot x");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << r.err;  // nothing near enough
  EXPECT_NE(r.err.find("unknown command 'plot'"), std::string::npos) << r.err;
}

// gen turbulence: the same --seed writes the same bytes, another seed other data, and the values
// are the generator's |ω| (data/turbulence.h) at the grid points.
TEST_F(Cli, GenTurbulenceIsDeterministicPerSeed) {
  ASSERT_EQ(run("gen turbulence --size 9 --steps 2 --seed 3 -o " + p("a")).code, 0);
  ASSERT_EQ(run("--threads 1 gen turbulence --size 9 --steps 2 --seed 3 -o " + p("b")).code, 0);
  ASSERT_EQ(run("gen turbulence --size 9 --steps 2 --seed 4 -o " + p("c")).code, 0);
  const std::string a = slurp(p("a") + "/vorticity_0001.f32");
  ASSERT_EQ(a.size(), 9u * 9 * 9 * 4);
  EXPECT_TRUE(a == slurp(p("b") + "/vorticity_0001.f32"));
  EXPECT_FALSE(a == slurp(p("c") + "/vorticity_0001.f32"));
  funcvol::TurbulenceOptions o;
  o.seed = 3;
  const auto expected = funcvol::TurbulenceField(o).vorticity_magnitude(funcvol::unit_grid(9), 1);
  EXPECT_EQ(std::memcmp(a.data(), expected.data(), a.size()), 0);
}

// --stats' bytes per step are the file's: each frame's payload (info's bytes), and for a group's
// first frame the GRUP section around the group (tag, varint length, XXH32; docs/FORMAT.md).
TEST_F(Cli, StatsBytesAddUpToTheFramesAndTheirGroupSections) {
  ASSERT_EQ(run("gen tornado --size 8 --steps 5 -o " + p("t")).code, 0);
  const Result enc =
      run("encode " + p("t") + " -o " + p("t.fvol") + " --gof 2 --stats " + p("s.json"));
  ASSERT_EQ(enc.code, 0) << enc.err;
  const Result info = run("info --json " + p("t.fvol"));
  ASSERT_EQ(info.code, 0) << info.err;
  const auto frames = nlohmann::json::parse(info.out)["frames"];
  const auto rows = nlohmann::json::parse(slurp(p("s.json")))["steps"];
  ASSERT_EQ(rows.size(), 5u);
  ASSERT_EQ(frames.size(), 5u);
  for (std::size_t t = 0; t < 5; ++t) {
    std::uint64_t expected = frames[t]["bytes"].get<std::uint64_t>();
    if (t % 2 == 0) {  // GOF 2: groups {0, 1}, {2, 3}, {4}
      std::uint64_t payload = 0;
      for (std::size_t k = t; k < std::min<std::size_t>(t + 2, 5); ++k)
        payload += frames[k]["bytes"].get<std::uint64_t>();
      std::uint64_t varint = 1;
      for (std::uint64_t v = payload; v >= 128; v >>= 7) ++varint;
      expected += 4 + varint + 4;
    }
    EXPECT_EQ(rows[t]["bytes"].get<std::uint64_t>(), expected) << "step " << t;
  }
}

TEST_F(Cli, GenEncodeInfoVerifyEvalExportOnTheTornado) {
  ASSERT_EQ(run("gen tornado --size 12 --steps 3 -o " + p("t")).code, 0);
  Result enc =
      run("encode " + p("t") + " -o " + p("t.fvol") + " --normalize max --stats " + p("s.csv"));
  ASSERT_EQ(enc.code, 0) << enc.err;
  EXPECT_NE(enc.out.find("steps=3 functions="), std::string::npos) << enc.out;
  EXPECT_NE(enc.out.find("psnr="), std::string::npos);

  Result info = run("info --json " + p("t.fvol"));
  ASSERT_EQ(info.code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["steps"], 3);
  std::uint64_t sum = 0;
  for (const auto& f : j["frames"]) sum += f["functions"].get<std::uint64_t>();
  EXPECT_EQ(j["functions"].get<std::uint64_t>(), sum);
  EXPECT_EQ(j["input_bytes"].get<std::uint64_t>(), 3u * 12 * 12 * 12 * 4);
  EXPECT_EQ(j["bytes"].get<std::uint64_t>(), fs::file_size(p("t.fvol")));

  // The stats file lists the same per-step counts.
  std::ifstream stats(p("s.csv"));
  std::string line;
  std::getline(stats, line);
  EXPECT_EQ(line.rfind("step,time,frame,mode,new_functions", 0), 0u);
  int rows = 0;
  while (std::getline(stats, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (int c = 0; c < 5; ++c) std::getline(ss, cell, ',');
    EXPECT_EQ(std::stoul(cell), j["frames"][rows]["functions"].get<std::size_t>());
    // e_max_prev (column 8): empty where the step was not measured against the previous one,
    // as info --json says null.
    for (int c = 5; c < 8; ++c) std::getline(ss, cell, ',');
    EXPECT_EQ(cell.empty(), j["frames"][rows]["e_max_prev"].is_null()) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 3);

  Result ver = run("verify " + p("t.fvol") + " " + p("t"));
  EXPECT_EQ(ver.code, 0) << ver.out << ver.err;
  EXPECT_NE(ver.out.find("ok"), std::string::npos);

  // eval at off-grid points, checked against the formula: within e_th of the max, plus the
  // interpolation error of the data between grid points — use grid points to avoid that.
  {
    std::ofstream pts(p("pts.csv"));
    pts << "x,y,z\n";
    for (int i = 0; i < 12; i += 3)
      for (int k = 0; k < 12; k += 4) pts << i / 11.0 << "," << 5 / 11.0 << "," << k / 11.0 << "\n";
  }
  Result ev =
      run("eval " + p("t.fvol") + " --step 2 --points " + p("pts.csv") + " -o " + p("v.csv"));
  ASSERT_EQ(ev.code, 0) << ev.err;
  const auto truth = funcvol::tornado_magnitude(12, 2);
  const double ymax = *std::max_element(truth.begin(), truth.end());
  std::ifstream vals(p("v.csv"));
  std::getline(vals, line);
  int checked = 0;
  while (std::getline(vals, line)) {
    float x, y, z, v;
    ASSERT_EQ(std::sscanf(line.c_str(), "%f,%f,%f,%f", &x, &y, &z, &v), 4) << line;
    const double t = funcvol::tornado_magnitude_at({x, y, z}, 2);
    EXPECT_LT(std::abs(v - t) / ymax, 0.05) << line;
    ++checked;
  }
  EXPECT_EQ(checked, 12);
  // --time at a step's time is that step, byte for byte; between steps it is defined; outside
  // the series' times, or with --step too, one line and exit 1.
  ASSERT_EQ(
      run("eval " + p("t.fvol") + " --time 2 --points " + p("pts.csv") + " -o " + p("vt.csv")).code,
      0);
  EXPECT_EQ(slurp(p("vt.csv")), slurp(p("v.csv")));
  EXPECT_EQ(
      run("eval " + p("t.fvol") + " --time 1.5 --points " + p("pts.csv") + " -o " + p("vh.csv"))
          .code,
      0);
  const Result late =
      run("eval " + p("t.fvol") + " --time 7 --points " + p("pts.csv") + " -o " + p("x.csv"));
  EXPECT_EQ(late.code, 1);
  EXPECT_NE(late.err.find("t.fvol: time 7 is outside the series' times [0, 2]"), std::string::npos)
      << late.err;
  EXPECT_FALSE(fs::exists(p("x.csv")));
  EXPECT_NE(run("eval " + p("t.fvol") + " --time 1 --step 1 --points " + p("pts.csv") + " -o " +
                p("x.csv"))
                .code,
            0);

  // export on the input grid, read back by VTK's own reader.
  Result ex = run("export " + p("t.fvol") + " -o " + p("e.pvd"));
  ASSERT_EQ(ex.code, 0) << ex.err;
  EXPECT_NE(slurp(p("e.pvd")).find("timestep"), std::string::npos);
  fs::path vti;
  for (const auto& e : fs::recursive_directory_iterator(dir_))
    if (e.path().extension() == ".vti" && e.path().string().find("e") != std::string::npos &&
        e.path().parent_path() != fs::path(p("t")))
      vti = e.path();
  ASSERT_FALSE(vti.empty());
  // Every exported step holds the decode, value for value (as float), on the input's grid.
  const funcvol::Sequence decoded = funcvol::read_sequence(p("t.fvol"));
  ASSERT_FALSE(decoded.info.grids.empty());
  for (std::size_t t = 0; t < decoded.size(); ++t) {
    char name[32];
    std::snprintf(name, sizeof name, "e/e_%04zu.vti", t);
    auto reader = vtkSmartPointer<vtkXMLImageDataReader>::New();
    reader->SetFileName(p(name).c_str());
    reader->Update();
    vtkImageData* img = reader->GetOutput();
    int dims[3];
    img->GetDimensions(dims);
    EXPECT_EQ(dims[0], 12);
    EXPECT_EQ(dims[2], 12);
    vtkDataArray* array = img->GetPointData()->GetArray(decoded.info.field.c_str());
    ASSERT_NE(array, nullptr) << name << ": no array '" << decoded.info.field << "'";
    const std::vector<double> expected = decoded.evaluate_grid(t, decoded.info.grids.front());
    ASSERT_EQ(std::size_t(array->GetNumberOfTuples()), expected.size()) << name;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < expected.size(); ++i)
      differ += float(array->GetTuple1(vtkIdType(i))) != float(expected[i]);
    EXPECT_EQ(differ, 0u) << name;
  }
}

TEST_F(Cli, MissingInputFailsWithOneLineNamingItAndLeavesNoOutput) {
  Result r = run("encode " + p("nope.vti") + " -o " + p("x.fvol"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("nope.vti"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(p("x.fvol")));
  EXPECT_EQ(entries(), 0u);
}

TEST_F(Cli, NaNInRawSeriesIsRejectedWithTheFileName) {
  ASSERT_EQ(run("gen gaussians --size 6 --steps 2 -o " + p("g")).code, 0);
  fs::path values;
  for (const auto& e : fs::directory_iterator(p("g")))
    if (e.path().extension() == ".f32" &&
        e.path().filename().string().find("0001") != std::string::npos)
      values = e.path();
  ASSERT_FALSE(values.empty());
  {
    std::fstream f(values, std::ios::in | std::ios::out | std::ios::binary);
    const float nan = std::nanf("");
    f.seekp(40);
    f.write(reinterpret_cast<const char*>(&nan), 4);
  }
  Result r = run("encode " + p("g") + " -o " + p("g.fvol"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("NaN"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(values.filename().string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(p("g.fvol")));
}

TEST_F(Cli, AbsurdOptionsAndExistingOutputsAreRefused) {
  ASSERT_EQ(run("gen gaussians --size 6 --steps 1 -o " + p("g")).code, 0);
  // The library names its option (e_th), the CLI adds the flag that set it.
  const Result error2 = run("encode " + p("g") + " -o " + p("a.fvol") + " --error 2 --gof 0");
  EXPECT_EQ(error2.code, 1);
  EXPECT_NE(error2.err.find("e_th must be in (0, 1), got 2"), std::string::npos) << error2.err;
  EXPECT_NE(error2.err.find("(--error)"), std::string::npos) << error2.err;
  const Result gof0 = run("encode " + p("g") + " -o " + p("a.fvol") + " --gof 0");
  EXPECT_NE(gof0.err.find("gof must be in 1..10^6, got 0 (--gof)"), std::string::npos) << gof0.err;
  EXPECT_NE(run("encode " + p("g") + " -o " + p("a.fvol") + " --error -1").code, 0);
  EXPECT_NE(run("encode " + p("g") + " -o " + p("a.fvol") + " --normalize median").code, 0);
  EXPECT_NE(run("encode " + p("g") + " -o " + p("a.fvol") + " --coarse-to-fine 9").code, 0);
  // An e_th at or under the support cutoff names --error (not the cutoff, which no flag sets); a
  // β too small for λ's codes to reach the data (it fitted no function at all) names its minimum.
  const Result tiny = run("encode " + p("g") + " -o " + p("a.fvol") + " --error 1e-6");
  EXPECT_EQ(tiny.code, 1);
  EXPECT_NE(tiny.err.find("e_th must be above the support cutoff 0.001 ("), std::string::npos)
      << tiny.err;
  EXPECT_NE(tiny.err.find("(--error)"), std::string::npos) << tiny.err;
  const Result beta = run("encode " + p("g") + " -o " + p("a.fvol") + " --quant-budget 1e-9");
  EXPECT_EQ(beta.code, 1);
  EXPECT_NE(beta.err.find("quant_budget must be at least 0.000305 at e_th 0.05"), std::string::npos)
      << beta.err;
  EXPECT_NE(run("gen tornado --size 1 -o " + p("t")).code, 0);
  EXPECT_FALSE(fs::exists(p("a.fvol")));
  // gen again onto the same directory without --force.
  Result again = run("gen gaussians --size 6 --steps 1 -o " + p("g"));
  EXPECT_NE(again.code, 0);
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  ASSERT_EQ(run("encode " + p("g") + " -o " + p("a.fvol")).code, 0);
  const auto before = fs::file_size(p("a.fvol"));
  Result over = run("encode " + p("g") + " -o " + p("a.fvol") + " --error 0.2");
  EXPECT_NE(over.code, 0);
  EXPECT_EQ(fs::file_size(p("a.fvol")), before);
  EXPECT_EQ(run("encode " + p("g") + " -o " + p("a.fvol") + " --error 0.2 --force").code, 0);
}

TEST_F(Cli, CorruptContainerIsACleanError) {
  ASSERT_EQ(run("gen gaussians --size 6 --steps 2 -o " + p("g")).code, 0);
  ASSERT_EQ(run("encode " + p("g") + " -o " + p("a.fvol")).code, 0);
  const auto size = fs::file_size(p("a.fvol"));
  fs::resize_file(p("a.fvol"), size / 2);
  Result r = run("info " + p("a.fvol"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("a.fvol"), std::string::npos) << r.err;
  EXPECT_NE(run("verify " + p("a.fvol") + " " + p("g")).code, 0);
  EXPECT_NE(run("eval " + p("a.fvol") + " --step 0 --points x.csv -o " + p("o.csv")).code, 0);
  EXPECT_FALSE(fs::exists(p("o.csv")));
}

TEST_F(Cli, VerifyFailsWhenTheFileDoesNotMatchTheData) {
  ASSERT_EQ(run("gen tornado --size 10 --steps 1 -o " + p("t")).code, 0);
  ASSERT_EQ(run("gen gaussians --size 10 --steps 1 -o " + p("g")).code, 0);
  ASSERT_EQ(run("encode " + p("g") + " -o " + p("g.fvol")).code, 0);
  // The file remembers its field ("value"); the tornado has "magnitude": a clear error.
  Result wrong_field = run("verify " + p("g.fvol") + " " + p("t"));
  EXPECT_NE(wrong_field.code, 0);
  EXPECT_NE(wrong_field.err.find("value"), std::string::npos) << wrong_field.err;
  // Told which field to read, verify compares the values and reports every step over e_th.
  Result r = run("verify " + p("g.fvol") + " " + p("t") + " --field magnitude");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("OVER"), std::string::npos) << r.out;
}

TEST_F(Cli, SlicePictureIsAPng) {
  ASSERT_EQ(run("gen tornado --size 10 --steps 1 -o " + p("t")).code, 0);
  ASSERT_EQ(run("encode " + p("t") + " -o " + p("t.fvol")).code, 0);
  ASSERT_EQ(run("slice " + p("t.fvol") + " --input " + p("t") + " -o " + p("s.png")).code, 0);
  const std::string png = slurp(p("s.png"));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_NE(run("slice " + p("t.fvol") + " --step 5 -o " + p("s2.png")).code, 0);
  EXPECT_FALSE(fs::exists(p("s2.png")));
}

}  // namespace

TEST_F(Cli, CoarseToFineEncodeVerifiesOnEveryPoint) {
  // verify recomputes every point's error from the file: the coarse levels must not leave any
  // point over e_th (turbulence 32³: a 16³ level first).
  ASSERT_EQ(run("gen turbulence --size 32 --steps 2 -o " + p("t")).code, 0);
  const Result enc = run("encode " + p("t") + " -o " + p("c.fvol") + " --coarse-to-fine 1");
  ASSERT_EQ(enc.code, 0) << enc.err;
  EXPECT_EQ(run("verify " + p("c.fvol") + " " + p("t")).code, 0);
}

TEST_F(Cli, OrientedBasisWritesVersion2AndVerifiesOnEveryPoint) {
  // A DE series (I- and P-frames) with rotated ellipsoids: a version-2 file (--format-version 2)
  // that verify, info, eval and export read back; --format-version 1 gives version 1, and the
  // default is version 7 for either basis.
  ASSERT_EQ(run("gen tornado --size 16 --steps 3 -o " + p("t")).code, 0);
  const Result enc = run("encode " + p("t") + " -o " + p("o.fvol") +
                         " --basis oriented --norm l2 --format-version 2");
  ASSERT_EQ(enc.code, 0) << enc.err;
  EXPECT_EQ(run("verify " + p("o.fvol") + " " + p("t")).code, 0);
  auto version = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    unsigned char b[12] = {};
    in.read(reinterpret_cast<char*>(b), 12);
    return unsigned(b[8]) | unsigned(b[9]) << 8;
  };
  EXPECT_EQ(version(p("o.fvol")), 2u);
  const Result info = run("info " + p("o.fvol") + " --json");
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("\"oriented\""), std::string::npos) << info.out;
  const auto j = nlohmann::json::parse(info.out);
  for (const auto& frame : j["frames"])  // 11 floats per function in version 2
    EXPECT_EQ(frame["function_bytes"].get<std::uint64_t>(),
              44 * frame["functions"].get<std::uint64_t>());
  EXPECT_EQ(run("export " + p("o.fvol") + " --grid 8 -o " + p("o.pvd")).code, 0);
  ASSERT_EQ(run("encode " + p("t") + " -o " + p("a.fvol") + " --format-version 1").code, 0);
  EXPECT_EQ(version(p("a.fvol")), 1u);
  // The quantised layouts of the oriented basis: 9 (the default of either basis), 8 and 7.
  for (unsigned v : {9u, 8u, 7u}) {
    const std::string f = p("o" + std::to_string(v) + ".fvol");
    ASSERT_EQ(run("encode " + p("t") + " -o " + f + " --basis oriented --norm l2" +
                  (v == 9 ? "" : " --format-version " + std::to_string(v)))
                  .code,
              0);
    EXPECT_EQ(version(f), v);
    EXPECT_EQ(run("verify " + f + " " + p("t")).code, 0) << v;
  }
  // Version 8 is the oriented basis's only.
  const Result axis8 = run("encode " + p("t") + " -o " + p("b.fvol") + " --format-version 8");
  EXPECT_EQ(axis8.code, 1) << axis8.err;
  EXPECT_NE(axis8.err.find("8 holds the oriented basis only"), std::string::npos) << axis8.err;
  // Each older layout holds one basis only.
  const Result wrong = run("encode " + p("t") + " -o " + p("b.fvol") + " --format-version 2");
  EXPECT_EQ(wrong.code, 1) << wrong.err;
  EXPECT_NE(wrong.err.find("--format-version"), std::string::npos) << wrong.err;
  const Result budget =
      run("encode " + p("t") + " -o " + p("b.fvol") + " --format-version 1 --quant-budget 0.3");
  EXPECT_EQ(budget.code, 1) << budget.err;
  EXPECT_NE(budget.err.find("--quant-budget"), std::string::npos) << budget.err;
  EXPECT_NE(run("encode " + p("t") + " -o " + p("b.fvol") + " --basis tilted").code, 0);
  EXPECT_FALSE(fs::exists(p("b.fvol")));
}

// --quant-budget 1, the largest the help allows, encodes every step: a P-frame whose e_th is
// below its group's does not carry the group's budget where that would make its β exceed 1 (the
// encoder failed there with "quant_budget must be in [0, 1], got 1.0158", naming an option the
// user had given within range).
TEST_F(Cli, TheLargestQuantBudgetEncodesEveryStep) {
  ASSERT_EQ(run("gen tornado --size 12 --steps 6 -o " + p("t")).code, 0);
  for (const char* basis : {"axis", "oriented"}) {
    const Result r = run("encode " + p("t") + " -o " + p("b.fvol") +
                         " --normalize max --quant-budget 1 --force --basis " + basis);
    ASSERT_EQ(r.code, 0) << basis << ": " << r.err;
    EXPECT_EQ(run("verify " + p("b.fvol") + " " + p("t")).code, 0) << basis;
  }
}

// Without --quant-budget each basis quantises with its own β (codec/sequence.h): 0.5 axis, 0.8
// oriented, stored in META; a β the user gives is kept for either.
TEST_F(Cli, EachBasisHasItsOwnDefaultBudget) {
  ASSERT_EQ(run("gen tornado --size 8 --steps 3 -o " + p("t")).code, 0);
  auto budget = [&](const std::string& flags) {
    const Result r = run("encode " + p("t") + " -o " + p("b.fvol") + " --force " + flags);
    EXPECT_EQ(r.code, 0) << flags << ": " << r.err;
    return nlohmann::json::parse(run("info --json " + p("b.fvol")).out)["quant_budget"]
        .get<double>();
  };
  EXPECT_EQ(budget(""), 0.5);
  EXPECT_EQ(budget("--basis oriented --norm l2"), 0.8);
  EXPECT_EQ(budget("--basis oriented --norm l2 --quant-budget 0.3"), 0.3);
  EXPECT_EQ(budget("--quant-budget 0.7"), 0.7);
}

// Version 9 (the default) is version 7 with a P-frame's scale and statistics as differences: the
// same encode in both reports the same numbers for every frame, in fewer bytes.
TEST_F(Cli, Version9ReportsWhatVersion7DoesInFewerBytes) {
  ASSERT_EQ(run("gen tornado --size 8 --steps 10 --time-scale 0.2 -o " + p("t")).code, 0);
  ASSERT_EQ(run("encode " + p("t") + " -o " + p("v9.fvol") + " --reproducible").code, 0);
  ASSERT_EQ(
      run("encode " + p("t") + " -o " + p("v7.fvol") + " --reproducible --format-version 7").code,
      0);
  const Result i9 = run("info " + p("v9.fvol") + " --json"),
               i7 = run("info " + p("v7.fvol") + " --json");
  ASSERT_EQ(i9.code, 0) << i9.err;
  ASSERT_EQ(i7.code, 0) << i7.err;
  const auto j9 = nlohmann::json::parse(i9.out), j7 = nlohmann::json::parse(i7.out);
  EXPECT_EQ(j9["format_version"], 9);
  EXPECT_EQ(j7["format_version"], 7);
  ASSERT_EQ(j9["frames"].size(), 10u);
  ASSERT_EQ(j7["frames"].size(), 10u);
  int p_frames = 0;
  for (std::size_t t = 0; t < 10; ++t) {
    const auto &a = j9["frames"][t], &b = j7["frames"][t];
    for (const char* key : {"scale", "e_max", "e_rms", "e_max_prev", "e_rms_prev", "seconds",
                            "functions", "kind", "met_threshold"})
      EXPECT_EQ(a[key], b[key]) << "frame " << t << ", " << key;
    if (a["frame"] == "P") {
      ++p_frames;
      EXPECT_LT(a["bytes"].get<int>(), b["bytes"].get<int>()) << "frame " << t;
    }
  }
  EXPECT_GT(p_frames, 0);
  EXPECT_EQ(run("verify " + p("v9.fvol") + " " + p("t")).code, 0);
}

namespace {

// Files of format versions 1 and 2 written by the previous release (fuzz/corpus/container: t4,
// t4e, g4 axis-aligned, t4o oriented) evaluate to exactly the float32 values that release's own
// `eval` wrote (tests/reference/previous_release/, made with funcvol 0.1.0 at commit 4a3a74d).
TEST_F(Cli, FilesOfThePreviousReleaseEvaluateBitForBit) {
  const fs::path source = FUNCVOL_SOURCE_DIR;
  const fs::path ref = source / "tests/reference/previous_release";
  // That release read the CSV's points as float32 (today's readers keep float64): the same
  // float32 points, as an .f32 file, are what it evaluated at.
  {
    std::ifstream csv(ref / "points.csv");
    std::ofstream f32(p("points.f32"), std::ios::binary);
    std::string line;
    std::getline(csv, line);  // x,y,z
    while (std::getline(csv, line)) {
      std::stringstream cells(line);
      std::string cell;
      while (std::getline(cells, cell, ',')) {
        const float v = std::strtof(cell.c_str(), nullptr);
        f32.write(reinterpret_cast<const char*>(&v), sizeof v);
      }
    }
  }
  for (const char* name : {"t4", "t4o", "t4e", "g4"})
    for (int step : {0, 2}) expect_release_values(name, step, ref, p("points.f32"));
}

// Quantised files of format versions 3, 6 and 7 (fuzz/corpus/container: t4q axis and t4qo
// oriented, version 3; t5v6 and t5v7 axis; t5o7 oriented, version 7, written by 0.7.0) evaluate
// to exactly the float32 values funcvol 0.7.0's `eval` wrote at tests/reference/release_0.7.0/
// points.f32 (commit 777bc8f: before version 8 changed the oriented basis's steps, so that the
// older rules stay as they were, bit for bit).
TEST_F(Cli, QuantisedFilesOfRelease070EvaluateBitForBit) {
  const fs::path ref = fs::path(FUNCVOL_SOURCE_DIR) / "tests/reference/release_0.7.0";
  for (const char* name : {"t4q", "t4qo"})
    for (int step : {0, 2}) expect_release_values(name, step, ref, ref / "points.f32");
  for (const char* name : {"t5v6", "t5v7", "t5o7"})
    for (int step : {0, 7, 11}) expect_release_values(name, step, ref, ref / "points.f32");
}

// verify's temporal-difference error D(t) = max |(f̂(t) − f̂(t−1)) − (y(t) − y(t−1))| / scale(t):
// at a skip frame f̂(t) = f̂(t−1), so D(t) is max |y(t) − y(t−1)| / max |y(t)| (--normalize max),
// computed here from the generator's own values of a slow tornado.
TEST_F(Cli, VerifyMeasuresTheTemporalDifferenceError) {
  ASSERT_EQ(run("gen tornado --size 8 --steps 6 --time-scale 0.05 -o " + p("h")).code, 0);
  ASSERT_EQ(run("encode " + p("h") + " -o " + p("h.fvol") + " --normalize max").code, 0);
  const Result info = run("info " + p("h.fvol") + " --json");
  ASSERT_EQ(info.code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  const Result ver = run("verify " + p("h.fvol") + " " + p("h"));
  ASSERT_EQ(ver.code, 0) << ver.err;
  auto series = funcvol::generated_series(funcvol::Generator::Tornado, 8, 6, 1, 0.05);
  std::vector<std::vector<float>> y;
  for (std::size_t t = 0; t < 6; ++t) y.push_back(series->read_step(t).values);
  std::stringstream lines(ver.out);
  std::string line;
  std::getline(lines, line);  // the header
  int skips = 0;
  for (std::size_t t = 0; t < 6; ++t) {
    ASSERT_TRUE(std::getline(lines, line));
    std::stringstream cells(line);
    std::size_t step, functions;
    std::string ip, d, psnr;
    double e_max, e_rms, e_max_abs;
    cells >> step >> ip >> functions >> e_max >> e_rms >> e_max_abs >> psnr >> d;
    ASSERT_EQ(step, t) << line;
    if (t == 0) {
      EXPECT_EQ(d, "-");
      continue;
    }
    if (j["frames"][t]["kind"] != "skip") continue;
    ++skips;
    double expected = 0, y_max = 0;
    for (std::size_t i = 0; i < y[t].size(); ++i) {
      expected = std::max(expected, std::abs(double(y[t][i]) - double(y[t - 1][i])));
      y_max = std::max(y_max, std::abs(double(y[t][i])));
    }
    expected /= y_max;
    EXPECT_NEAR(std::stod(d), expected, 2e-6) << line;
  }
  EXPECT_GT(skips, 0) << "no skip frame: the case would test nothing";
  EXPECT_NE(ver.out.find("D(t) mean: I-frames -, P-frames "), std::string::npos) << ver.out;
}

}  // namespace

// `funcvol hierarchy`: Table 2's figures per step and summed, checked against `info` (an
// independent reader of the same file) and against the cases with a known answer.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/cli_support.h"

namespace {

using funcvol::testing::Result;

class HierarchyCli : public funcvol::testing::TempDirTest {
 protected:
  Result run(const std::string& args) { return run_command(std::string(FUNCVOL_CLI) + " " + args); }
  nlohmann::json json(const std::string& args) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json{};
  }
  void SetUp() override {
    TempDirTest::SetUp();
    ASSERT_EQ(run("gen tornado --size 12 --steps 4 -o " + p("t")).code, 0);
    const Result enc = run("encode " + p("t") + " -o " + p("t.fvol") + " --normalize max --gof 2");
    ASSERT_EQ(enc.code, 0) << enc.err;
    info_ = json("info --json " + p("t.fvol"));
  }
  nlohmann::json info_;
};

TEST_F(HierarchyCli, PerStepFiguresSumToTheTotalsAndMatchInfo) {
  const auto j = json("hierarchy --json --max-per-cell 4 " + p("t.fvol"));
  ASSERT_EQ(j["steps"], 4);
  std::uint64_t cells = 0, stored = 0, functions = 0;
  for (std::size_t t = 0; t < 4; ++t) {
    const auto& row = j["per_step"][t];
    EXPECT_EQ(row["functions"], info_["frames"][t]["functions"]) << t;
    EXPECT_GE(row["functions_stored"].get<std::uint64_t>(), row["functions"].get<std::uint64_t>());
    cells += row["cells"].get<std::uint64_t>();
    stored += row["functions_stored"].get<std::uint64_t>();
    functions += row["functions"].get<std::uint64_t>();
  }
  EXPECT_EQ(j["cells"].get<std::uint64_t>(), cells);
  EXPECT_EQ(j["functions_stored"].get<std::uint64_t>(), stored);
  EXPECT_EQ(j["functions"].get<std::uint64_t>(), functions);
  EXPECT_EQ(j["functions"], info_["functions"]);
  // One step alone is that step's row.
  const auto one = json("hierarchy --json --max-per-cell 4 --step 2 " + p("t.fvol"));
  EXPECT_EQ(one["cells"], j["per_step"][2]["cells"]);
  EXPECT_EQ(one["functions_stored"], j["per_step"][2]["functions_stored"]);
}

TEST_F(HierarchyCli, NoSplittingListsEveryFunctionOnce) {
  for (const std::string opts : {"--max-level 0", "--max-per-cell 1000000"}) {
    for (const std::string type : {"bsp", "octree"}) {
      const auto j = json("hierarchy --json --type " + type + " " + opts + " " + p("t.fvol"));
      EXPECT_EQ(j["cells"], 4) << opts;  // one cell per step
      EXPECT_EQ(j["functions_stored"], info_["functions"]) << opts;
    }
  }
}

TEST_F(HierarchyCli, EvaluatedCountsTheWholeGroupLikeTheEncoder) {
  const auto j = json("hierarchy --json --evaluated " + p("t.fvol"));
  for (std::size_t t = 0; t < 4; ++t)
    EXPECT_EQ(j["per_step"][t]["functions"], info_["frames"][t]["evaluated_functions"]) << t;
  const auto one = json("hierarchy --json --evaluated --step 3 " + p("t.fvol"));
  EXPECT_EQ(one["functions"], info_["frames"][3]["evaluated_functions"]);
}

TEST_F(HierarchyCli, BadStepOptionsAndFilesAreOneLineErrors) {
  Result r = run("hierarchy --step 9 " + p("t.fvol"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("t.fvol: --step 9 out of range"), std::string::npos) << r.err;
  r = run("hierarchy --max-level 40 " + p("t.fvol"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--max-level"), std::string::npos) << r.err;
  r = run("hierarchy --type kd " + p("t.fvol"));
  EXPECT_EQ(r.code, 2);
  r = run("hierarchy " + p("missing.fvol"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.fvol"), std::string::npos) << r.err;
}

}  // namespace

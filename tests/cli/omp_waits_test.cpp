// apps/funcvol/omp_waits: the wait policy the OpenMP runtime reports it runs with
// (OMP_DISPLAY_ENV=verbose, printed by the runtime itself at each start), with and without the
// user's own setting.
#include <regex>
#include <string>
#include <vector>

#include "cli_support.h"
#include "omp_waits.h"

using funcvol::testing::Result;
using funcvol::testing::TempDirTest;

namespace {

// Every value the runtime reported for `name` (libgomp: "  NAME = 'VALUE'"; LLVM's:
// "NAME='VALUE'").
std::vector<std::string> reported(const std::string& err, const std::string& name) {
  std::vector<std::string> values;
  const std::regex re("\\b" + name + "\\s*=\\s*'([^']*)'");
  for (auto it = std::sregex_iterator(err.begin(), err.end(), re); it != std::sregex_iterator();
       ++it)
    values.push_back((*it)[1]);
  return values;
}

class OmpWaits : public TempDirTest {
 protected:
  // `funcvol --version` with the OpenMP variables of `env` only (none of the caller's).
  Result version(const std::string& env) {
    return run_command("env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT " + env +
                       " OMP_DISPLAY_ENV=verbose " + FUNCVOL_CLI + " --version");
  }
};

TEST_F(OmpWaits, WithoutAChoiceTheProgramStartsOnceMoreWithFewerSpins) {
  const Result r = version("");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, FUNCVOL_VERSION "\n");  // the arguments reached the second start
  // Two starts, not one and not a loop.
  ASSERT_EQ(reported(r.err, "OMP_WAIT_POLICY").size(), 2u) << r.err;
  const auto spins = reported(r.err, "GOMP_SPINCOUNT");
  if (spins.empty()) GTEST_SKIP() << "not libgomp: GOMP_SPINCOUNT is libgomp's";
  // libgomp: the first start with its default (300,000 in GCC 12), the second with funcvol's.
  ASSERT_EQ(spins.size(), 2u) << r.err;
  EXPECT_NE(spins.front(), funcvol::cli::kOmpSpinCount);
  EXPECT_EQ(spins.back(), funcvol::cli::kOmpSpinCount);
}

TEST_F(OmpWaits, TheUsersPolicyIsKeptAndTheProgramStartsOnce) {
  const Result r = version("OMP_WAIT_POLICY=active");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(reported(r.err, "OMP_WAIT_POLICY"), std::vector<std::string>{"ACTIVE"}) << r.err;
}

TEST_F(OmpWaits, TheUsersSpinCountIsKept) {
  const Result r = version("GOMP_SPINCOUNT=77");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto spins = reported(r.err, "GOMP_SPINCOUNT");
  if (spins.empty()) GTEST_SKIP() << "not libgomp: GOMP_SPINCOUNT is libgomp's";
  EXPECT_EQ(spins, std::vector<std::string>{"77"}) << r.err;
}

}  // namespace

// core/step_selection against lists written out by hand and against a brute-force membership
// test of every step, and its messages.
#include "funcvol/core/step_selection.h"

#include <gtest/gtest.h>

#include <set>

#include "funcvol/core/error.h"

namespace funcvol {
namespace {

using Steps = std::vector<std::size_t>;

TEST(StepSelection, EachFormGivesItsSteps) {
  EXPECT_EQ(parse_steps("3", 10), Steps({3}));
  EXPECT_EQ(parse_steps("2:5", 10), Steps({2, 3, 4, 5}));
  EXPECT_EQ(parse_steps("0:9:4", 10), Steps({0, 4, 8}));
  EXPECT_EQ(parse_steps("7,1:2,0:8:4", 10), Steps({0, 1, 2, 4, 7, 8}));  // sorted, each once
  EXPECT_EQ(parse_steps("4:4", 5), Steps({4}));
  EXPECT_EQ(parse_steps("5:9:18446744073709551615", 10), Steps({5}));  // no wrap-around
}

TEST(StepSelection, AgreesWithMembershipOnEveryStep) {
  // "A:B:S" holds t exactly when A ≤ t ≤ B and (t − A) is a multiple of S.
  const std::size_t n = 60;
  for (std::size_t a = 0; a < n; a += 7)
    for (std::size_t b = a; b < n; b += 11)
      for (std::size_t s = 1; s < 9; s += 3) {
        const std::string text =
            std::to_string(a) + ":" + std::to_string(b) + ":" + std::to_string(s) + ",5";
        std::set<std::size_t> expected{5};
        for (std::size_t t = 0; t < n; ++t)
          if (t >= a && t <= b && (t - a) % s == 0) expected.insert(t);
        EXPECT_EQ(parse_steps(text, n), Steps(expected.begin(), expected.end())) << text;
      }
}

TEST(StepSelection, BadTextIsAnOptionErrorNamingIt) {
  auto message = [](const std::string& text, std::size_t n) {
    try {
      parse_steps(text, n);
    } catch (const OptionError& e) {
      EXPECT_EQ(e.option(), "steps");
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("5:2", 10).find("5:2 runs backwards"), std::string::npos);
  EXPECT_NE(message("0:12", 10).find("step 12 is past the last step, 9"), std::string::npos);
  EXPECT_NE(message("0:9:0", 10).find("stride S must be ≥ 1"), std::string::npos);
  EXPECT_NE(message("a:3", 10).find("'a' is not a step number"), std::string::npos);
  EXPECT_NE(message("1,,2", 10).find("'' is not a step number"), std::string::npos);
  EXPECT_NE(message("1:2:3:4", 10).find("more than A:B:S"), std::string::npos);
  EXPECT_NE(message("-1", 10).find("not a step number"), std::string::npos);
  EXPECT_NE(message("99999999999999999999999", 10).find("not a step number"), std::string::npos);
  EXPECT_NE(message("", 10).find("is empty"), std::string::npos);
}

}  // namespace
}  // namespace funcvol

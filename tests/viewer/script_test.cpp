// Viewer scripts: every command parses to its verb and numbers; a mistake is refused with the
// file and line named before anything runs; `wait` holds the rest back.
#include "script.h"

#include <gtest/gtest.h>

#include "funcvol/core/error.h"

namespace funcvol::viewer {
namespace {

std::string problem(const std::string& text) {
  try {
    parse_script_text(text, "s.txt", 5);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ViewerScript, ParsesCommandsWithTheirArgumentsAndSkipsComments) {
  const auto c = parse_script_text(
      "# a test\n\nstep 3\nmethod slice\nhierarchy octree\ncache 64\ncache off\n"
      "range 0.5 2\nrange auto\ndrag 10 100 -20\n  screenshot out.png  \nquit\n",
      "s.txt", 5);
  ASSERT_EQ(c.size(), 10u);
  EXPECT_EQ(c[0].verb, "step");
  EXPECT_EQ(c[0].line, 3);
  EXPECT_EQ(c[0].numbers, std::vector<double>{3});
  EXPECT_EQ(c[1].words, std::vector<std::string>{"slice"});
  EXPECT_EQ(c[3].numbers, std::vector<double>{64});
  EXPECT_TRUE(c[4].numbers.empty());
  EXPECT_EQ(c[5].numbers, (std::vector<double>{0.5, 2}));
  EXPECT_TRUE(c[6].numbers.empty());
  EXPECT_EQ(c[7].numbers, (std::vector<double>{10, 100, -20}));
  EXPECT_EQ(c[8].words, std::vector<std::string>{"out.png"});
  EXPECT_EQ(c[9].verb, "quit");
}

TEST(ViewerScript, MistakesNameTheFileAndLine) {
  EXPECT_EQ(problem("step 1\nfly away\n").rfind("s.txt:2: unknown command 'fly'", 0), 0u);
  EXPECT_NE(problem("step 5").find("s.txt:1: step: step 5 is not one of the file's steps 0..4"),
            std::string::npos);
  EXPECT_NE(problem("step 1.5").find("s.txt:1"), std::string::npos);
  EXPECT_NE(problem("method fast").find("raycast or slice"), std::string::npos);
  EXPECT_NE(problem("samples x").find("expected 1 number"), std::string::npos);
  EXPECT_NE(problem("samples 0").find("1..65536"), std::string::npos);
  EXPECT_NE(problem("range 2 1").find("LO must be below HI"), std::string::npos);
  EXPECT_NE(problem("screenshot").find("one file name"), std::string::npos);
  EXPECT_NE(problem("quit now").find("no arguments"), std::string::npos);
  EXPECT_NE(problem("elevation 90").find("(-90, 90)"), std::string::npos);
  EXPECT_THROW(parse_script("/nonexistent/script.txt", 5), Error);
}

TEST(ViewerScript, RunnerHoldsCommandsBackWhileWaiting) {
  ScriptRunner r(parse_script_text("wait 1\nstatus\n", "s", 1));
  const ScriptCommand* c = r.next(0);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->verb, "wait");
  r.wait_until(1.0);
  EXPECT_EQ(r.next(0.5), nullptr);
  ASSERT_TRUE(r.next(1.0));
  EXPECT_TRUE(r.done());
  EXPECT_EQ(r.next(2.0), nullptr);
}

}  // namespace
}  // namespace funcvol::viewer

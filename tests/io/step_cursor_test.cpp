// io/step_cursor: the frames a step needs (paper Eq. 2: T_I(t) … t) and nothing before them,
// checked against the whole sequence read at once, on a file of I P P I P I frames.
#include "funcvol/io/step_cursor.h"

#include <gtest/gtest.h>

#include <cstring>

#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "io/container_fixture.h"

namespace funcvol {
namespace {

using test::awkward_sequence;
using test::TempDir;

bool same_functions(const std::vector<Gaussian>& a, const std::vector<Gaussian>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Gaussian)) == 0);
}

TEST(StepCursor, HoldsTheFunctionsFromEachStepsIFrameOnAndFreesTheRest) {
  TempDir dir;
  const Sequence whole = awkward_sequence();  // I P P I P I
  write_sequence(dir / "s.fvol", whole, false);
  StepCursor cursor(dir / "s.fvol");
  ASSERT_EQ(cursor.steps(), whole.size());
  for (std::size_t t = 0; t < whole.size(); ++t) {
    const Sequence& s = cursor.advance(t);
    ASSERT_EQ(s.size(), t + 1);
    EXPECT_EQ(s.iframe_of(t), whole.iframe_of(t));
    EXPECT_TRUE(same_functions(s.functions_for(t), whole.functions_for(t))) << "step " << t;
    for (std::size_t i = 0; i <= t; ++i) {
      EXPECT_EQ(s.frames[i].time, whole.frames[i].time);  // every frame keeps its stats
      if (i < whole.iframe_of(t))
        EXPECT_TRUE(s.frames[i].functions.empty()) << "frame " << i << " at step " << t;
      else
        EXPECT_TRUE(same_functions(s.frames[i].functions, whole.frames[i].functions));
    }
  }
}

TEST(StepCursor, KeepsARangeAndRefusesStepsItHasFreedOrDoesNotHold) {
  TempDir dir;
  const Sequence whole = awkward_sequence();
  write_sequence(dir / "s.fvol", whole, false);
  StepCursor cursor(dir / "s.fvol");
  // Steps 1..4 need frames 0 (T_I(1)) to 4: nothing is freed, though frame 3 is an I-frame.
  const Sequence& s = cursor.advance(4, 1);
  for (std::size_t i = 0; i <= 4; ++i)
    EXPECT_TRUE(same_functions(s.frames[i].functions, whole.frames[i].functions)) << i;
  EXPECT_TRUE(read_sequence_through(dir / "s.fvol", 4).frames[0].functions.empty());
  (void)cursor.advance(4, 4);  // T_I(4) = 3: frames 0..2 go
  EXPECT_TRUE(cursor.sequence().frames[0].functions.empty());
  EXPECT_THROW((void)cursor.advance(4, 1), Error);  // frame 0 is gone
  EXPECT_THROW((void)cursor.advance(3, 4), Error);  // keep after last
  try {
    (void)cursor.advance(6, 6);
    ADD_FAILURE() << "step 6 of 6 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.fvol: step 6 out of range"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace funcvol

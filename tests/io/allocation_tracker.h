// Test-only: records the largest single allocation made through the global operator new while
// armed, to show that a corrupt count read from a file is refused before anything is sized by it.
// The replacement operators live in allocation_tracker_test.cpp, their own translation unit, so
// GCC cannot inline them into callers and mistake malloc/free for mismatched new/delete.
#pragma once
#include <cstddef>

namespace funcvol::test {

class LargestAllocation {
 public:
  LargestAllocation();   // starts recording
  ~LargestAllocation();  // stops
  LargestAllocation(const LargestAllocation&) = delete;
  LargestAllocation& operator=(const LargestAllocation&) = delete;
  std::size_t bytes() const;  // the largest single request seen so far
};

}  // namespace funcvol::test

// The allocation tracker used by container_corruption_test, and a check that it sees allocations
// at all (otherwise "allocated less than 1 MiB" would pass vacuously).
#include "io/allocation_tracker.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

namespace {
std::atomic<bool> g_armed{false};
std::atomic<std::size_t> g_largest{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_armed.load(std::memory_order_relaxed)) {
    std::size_t seen = g_largest.load(std::memory_order_relaxed);
    while (size > seen && !g_largest.compare_exchange_weak(seen, size)) {
    }
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// The nothrow form too (std::stable_sort's buffer): its default would pair a sanitizer's
// allocation with our free().
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return operator new(size);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace funcvol::test {

LargestAllocation::LargestAllocation() {
  g_largest = 0;
  g_armed = true;
}
LargestAllocation::~LargestAllocation() { g_armed = false; }
std::size_t LargestAllocation::bytes() const { return g_largest; }

namespace {

TEST(LargestAllocation, SeesAVectorsBuffer) {
  LargestAllocation tracker;
  std::vector<char> buffer(3 << 20);
  EXPECT_GE(tracker.bytes(), buffer.size());
}

TEST(LargestAllocation, RecordsNothingBeforeItStarts) {
  std::vector<char> before(5 << 20);
  LargestAllocation tracker;
  EXPECT_LT(tracker.bytes(), before.size());
}

}  // namespace
}  // namespace funcvol::test

// core/size_limits: sizes that come from a file or a flag are checked before anything is allocated
// from them. Products of counts are computed with overflow checks (a grid of 2²¹ × 2²¹ × 2²² nodes
// wraps a 64-bit size to 0), and an allocation estimate is compared with a memory budget, so a
// crafted or careless input ends in one line naming what it asked for, not in a crash, a hang or
// the kernel's OOM killer. Knows nothing of files or flags: callers name the thing being sized.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace funcvol {

// a·b, or nothing when it does not fit in 64 bits.
std::optional<std::uint64_t> checked_mul(std::uint64_t a, std::uint64_t b);
// a + b, or nothing when it does not fit in 64 bits.
std::optional<std::uint64_t> checked_add(std::uint64_t a, std::uint64_t b);
// dims[0]·dims[1]·dims[2]; throws Error "WHAT: N×M×K nodes overflow 64 bits" when it does not
// fit and "WHAT: dimension D is negative" for a negative one.
std::uint64_t grid_node_count(const std::array<int, 3>& dims, const std::string& what);

// Three significant digits: "1.50 GiB", "11.7 GiB", "512 MiB", "17 bytes".
std::string byte_size_text(std::uint64_t bytes);
// Parses "8G", "512M", "1.5GiB", "1000000" (bytes) into bytes; nothing when it does not parse or
// is not positive. Suffixes K, M, G, T (optionally followed by "iB" or "B") are powers of 1024.
std::optional<std::uint64_t> parse_byte_size(const std::string& text);

// The most memory one allocation-heavy step (a grid, a cache, an image, a tree) may ask for.
struct MemoryBudget {
  std::uint64_t limit_bytes = 0;      // 0: machine_default()
  std::string source = "max_memory";  // where a user raises it, for the message ("--max-memory")

  // Half of the machine's physical memory (at least 256 MiB): room for the rest of the process
  // and for the system, and far below what would make the kernel kill us.
  static std::uint64_t machine_default();
  std::uint64_t limit() const { return limit_bytes > 0 ? limit_bytes : machine_default(); }
  // Throws Error "WHAT needs 32 GiB, more than the memory limit of 12 GiB (SOURCE)"
  // when bytes (nothing: the size overflowed 64 bits) exceeds the limit.
  void require(std::optional<std::uint64_t> bytes, const std::string& what) const;
};

}  // namespace funcvol

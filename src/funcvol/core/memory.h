// core/memory: the process's peak resident memory, for reports (encode --stats, benchmarks).
#pragma once
#include <cstdint>

namespace funcvol {

// Peak resident set size of this process so far, in bytes (getrusage); 0 where unknown.
std::uint64_t peak_resident_bytes();

}  // namespace funcvol

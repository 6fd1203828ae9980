// core/parallel: deterministic data-parallel loops. Work is cut into blocks whose size does not
// depend on the thread count, and reductions combine block results in block order, so every
// result is bit-identical for any --threads value.
#pragma once
#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace funcvol {

// Number of threads to use: 0 means all hardware threads.
int resolve_threads(int requested);
// The team size of a loop called with threads == 0 is OpenMP's own setting for the calling thread
// (its nthreads ICV: OMP_NUM_THREADS, else all cores); funcvol keeps no thread state of its own.
// set_default_threads(n) sets that ICV for the calling thread (0: all hardware threads), as the
// CLI's --threads N does; options structs with a `threads` field override it per call.
void set_default_threads(int threads);
int default_threads();

inline constexpr std::size_t kParallelBlock = 4096;

// Calls body(begin, end, block_index) for consecutive blocks of [0, n).
template <class Body>
void parallel_blocks(std::size_t n, Body&& body, std::size_t block = kParallelBlock,
                     int threads = 0) {
  if (n == 0) return;
  const long blocks = static_cast<long>((n + block - 1) / block);
  const int t = threads > 0 ? threads : default_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(t) if (t > 1 && blocks > 1)
  for (long b = 0; b < blocks; ++b) {
    std::size_t begin = static_cast<std::size_t>(b) * block;
    body(begin, std::min(n, begin + block), static_cast<std::size_t>(b));
  }
}

// Map each block to a T, then fold the block results in block order (deterministic).
template <class T, class Map, class Fold>
T parallel_reduce(std::size_t n, T init, Map&& map, Fold&& fold, std::size_t block = kParallelBlock,
                  int threads = 0) {
  // One result per block in a vector<T>: vector<bool> packs bits, and threads writing
  // neighbouring blocks' bits would race.
  static_assert(!std::is_same_v<T, bool>, "parallel_reduce: reduce over int, not bool");
  const std::size_t blocks = (n + block - 1) / block;
  std::vector<T> partial(blocks, init);
  parallel_blocks(
      n, [&](std::size_t b0, std::size_t b1, std::size_t bi) { partial[bi] = map(b0, b1); }, block,
      threads);
  T acc = init;
  for (const T& p : partial) acc = fold(acc, p);
  return acc;
}

}  // namespace funcvol

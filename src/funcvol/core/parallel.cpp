#include "funcvol/core/parallel.h"

#include <omp.h>

#include <thread>

namespace funcvol {

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

void set_default_threads(int threads) { omp_set_num_threads(resolve_threads(threads)); }

int default_threads() { return omp_get_max_threads(); }

}  // namespace funcvol

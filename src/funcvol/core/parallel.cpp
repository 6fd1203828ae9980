#include "funcvol/core/parallel.h"

#include <omp.h>

#include <thread>

namespace funcvol {

namespace {
int g_default_threads = 0;
}

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

void set_default_threads(int threads) { g_default_threads = resolve_threads(threads); }

int default_threads() {
  if (g_default_threads <= 0) g_default_threads = resolve_threads(0);
  return g_default_threads;
}

}  // namespace funcvol

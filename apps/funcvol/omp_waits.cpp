// apps/funcvol/omp_waits: see the header.
#include "omp_waits.h"

#include <unistd.h>

#include <cstdlib>

namespace funcvol::cli {

void reexec_with_omp_waits(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  if (setenv("GOMP_SPINCOUNT", kOmpSpinCount, 0) != 0) return;
  execv("/proc/self/exe", argv);  // returns only on failure
}

}  // namespace funcvol::cli

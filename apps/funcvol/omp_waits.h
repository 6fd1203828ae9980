// apps/funcvol/omp_waits: how an idle OpenMP thread waits, chosen before the OpenMP runtime
// starts. libgomp's default spins ~300,000 times at every barrier before it sleeps: fastest on
// cores nobody else uses, and many times slower on cores shared with another process — two
// encodes of the tornado at once on 2 cores took 69 s each instead of 5 alone
// (bench/shared_cores.sh), since funcvol's loops are many short parallel regions. (mpirun binds
// each rank to its cores, and libgomp spins briefly where it has more threads than those: 2 ranks
// × 2 threads on 2 cores were not slowed.) Spinning 1,000 times and then sleeping costs ~4 %
// alone and keeps two encodes under a fair share; sleeping at once (OMP_WAIT_POLICY=passive)
// shares a little better and costs 6–10 % alone.
// The runtime reads its environment once, while the program loads, before main(); so where the
// user chose nothing (neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT is set) funcvol sets
// GOMP_SPINCOUNT and executes itself again, once, with the same arguments. A user's setting is
// kept as it is (GOMP_SPINCOUNT=300000: the runtime's default, for cores of one's own).
#pragma once

namespace funcvol::cli {

// The spins set where the user chose none (libgomp's GOMP_SPINCOUNT; bench/shared_cores.sh).
inline constexpr const char* kOmpSpinCount = "1000";

// Call first in main(). Returns only when the environment already holds a choice (the user's, or
// ours after the re-execution) or when re-executing failed (the program then goes on with the
// runtime's default; its children see the setting).
void reexec_with_omp_waits(char** argv);

}  // namespace funcvol::cli

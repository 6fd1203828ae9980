// The MPI job a `funcvol encode` process runs in when started by mpirun/mpiexec: the transport of
// codec/distributed_encode over MPI point-to-point messages, plus the job's end (barrier, abort).
// Only this file's .cpp includes <mpi.h>; the library knows nothing of MPI. Built without MPI
// (FUNCVOL_MPI=OFF, or no MPI found), join_mpi_job refuses to run as one of several ranks instead
// of letting every rank encode the whole series into the same file.
#pragma once
#include <memory>

#include "funcvol/codec/distributed_encode.h"

namespace funcvol::cli {

class MpiJob : public RankTransport {
 public:
  // Waits for every rank (after rank 0 has written its output).
  virtual void barrier() = 0;
  // Ends every rank of the job with exit status `code` (MPI_Abort); flushes stdout/stderr first.
  [[noreturn]] virtual void abort(int code) = 0;
  // A failed worker waits here for rank 0 to abort the job.
  [[noreturn]] virtual void wait_for_abort() = 0;
};

// The job this process belongs to (MPI_Init), or nullptr when it was not started by an MPI
// launcher. Throws Error when started as one of several ranks by a build without MPI.
std::unique_ptr<MpiJob> join_mpi_job();

}  // namespace funcvol::cli

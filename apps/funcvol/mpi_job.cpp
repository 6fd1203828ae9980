#include "mpi_job.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "funcvol/core/error.h"

#ifdef FUNCVOL_HAVE_MPI
#include <mpi.h>
#endif

namespace funcvol::cli {

namespace {

// Ranks in the job, from the launcher's environment (OpenMPI, PMIx, MPICH/Hydra); 0 when this
// process was not started by one.
int launcher_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name)) return std::max(1, std::atoi(v));
  if (std::getenv("PMIX_RANK")) return 1;
  return 0;
}

#ifdef FUNCVOL_HAVE_MPI

class OpenMpiJob final : public MpiJob {
 public:
  OpenMpiJob() {
    int provided = 0;
    // OpenMP threads compute; only the main thread calls MPI.
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~OpenMpiJob() override {
    complete_sends(true);
    MPI_Finalize();
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  // Non-blocking: a frame larger than the eager limit would otherwise hold the worker until rank 0
  // next looks for messages (between its own steps). The bytes stay alive until MPI is done.
  void send(int to, int tag, std::span<const std::uint8_t> bytes) override {
    if (bytes.size() > std::size_t(1) << 30)
      throw Error("message of " + std::to_string(bytes.size()) + " bytes is too large for MPI");
    complete_sends(false);
    outgoing_.push_back({MPI_REQUEST_NULL, {bytes.begin(), bytes.end()}});
    Outgoing& o = outgoing_.back();
    MPI_Isend(o.bytes.data(), int(o.bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD, &o.request);
  }
  Message receive() override {
    complete_sends(false);
    MPI_Status status;
    MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    return take(status);
  }
  std::optional<Message> poll() override {
    complete_sends(false);
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) return std::nullopt;
    return take(status);
  }
  void barrier() override {
    complete_sends(true);
    MPI_Barrier(MPI_COMM_WORLD);
  }
  [[noreturn]] void abort(int code) override {
    std::fflush(stdout);
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, code);
    std::_Exit(code);  // MPI_Abort does not return; in case an implementation does
  }
  [[noreturn]] void wait_for_abort() override {
    // Rank 0 learns of the failure at its next receive and aborts the job, ending this process.
    for (;;) {
      Message m = receive();
      (void)m;
    }
  }

 private:
  struct Outgoing {
    MPI_Request request;
    std::vector<std::uint8_t> bytes;
  };
  Message take(const MPI_Status& status) {
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    Message m;
    m.from = status.MPI_SOURCE;
    m.tag = status.MPI_TAG;
    m.bytes.resize(std::size_t(count));
    MPI_Recv(m.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    return m;
  }
  void complete_sends(bool all) {
    while (!outgoing_.empty()) {
      int done = 0;
      if (all) {
        MPI_Wait(&outgoing_.front().request, MPI_STATUS_IGNORE);
        done = 1;
      } else {
        MPI_Test(&outgoing_.front().request, &done, MPI_STATUS_IGNORE);
      }
      if (!done) return;
      outgoing_.pop_front();
    }
  }

  int rank_ = 0, size_ = 1;
  std::deque<Outgoing> outgoing_;  // in send order; reaped from the front
};

#endif

}  // namespace

std::unique_ptr<MpiJob> join_mpi_job() {
  const int ranks = launcher_ranks();
  if (ranks == 0) return nullptr;
#ifdef FUNCVOL_HAVE_MPI
  return std::make_unique<OpenMpiJob>();
#else
  if (ranks > 1)
    throw Error("started as one of " + std::to_string(ranks) +
                " MPI ranks, but this funcvol was built without MPI (cmake -DFUNCVOL_MPI=ON with "
                "libopenmpi-dev installed); run it without mpirun");
  return nullptr;
#endif
}

}  // namespace funcvol::cli

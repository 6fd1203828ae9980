// codec/distributed_encode: one series encoded by P workers ("ranks": MPI processes in the CLI,
// threads in tests) that together make exactly the frames of encode_series. The series splits at
// its forced mode-3 steps into independent groups (codec/group_plan); each rank encodes its groups
// with a TemporalEncoder started at the group's first step, reading only those steps, and sends
// the frames to rank 0, which hands them to the callbacks in step order — so the caller writes one
// .fvol, byte-identical to a single-process encode with EncodeOptions::smooth_iframes off (an
// I-frame's smoothing needs the step before it, which another rank encodes: a distributed encode
// never smooths, whatever the option says). The transport is a small interface; this
// module knows nothing of MPI, files or the CLI.
//
// Memory: a rank starts group g only when fewer than `lookahead_groups` groups separate g from the
// groups already handed on, so rank 0 buffers the frames of at most that many groups (each ≤ GOF
// frames of functions, never samples), whatever the length of the series. Each rank holds one
// step's samples at a time, as encode_series does.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "funcvol/codec/encoder.h"
#include "funcvol/codec/group_plan.h"

namespace funcvol {

// What callbacks.warning is told, once, when smooth_iframes is on, the encoding is DE and the
// series has more than one group: the file is not the one a single process writes by default.
inline constexpr const char* kUnsmoothedWarning =
    "ranks encode groups apart, so no I-frame is smoothed towards the step before it: the file is "
    "what one process writes with --no-smooth-iframes (its I-frames may jump more: D(t))";

class RankTransport {
 public:
  struct Message {
    int from = 0;
    int tag = 0;
    std::vector<std::uint8_t> bytes;
  };
  virtual ~RankTransport() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Messages from one rank to another arrive in the order they were sent.
  virtual void send(int to, int tag, std::span<const std::uint8_t> bytes) = 0;
  // Blocks until a message for this rank arrives (from any rank).
  virtual Message receive() = 0;
  // The next message if one has arrived, without blocking.
  virtual std::optional<Message> poll() = 0;
};

struct DistributedOptions {
  GroupAssignment assignment = GroupAssignment::RoundRobin;
  int lookahead_groups = 0;  // 0 = 2 × ranks: every rank can work ahead by about two groups
  void validate() const;
};

struct DistributedSummary {
  EncodeSummary summary;                // rank 0: as encode_series' (peak memory: max over ranks)
  std::size_t max_buffered_frames = 0;  // rank 0: most frames waiting for an earlier step
};

// Collective: every rank calls it with the same input and options. Rank 0 reads step 0 (the
// metadata and unit domain come from it, as in encode_series), calls callbacks.begin, then
// callbacks.frame for every step in order, and returns the summary; other ranks call no callbacks.
// Exceptions propagate on the rank where they happen. A worker's caller passes its exception's
// text to report_worker_error, for rank 0 to throw as Error("rank R: text"); then the job must be
// ended (MPI_Abort) by rank 0's caller: the other ranks may be blocked waiting for the failed one.
DistributedSummary encode_series_distributed(Series& series, const EncodeOptions& options,
                                             const EncodeCallbacks& callbacks,
                                             RankTransport& transport,
                                             const DistributedOptions& distributed = {});

// On a worker (rank > 0): tells rank 0 that this rank failed, whatever it was doing — inside
// encode_series_distributed or before it (opening the input). Rank 0 throws it at its next receive.
void report_worker_error(RankTransport& transport, const std::string& what);

}  // namespace funcvol

// codec/group_plan: where a series splits into groups of steps that encode independently of each
// other, and which of P workers (MPI ranks) encodes which group. Paper §3.2: every GOF-th step is a
// forced mode-3 I-frame and the temporal encoder keeps nothing across it, so the steps
// [g·GOF, (g+1)·GOF) of group g depend only on their own samples (with --temporal ie every step is
// its own group). Encoding the groups apart and concatenating the frames in step order gives the
// same frames, bit for bit, as one encoder running through the series. Knows nothing of transport.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "funcvol/codec/sequence.h"

namespace funcvol {

struct StepGroup {
  std::size_t begin = 0;  // a forced mode-3 step
  std::size_t end = 0;    // one past the last step
};

enum class GroupAssignment : std::uint8_t {
  RoundRobin,  // group g → worker g mod P: the workers advance through the series together, so
               // the in-order writer buffers few frames (the default)
  Blocks,  // contiguous runs of ⌈G/P⌉ groups: each worker reads one contiguous range of steps
};
template <>
struct EnumNames<GroupAssignment> {
  static constexpr std::array<std::string_view, 2> names{"round-robin", "blocks"};
};

class GroupPlan {
 public:
  GroupPlan(std::size_t steps, const EncoderSettings& settings, int workers,
            GroupAssignment assignment = GroupAssignment::RoundRobin);

  const std::vector<StepGroup>& groups() const { return groups_; }
  int workers() const { return workers_; }
  int owner(std::size_t group) const;
  // Group index of a step.
  std::size_t group_of(std::size_t step) const { return step / group_size_; }
  // The groups of one worker, in increasing order.
  std::vector<std::size_t> groups_of(int worker) const;

 private:
  std::vector<StepGroup> groups_;
  std::size_t group_size_ = 1;
  int workers_ = 1;
  GroupAssignment assignment_;
};

}  // namespace funcvol

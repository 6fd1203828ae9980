#include "funcvol/codec/group_plan.h"

#include <algorithm>
#include <string>

#include "funcvol/core/error.h"

namespace funcvol {

GroupPlan::GroupPlan(std::size_t steps, const EncoderSettings& settings, int workers,
                     GroupAssignment assignment)
    : workers_(workers), assignment_(assignment) {
  if (workers < 1) throw Error("need at least one worker, got " + std::to_string(workers));
  if (settings.gof < 1)
    throw OptionError("gof", "must be at least 1, got " + std::to_string(settings.gof));
  // The forced mode-3 steps of TemporalEncoder::encode: t = 0, t mod GOF = 0, every step for ie.
  group_size_ = settings.temporal == Temporal::IE ? 1 : std::size_t(settings.gof);
  for (std::size_t b = 0; b < steps; b += group_size_)
    groups_.push_back({b, std::min(steps, b + group_size_)});
}

int GroupPlan::owner(std::size_t group) const {
  if (assignment_ == GroupAssignment::RoundRobin) return int(group % std::size_t(workers_));
  const std::size_t per = (groups_.size() + std::size_t(workers_) - 1) / std::size_t(workers_);
  return int(group / std::max<std::size_t>(1, per));
}

std::vector<std::size_t> GroupPlan::groups_of(int worker) const {
  std::vector<std::size_t> mine;
  for (std::size_t g = 0; g < groups_.size(); ++g)
    if (owner(g) == worker) mine.push_back(g);
  return mine;
}

}  // namespace funcvol

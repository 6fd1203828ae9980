#include "funcvol/io/step_cursor.h"

#include <fmt/format.h>

#include <algorithm>

#include "funcvol/core/error.h"

namespace funcvol {

StepCursor::StepCursor(const std::filesystem::path& file) : reader_(file) {
  sequence_.info = reader_.info();
}

const Sequence& StepCursor::advance(std::size_t last, std::size_t keep) {
  const std::string name = reader_.path().string();
  if (last >= reader_.frame_count())
    throw Error(fmt::format("{}: step {} out of range ({})", name, last,
                            steps_held_text(reader_.frame_count())));
  if (keep > last) throw Error(fmt::format("{}: step {} after step {}", name, keep, last));
  if (keep < keep_)
    throw Error(
        fmt::format("{}: step {} needs frames freed already (the cursor holds steps from "
                    "{} on; steps are read in increasing order)",
                    name, keep, keep_));
  while (sequence_.frames.size() <= last) {
    const std::size_t i = sequence_.frames.size();
    sequence_.frames.push_back(reader_.read_frame(i));
    // An I-frame at or before `keep` ends what the frames before it were needed for: free them as
    // they are passed, so that reading far into a series holds one group, not all of it.
    if (i <= keep && sequence_.frames[i].type == FrameType::I) free_before(i);
  }
  free_before(sequence_.iframe_of(keep));  // T_I(keep), when it was read by an earlier call
  return sequence_;
}

void StepCursor::free_before(std::size_t frame) {
  for (std::size_t i = keep_; i < frame; ++i) sequence_.frames[i].functions = {};
  keep_ = std::max(keep_, frame);
}

}  // namespace funcvol

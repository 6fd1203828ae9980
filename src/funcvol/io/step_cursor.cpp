#include "funcvol/io/step_cursor.h"

#include <fmt/format.h>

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
  sequence_.frames.reserve(last + 1);
  while (sequence_.frames.size() <= last)
    sequence_.frames.push_back(reader_.read_frame(sequence_.frames.size()));
  // T_I(keep): frames before it are never needed again.
  const std::size_t iframe = sequence_.iframe_of(keep);
  if (iframe < keep_)
    throw Error(
        fmt::format("{}: step {} needs frames from step {} on, freed already (steps are "
                    "read in increasing order)",
                    name, keep, iframe));
  for (std::size_t i = keep_; i < iframe; ++i) sequence_.frames[i].functions = {};
  keep_ = iframe;
  return sequence_;
}

}  // namespace funcvol

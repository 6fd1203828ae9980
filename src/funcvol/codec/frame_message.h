// codec/frame_message: one encoded step — its Frame and StepReport — as bytes, for handing frames
// between processes (codec/distributed_encode): the report's figures, then the frame as the
// container stores it (codec/frame_bytes, format version 2, so rotations travel; mode-4 changes
// travel beside it, as integers). Every float
// travels as its bit pattern, so a frame decoded on rank 0 is the frame its worker made, bit for
// bit, and the .fvol written from it is the same file. Not a file format: both ends are the same
// build of funcvol.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "funcvol/codec/encoder.h"

namespace funcvol {

struct StepMessage {
  Frame frame;
  StepReport report;  // report.step is the step index
};

std::vector<std::uint8_t> encode_step_message(const Frame& frame, const StepReport& report);
// Throws Error ("frame message from rank 2: ends early …") on a short or inconsistent message,
// or a frame the container would refuse (codec/frame_bytes frame_problem).
StepMessage decode_step_message(std::span<const std::uint8_t> bytes, const std::string& context);

}  // namespace funcvol

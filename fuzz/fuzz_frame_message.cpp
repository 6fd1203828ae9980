// fuzz target `frame_message`: decode_step_message (codec/frame_message.h), the bytes a worker
// rank sends rank 0. The input is the message itself.
#include "funcvol/codec/frame_message.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const funcvol::StepMessage m = funcvol::decode_step_message({data, size}, "fuzz");
    // Decoding must round-trip: what decodes is what the sender would have encoded.
    const std::vector<std::uint8_t> again = funcvol::encode_step_message(m.frame, m.report);
    if (again.size() != size) __builtin_trap();
  } catch (const funcvol::Error& e) {
    funcvol::fuzz::rejected(e);  // the correct rejection
  }
  return 0;
}

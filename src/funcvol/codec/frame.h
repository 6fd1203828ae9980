// codec/frame: one encoded time step (paper §3.2): an I- or P-frame, the mode that made it, its
// new basis functions, its changes to the functions of the step before (mode 4, format version
// 4) and its error statistics. A plain value; knows nothing of files.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "funcvol/core/gaussian.h"

namespace funcvol {

enum class FrameType : std::uint8_t { I = 0, P = 1 };
// Mode 1: P-frame of the residual (a skip frame when it adds nothing); mode 2: I-frame
// re-optimising f(t−1); mode 3: independent; mode 4: P-frame updating f(t−1)'s functions (the
// prediction–correction of the paper's §6 and the motion vectors of video coding).
enum class Mode : std::uint8_t { Residual = 1, Reoptimise = 2, Independent = 3, Update = 4 };

// A change to function `index` of the list L(t−1) a mode-4 frame applies to: removed, or
// replaced by the function whose quantisation codes differ from the old one's by `delta`
// (docs/FORMAT.md "Change stream"; codec/function_coding resolves it).
struct FunctionChange {
  std::uint32_t index = 0;
  bool removed = false;
  std::array<std::int64_t, 10> delta{};
};

// Per-step measures, normalised by the step's own normalisation (paper Eq. 4–7).
struct FrameStats {
  double e_max_prev = -1;       // Eq. 4; −1 when there is no previous step
  double e_rms_prev = -1;       // Eq. 5
  double e_max_curr = 0;        // Eq. 6, over every input point
  double e_rms_curr = 0;        // Eq. 7
  double seconds = 0;           // encode time of this step
  std::uint64_t points = 0;     // N, input points of the step
  std::uint32_t evaluated = 0;  // functions needed to evaluate the step (I-frame … t)
  bool met_threshold = true;    // false when the function cap stopped the fit above e_th
};

struct Frame {
  FrameType type = FrameType::I;
  Mode mode = Mode::Independent;
  double time = 0;  // the step's time value
  // ValueScaling of this step's values: y_unit = (y − offset) / scale. Evaluation of a step
  // uses the offset and scale of its I-frame (so P-frames add in the same units).
  double offset = 0;
  double scale = 1;
  // The functions this frame appends to L(t) (an I-frame's whole list), in unit coordinates and
  // units of the I-frame's scale.
  std::vector<Gaussian> functions;
  // Mode 4: |L(t−1)| and the changes to it, by increasing index (docs/FORMAT.md "Version 4").
  std::uint32_t base = 0;
  std::vector<FunctionChange> changes;
  // The quantisation error budget b of these functions (core/quantiser.h; format version 3):
  // every function is on b's grid. 0: unquantised float32 parameters (format versions 1 and 2).
  float budget = 0;
  FrameStats stats;
};

}  // namespace funcvol

// codec/frame: one encoded time step (paper §3.2): an I- or P-frame, the mode that made it, its
// new basis functions and its error statistics. A plain value; knows nothing of files.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "funcvol/core/gaussian.h"

namespace funcvol {

enum class FrameType : std::uint8_t { I = 0, P = 1 };
// Mode 1: P-frame of the residual; mode 2: I-frame re-optimising f(t−1); mode 3: independent.
enum class Mode : std::uint8_t { Residual = 1, Reoptimise = 2, Independent = 3 };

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
  std::vector<Gaussian> functions;  // in unit coordinates and units of the I-frame's scale
  // The quantisation error budget b of these functions (core/quantiser.h; format version 3):
  // every function is on b's grid. 0: unquantised float32 parameters (format versions 1 and 2).
  float budget = 0;
  FrameStats stats;
};

}  // namespace funcvol

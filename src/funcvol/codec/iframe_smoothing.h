// codec/iframe_smoothing: no popping at I-frames (issue 14; the paper's §6 names it). An I-frame
// is fitted to Y(t) alone, so its error e(t) = f(t) − f̂(t) is a new pattern, unrelated to the
// e(t − 1) the step before it left, and the decoded field jumps: the temporal-difference error
//   D(t) = max |(f̂(t) − f̂(t − 1)) − (f(t) − f(t − 1))| = max |e(t) − e(t − 1)|
// is larger at I-frames than at P-frames, whose few new functions leave e(t − 1) in place almost
// everywhere. After the I-frame's fit (and its code economy) this adds small functions where
// |e(t) − e(t − 1)| is over a target — in the encoder, the mean D(t) of the P-frames so far — each
// centred on the worst such point, λ taking e(t) there to e(t − 1) (or only to the target's
// edge), σ the size (among a few multiples of the point spacing) and λ that leave the smallest
// |e(t) − e(t − 1)| over its support, and kept only where every point it reaches stays under e_th
// (Fitter::try_add) and none of them ends up worse than the point it was placed for — so the
// frame's max D(t) never rises. The bound still holds on every input point and the frame stays
// decodable alone; it only costs the bytes of those functions (on the tornado 15–37 points per
// I-frame are over the target; ~9 functions bring most under it). Needs e(t − 1) at this step's
// own points: the encoder smooths only where step t − 1 had the same points. Sequential and
// deterministic.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "funcvol/core/gaussian.h"
#include "funcvol/fit/fitter.h"

namespace funcvol {

struct SmoothingReport {
  std::uint32_t functions = 0;       // functions added
  std::uint32_t over_before = 0;     // points with |e(t) − e(t − 1)| over the target, before
  std::uint32_t over_after = 0;      // and after
  double d_before = 0, d_after = 0;  // max |e(t) − e(t − 1)| over all points, normalised units
  std::string summary() const;       // one line
};

// fitter: the I-frame's fit (every function added; the residual r = e(t) in its normalised
// units). previous_error: e(t − 1) at the same points, in the fitter's input order, in units of
// error_scale (the fit's normalisation: e(t − 1) / error_scale is in its units). target: the D(t)
// to bring every point under (normalised units, > 0). Adds at most max_added functions, and stops
// at the first worst point no function helps (the frame's D(t) cannot fall below it). Appends the
// added functions (snapped to the fitter's grid) to `out`. Does nothing unless fitter.converged().
SmoothingReport smooth_iframe(Fitter& fitter, std::span<const float> previous_error,
                              double error_scale, double target, std::size_t max_added,
                              std::vector<Gaussian>& out);

}  // namespace funcvol

// codec/continuous_time: the field between steps (issue 14). Between step t and step t + 1 of one
// group (t + 1 a P-frame), the functions of L(t) are carried through time: a function that frame
// t + 1 updates moves from its old to its new parameters (λ and μ linearly, σ log-linearly, the
// rotation along the shorter arc), a function it removes fades out, one it appends fades in. Where
// step t + 1 starts a new group (an I-frame), the two decoded steps are blended linearly, as
// their functions have no correspondence. At a step's own time the result is that step's
// evaluation, bit for bit. Times are the frames' `time` values; they must increase.
#pragma once
#include <span>
#include <vector>

#include "funcvol/codec/sequence.h"

namespace funcvol {

// Where `time` falls: frames[step].time ≤ time < frames[step + 1].time, s the fraction between
// (0 at a step's time; the last step's time gives the last step and s = 0). Throws Error when
// time is not finite, outside [first time, last time], or the frames' times do not increase.
struct TimeSpan {
  std::size_t step = 0;
  double s = 0;
};
TimeSpan locate_time(const Sequence& sequence, double time);

// A function between its state a (s = 0) and b (s = 1).
Gaussian blend(const Gaussian& a, const Gaussian& b, double s);
// Whether b reads as a moved a: same sign of λ, |λ| and each σ within a factor 2, the centre
// within half the smallest σ, the rotation within about 30°. A replacement that does not is no
// motion (the refit took the function elsewhere): it is cross-faded instead of blended. (On the
// tornado, blending the centres of replacements that moved up to one σ raised the max error at
// t + ½ from 0.278 to 0.353 of the maximum: the refits there correct errors, they do not follow
// features.)
bool moves_smoothly(const Gaussian& a, const Gaussian& b);

// The functions whose sum is the field at fraction s from L(t) = `list` to the P-frame `next`
// of step t + 1: L(t) in order (updated ones blended, or with λ·(1 − s) when they do not move
// smoothly; removed ones with λ·(1 − s)), then the replacements that do not move smoothly and
// the appended ones, with λ·s. Throws Error (starting with `context`) when next's changes do not
// apply.
std::vector<Gaussian> interpolated_list(const std::vector<Gaussian>& list, const Frame& next,
                                        double s, QuantRules rules, const std::string& context);

// The field at `time` as one sum: f(time, x) = offset + scale · Σ φ_j(unit(x)) over `functions`.
// Within a group: the interpolated list in the I-frame's normalisation. Across an I-frame: both
// steps' lists, their λ scaled by (1 − s) and s · scale(t + 1)/scale(t), in step t's
// normalisation, offsets blended. At a step's time: that step's list, offset and scale. For the
// renderers, which draw one sum.
struct TimeField {
  std::vector<Gaussian> functions;
  double offset = 0, scale = 1;
  TimeSpan span;
};
TimeField field_at_time(const Sequence& sequence, double time);

// f(time, x) in the data's units at world points (threads; deterministic). At a step's time,
// exactly Sequence::evaluate; across an I-frame, (1 − s)·f̂(t) + s·f̂(t + 1) point by point.
std::vector<double> evaluate_at_time(const Sequence& sequence, double time,
                                     std::span<const Vec3> world);

}  // namespace funcvol

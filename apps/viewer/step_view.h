// viewer/step_view: the step on screen — its RenderField and what the panel says about it. Built
// by StepFieldBuilder, which keeps the P-frame cache of f(t − 1) (paper §4.3): showing t + 1 after
// t extends the cache by one frame (a jump forward in the same group by the frames in between);
// a jump back or into another group rebuilds it from the I-frame. Changing the
// hierarchy or cache options starts a new builder and rebuilds the step at once. No window, no GL.
#pragma once
#include <cstdint>

#include "funcvol/codec/sequence.h"
#include "funcvol/render/step_field.h"

namespace funcvol::viewer {

bool same_field_options(const StepFieldOptions& a, const StepFieldOptions& b);

class StepView {
 public:
  // Builds `step` at once; throws Error on bad options or step.
  StepView(const Sequence& sequence, StepFieldOptions options, std::size_t step);

  void show(std::size_t t);  // no-op when t is on screen already
  void set_options(const StepFieldOptions& options);

  std::size_t step() const { return step_; }
  std::size_t steps() const { return sequence_->size(); }
  const Sequence& sequence() const { return *sequence_; }
  const Frame& frame() const { return sequence_->frames[step_]; }
  const StepField& field() const { return field_; }
  const StepFieldOptions& options() const { return builder_.options(); }
  // Counts the fields built, so the renderer knows when to upload again.
  std::uint64_t generation() const { return generation_; }

 private:
  void build(std::size_t t);

  const Sequence* sequence_;
  StepFieldBuilder builder_;
  StepField field_;
  std::size_t step_ = 0;
  std::uint64_t generation_ = 0;
};

}  // namespace funcvol::viewer

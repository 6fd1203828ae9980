#include "step_view.h"

namespace funcvol::viewer {

bool same_field_options(const StepFieldOptions& a, const StepFieldOptions& b) {
  return a.hierarchy == b.hierarchy && a.max_per_cell == b.max_per_cell &&
         a.max_level == b.max_level && a.use_cache == b.use_cache &&
         a.cache.resolution == b.cache.resolution;
}

StepView::StepView(const Sequence& sequence, StepFieldOptions options, std::size_t step)
    : sequence_(&sequence), builder_((options.validate(), options)) {
  build(step);
}

void StepView::show(std::size_t t) {
  if (t != step_) build(t);
}

void StepView::set_options(const StepFieldOptions& options) {
  if (same_field_options(options, builder_.options())) return;
  options.validate();
  builder_ = StepFieldBuilder(options);  // a fresh cache: its grid may have a new resolution
  build(step_);
}

void StepView::build(std::size_t t) {
  field_ = builder_.build(*sequence_, t);
  step_ = t;
  ++generation_;
}

}  // namespace funcvol::viewer

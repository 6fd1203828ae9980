#include "funcvol/render/step_field.h"

#include <chrono>

#include "funcvol/codec/continuous_time.h"
#include "funcvol/codec/function_list.h"
#include "funcvol/core/error.h"

namespace funcvol {

void StepFieldOptions::validate() const {
  HierarchyOptions h;
  h.max_per_cell = max_per_cell;
  h.max_level = max_level;
  h.validate();
  cache.validate();
}

StepFieldBuilder::StepFieldBuilder(StepFieldOptions options)
    : options_(options), cache_(options.cache) {
  options_.validate();
}

Box3 unit_box(const SequenceInfo& info) {
  Box3 box;
  box.expand(info.domain.unit_from_world(info.world_bounds.lo));
  box.expand(info.domain.unit_from_world(info.world_bounds.hi));
  return box;
}

std::array<double, 2> encoded_value_range(const Sequence& sequence, std::size_t t) {
  const Frame& base = sequence.frames[sequence.iframe_of(t)];
  return {base.offset, base.offset + base.scale};
}

namespace {
// f = offset + scale · Σ φ over the data's box, with the file's cutoff.
FieldSetup field_setup(const Sequence& sequence, double offset, double scale) {
  FieldSetup setup;
  setup.frame = sequence.info.domain;
  setup.box = unit_box(sequence.info);
  setup.scale = scale;
  setup.cutoff = sequence.info.settings.cutoff;
  setup.base.offset = offset;
  return setup;
}
}  // namespace

StepField StepFieldBuilder::build(const Sequence& sequence, std::size_t t) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t i = sequence.iframe_of(t);  // throws on a bad t
  const Frame& base_frame = sequence.frames[i];
  StepField out;
  out.type = sequence.frames[t].type;
  FieldSetup setup = field_setup(sequence, base_frame.offset, base_frame.scale);
  std::vector<Gaussian> functions;
  if (out.type == FrameType::P && options_.use_cache) {
    // Fig. 3: f(t) = f(t − 1) from the cache + this P-frame's functions.
    out.cache = cache_.prepare(sequence, t);
    setup.base.grid = cache_.grid();
    const Frame& frame = sequence.frames[t];
    functions = frame.mode == Mode::Update
                    ? list_difference(sequence.functions_for(t - 1), frame, sequence.quant_rules(),
                                      "step " + std::to_string(t))
                    : frame.functions;
  } else {
    functions = sequence.functions_for(t);  // I-frame: its own; P-frame without cache: Eq. 2
  }
  out.functions = functions.size();
  out.field = make_field(functions, std::move(setup), sequence.info.settings.cutoff);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

RenderField StepFieldBuilder::make_field(std::span<const Gaussian> functions, FieldSetup setup,
                                         double cutoff) const {
  if (!options_.hierarchy) return RenderField::global(functions, std::move(setup));
  HierarchyOptions h;
  h.type = *options_.hierarchy;
  h.max_per_cell = options_.max_per_cell;
  h.max_level = options_.max_level;
  h.cutoff = cutoff;
  const Hierarchy hierarchy(functions, setup.box, h);
  return RenderField::hierarchical(hierarchy, std::move(setup));
}

StepField StepFieldBuilder::build_at_time(const Sequence& sequence, double time) {
  const auto start = std::chrono::steady_clock::now();
  const TimeField at = field_at_time(sequence, time);
  StepField out;
  out.type = sequence.frames[at.span.step].type;
  out.functions = at.functions.size();
  out.field = make_field(at.functions, field_setup(sequence, at.offset, at.scale),
                         sequence.info.settings.cutoff);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace funcvol

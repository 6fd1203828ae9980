// codec/function_list: the list L(t) of functions step t is evaluated from (docs/FORMAT.md,
// "Persistent functions"): an I-frame sets it; a P-frame applies its changes to L(t−1) (mode 4:
// replace in place, remove and close up) and appends its functions. A function's identity is its
// position in the list. The encoder builds its f(t) with the same function, so it measures what
// a decoder sums, in the same order. Knows nothing of files.
#pragma once
#include <string>
#include <vector>

#include "funcvol/codec/frame.h"
#include "funcvol/core/quantiser.h"

namespace funcvol {

// L(t) from L(t − 1) (`previous`, unused for an I-frame) and frame t. rules: the file's basis and
// its version's quantisation (codec/frame_bytes.h quant_rules_for). Throws Error starting with
// `context` when a mode-4 frame's base is not |L(t − 1)| or a change decodes to an invalid
// function.
std::vector<Gaussian> next_list(std::vector<Gaussian> previous, const Frame& frame,
                                QuantRules rules, const std::string& context);

// Functions whose sum is Σ L(t) − Σ L(t − 1) for a P-frame t: each changed function of
// `previous` = L(t − 1) with λ negated, each replacement, then the appended functions. What the
// renderers' P-frame cache adds to f(t − 1) ("subtract old, add new"). Throws as next_list.
std::vector<Gaussian> list_difference(const std::vector<Gaussian>& previous, const Frame& frame,
                                      QuantRules rules, const std::string& context);

// A mode-4 frame's changes applied to L(t − 1) = `previous`, one per change in order: the index,
// whether it is removed, else the function it becomes. Checks the base and the indices; throws
// Error starting with `context` when they do not fit `previous` or a change decodes to an
// invalid function. The one reading of a change stream (next_list, list_difference and
// codec/continuous_time use it).
struct AppliedChange {
  std::uint32_t index = 0;
  bool removed = false;
  Gaussian now;  // when not removed
};
std::vector<AppliedChange> applied_changes(const std::vector<Gaussian>& previous,
                                           const Frame& frame, QuantRules rules,
                                           const std::string& context);

// What a frame did to the list, for reports: functions added, replaced and removed.
struct ListChange {
  std::size_t added = 0, updated = 0, removed = 0;
};
ListChange list_change(const Frame& frame);
// "skip", "update", "residual", "re-optimise" or "independent".
const char* frame_kind(const Frame& frame);

}  // namespace funcvol

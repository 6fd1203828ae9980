#include "funcvol/codec/function_list.h"

#include <fmt/format.h>

#include "funcvol/codec/function_coding.h"
#include "funcvol/core/error.h"

namespace funcvol {

std::vector<AppliedChange> applied_changes(const std::vector<Gaussian>& previous,
                                           const Frame& frame, QuantRules rules,
                                           const std::string& context) {
  if (frame.base != previous.size())
    throw Error(fmt::format("{}: changes a list of {} functions, but the step before has {}",
                            context, frame.base, previous.size()));
  const Quantiser q(frame.budget, rules);
  std::vector<AppliedChange> out;
  out.reserve(frame.changes.size());
  for (const FunctionChange& c : frame.changes) {
    if (c.index >= previous.size())
      throw Error(fmt::format("{}: changes function {} of {}", context, c.index, previous.size()));
    AppliedChange a;
    a.index = c.index;
    a.removed = c.removed;
    if (!c.removed)
      a.now =
          apply_change(previous[c.index], c, q, fmt::format("{}: function {}", context, c.index));
    out.push_back(a);
  }
  return out;
}

std::vector<Gaussian> next_list(std::vector<Gaussian> previous, const Frame& frame,
                                QuantRules rules, const std::string& context) {
  if (frame.type == FrameType::I) return frame.functions;
  if (frame.mode == Mode::Update) {
    std::vector<bool> gone(previous.size(), false);
    for (const AppliedChange& c : applied_changes(previous, frame, rules, context)) {
      if (c.removed)
        gone[c.index] = true;
      else
        previous[c.index] = c.now;
    }
    std::size_t kept = 0;
    for (std::size_t j = 0; j < previous.size(); ++j)
      if (!gone[j]) previous[kept++] = previous[j];
    previous.resize(kept);
  }
  previous.insert(previous.end(), frame.functions.begin(), frame.functions.end());
  return previous;
}

std::vector<Gaussian> list_difference(const std::vector<Gaussian>& previous, const Frame& frame,
                                      QuantRules rules, const std::string& context) {
  std::vector<Gaussian> terms;
  if (frame.mode == Mode::Update) {
    for (const AppliedChange& c : applied_changes(previous, frame, rules, context)) {
      Gaussian gone = previous[c.index];
      gone.weight = -gone.weight;
      terms.push_back(gone);
      if (!c.removed) terms.push_back(c.now);
    }
  }
  terms.insert(terms.end(), frame.functions.begin(), frame.functions.end());
  return terms;
}

ListChange list_change(const Frame& frame) {
  ListChange c;
  c.added = frame.functions.size();
  for (const FunctionChange& ch : frame.changes) (ch.removed ? c.removed : c.updated) += 1;
  return c;
}

const char* frame_kind(const Frame& frame) {
  switch (frame.mode) {
    case Mode::Residual:
      return frame.functions.empty() ? "skip" : "residual";
    case Mode::Reoptimise:
      return "re-optimise";
    case Mode::Independent:
      return "independent";
    case Mode::Update:
      return "update";
  }
  return "?";
}

}  // namespace funcvol

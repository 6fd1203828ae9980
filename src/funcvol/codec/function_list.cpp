#include "funcvol/codec/function_list.h"

#include <fmt/format.h>

#include "funcvol/codec/function_coding.h"
#include "funcvol/core/error.h"

namespace funcvol {

std::vector<Gaussian> next_list(std::vector<Gaussian> previous, const Frame& frame, bool rotated,
                                const std::string& context) {
  if (frame.type == FrameType::I) return frame.functions;
  if (frame.mode == Mode::Update) {
    if (frame.base != previous.size())
      throw Error(fmt::format("{}: changes a list of {} functions, but the step before has {}",
                              context, frame.base, previous.size()));
    const Quantiser q(frame.budget, rotated);
    std::vector<bool> gone(previous.size(), false);
    for (const FunctionChange& c : frame.changes) {
      if (c.index >= previous.size())
        throw Error(
            fmt::format("{}: changes function {} of {}", context, c.index, previous.size()));
      if (c.removed)
        gone[c.index] = true;
      else
        previous[c.index] =
            apply_change(previous[c.index], c, q, fmt::format("{}: function {}", context, c.index));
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
                                      bool rotated, const std::string& context) {
  std::vector<Gaussian> terms;
  if (frame.mode == Mode::Update) {
    if (frame.base != previous.size())
      throw Error(fmt::format("{}: changes a list of {} functions, but the step before has {}",
                              context, frame.base, previous.size()));
    const Quantiser q(frame.budget, rotated);
    for (const FunctionChange& c : frame.changes) {
      if (c.index >= previous.size())
        throw Error(
            fmt::format("{}: changes function {} of {}", context, c.index, previous.size()));
      Gaussian gone = previous[c.index];
      gone.weight = -gone.weight;
      terms.push_back(gone);
      if (!c.removed)
        terms.push_back(apply_change(previous[c.index], c, q,
                                     fmt::format("{}: function {}", context, c.index)));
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

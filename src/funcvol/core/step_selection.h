// core/step_selection: a choice of time steps as a user writes it, read the same way by every
// command that takes --steps (and by the Python module): "A:B" steps A to B inclusive, "A:B:S"
// every S-th of them, "A" one step, and comma lists of these ("0,5:9,20:40:5"). The result is in
// increasing order, each step once. Problems are OptionError("steps", …).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace funcvol {

// Throws OptionError naming the text when it does not parse, a range runs backwards, S is 0, or
// a step is at or past step_count ("step 120 is past the last step, 99").
std::vector<std::size_t> parse_steps(const std::string& text, std::size_t step_count);

}  // namespace funcvol

#include "funcvol/core/step_selection.h"

#include <algorithm>
#include <charconv>
#include <string_view>

#include "funcvol/core/error.h"

namespace funcvol {

namespace {

std::size_t number(std::string_view digits, const std::string& text) {
  std::size_t v = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size())
    throw OptionError("steps", excerpt(text) + ": '" + excerpt(std::string(digits)) +
                                   "' is not a step number (write A, A:B, A:B:S or lists of "
                                   "them: 0,5:9,20:40:5)");
  return v;
}

}  // namespace

std::vector<std::size_t> parse_steps(const std::string& text, std::size_t step_count) {
  if (text.empty()) throw OptionError("steps", "is empty (write A, A:B, A:B:S or a comma list)");
  std::vector<std::size_t> out;
  std::string_view rest(text);
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    std::vector<std::string_view> parts;
    for (std::size_t from = 0;;) {
      const std::size_t colon = item.find(':', from);
      parts.push_back(item.substr(from, colon == std::string_view::npos ? colon : colon - from));
      if (colon == std::string_view::npos) break;
      from = colon + 1;
    }
    if (parts.size() > 3)
      throw OptionError(
          "steps", excerpt(text) + ": '" + excerpt(std::string(item)) + "' has more than A:B:S");
    const std::size_t a = number(parts[0], text);
    const std::size_t b = parts.size() > 1 ? number(parts[1], text) : a;
    const std::size_t s = parts.size() > 2 ? number(parts[2], text) : 1;
    if (b < a)
      throw OptionError("steps", excerpt(text) + ": " + std::to_string(a) + ":" +
                                     std::to_string(b) + " runs backwards (A:B needs A ≤ B)");
    if (s == 0) throw OptionError("steps", excerpt(text) + ": the stride S must be ≥ 1");
    if (b >= step_count)
      throw OptionError("steps", excerpt(text) + ": step " + std::to_string(b) +
                                     (step_count == 0 ? std::string(" is past the end (no steps)")
                                                      : " is past the last step, " +
                                                            std::to_string(step_count - 1)));
    for (std::size_t t = a;; t += s) {
      out.push_back(t);
      if (b - t < s) break;  // (t + s would pass b, or wrap around)
    }
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace funcvol

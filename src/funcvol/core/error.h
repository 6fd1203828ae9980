// core/error: the one exception type funcvol throws for anything a user can fix (bad input,
// absurd options, corrupt files). Messages name the file and the problem. Never abort on input.
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace funcvol {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// An option with a value it cannot take. `option` is the library's name for it (e_th, gof,
// max_per_cell: the options struct's field, the paper's symbol), which a front end maps to its
// own spelling (the CLI: --error, --gof, --max-per-cell); what() is "OPTION PROBLEM", e.g.
// "e_th must be in (0, 1), got 2".
class OptionError : public Error {
 public:
  OptionError(std::string option, const std::string& problem)
      : Error(option + " " + problem), option_(std::move(option)) {}
  const std::string& option() const { return option_; }

 private:
  std::string option_;
};

// What of a user's text a message quotes: at most `max` bytes (not cutting a UTF-8 character),
// then "… (N bytes)", so a 5 MB token does not become a 5 MB error line.
inline std::string excerpt(std::string_view text, std::size_t max = 40) {
  if (text.size() <= max) return std::string(text);
  std::size_t cut = max;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return std::string(text.substr(0, cut)) + "… (" + std::to_string(text.size()) + " bytes)";
}

}  // namespace funcvol

// core/error: the one exception type funcvol throws for anything a user can fix (bad input,
// absurd options, corrupt files). Messages name the file and the problem. Never abort on input.
#pragma once
#include <stdexcept>
#include <string>

namespace funcvol {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace funcvol

#pragma once
// brt::Error is what every user-facing failure throws: its message names the file, the
// field and what was expected, and the programs print it and exit non-zero.
#include <stdexcept>
#include <string>

namespace brt {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace brt

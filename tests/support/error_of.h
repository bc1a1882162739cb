#pragma once
// The message of the brt::Error that f throws, or "" when it throws none.
#include <functional>
#include <string>

#include "core/util/error.h"

namespace brt::test {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace brt::test

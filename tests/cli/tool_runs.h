#pragma once
// brt-compress and brt-render run quietly as a user runs them, for the command-line tests
// (the test program defines BRT_COMPRESS and, where it renders, BRT_RENDER).
#include <string>

#include "tests/support/run_command.h"

namespace brt::test {

#ifdef BRT_COMPRESS
inline CommandRun compress(const std::string& arguments) {
  return run_command(std::string(BRT_COMPRESS) + " -q " + arguments);
}
#endif
#ifdef BRT_RENDER
inline CommandRun render(const std::string& arguments) {
  return run_command(std::string(BRT_RENDER) + " -q " + arguments);
}
#endif

}  // namespace brt::test

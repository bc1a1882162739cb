#pragma once
// Runs a command line as a user would (through the shell), capturing stdout and stderr.
#include <string>

namespace brt::test {

struct CommandRun {
  int exit_code;       // -1 when the program did not exit normally (a crash)
  std::string output;  // stdout and stderr, interleaved
};

CommandRun run_command(const std::string& command_line);

}  // namespace brt::test

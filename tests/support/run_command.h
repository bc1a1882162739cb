#pragma once
// Runs a command line as a user would (through the shell), capturing stdout and stderr.
#include <string>

namespace brt::test {

struct CommandRun {
  int exit_code;       // -1 when the program did not exit normally (a crash)
  std::string output;  // stdout and stderr, interleaved
};

CommandRun run_command(const std::string& command_line);

// Runs `command_line` (through the shell, which execs it: the signal reaches the program
// itself), waits until its output holds `ready` — a line the program prints once it is at
// work, so nothing depends on how fast this machine is — then sends `signal` and collects
// the rest. An empty `ready` signals at once, while the program may still be starting.
// exit_code: the exit status, or 128 + the signal when the signal itself ended the program
// (no handler yet); `ready_seen` says whether `ready` appeared before the program ended.
struct SignalledRun : CommandRun {
  bool ready_seen = false;
};
SignalledRun signal_when_ready(const std::string& command_line, const std::string& ready, int signal);

}  // namespace brt::test

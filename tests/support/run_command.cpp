#include "tests/support/run_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>

namespace brt::test {

CommandRun run_command(const std::string& command_line) {
  FILE* pipe = popen((command_line + " 2>&1").c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

SignalledRun signal_when_ready(const std::string& command_line, const std::string& ready, int signal) {
  int fds[2];
  if (::pipe(fds) != 0) return {{-1, "pipe failed"}, false};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    const std::string exec = "exec " + command_line;
    ::execl("/bin/sh", "sh", "-c", exec.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  SignalledRun run{{-1, ""}, false};
  bool sent = false;
  if (ready.empty()) {
    ::kill(pid, signal);
    sent = true;
  }
  char buffer[4096];
  for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0) continue;  // interrupted read: try again
    run.output.append(buffer, static_cast<std::size_t>(n));
    if (!sent && run.output.find(ready) != std::string::npos) {
      run.ready_seen = true;
      ::kill(pid, signal);
      sent = true;
    }
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
  return run;
}

}  // namespace brt::test

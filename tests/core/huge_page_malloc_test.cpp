// restart_with_huge_page_malloc: the program it starts sees GLIBC_TUNABLES with
// glibc.malloc.hugetlb=1 after what the caller had, and nothing is restarted when the caller
// already named the tunable (either way) or the program cannot be run. Each case runs in a
// child process with /usr/bin/env as the program, whose output shows its environment.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "core/util/huge_page_malloc.h"

namespace brt {
namespace {

// What the child printed: env's listing, or "returned" and its GLIBC_TUNABLES then (or
// "unset") when the call came back.
std::string run_child(const char* tunables, const char* program) {
  int fds[2];
  if (pipe(fds) != 0) return "no pipe";
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], 1);
    close(fds[0]);
    if (tunables) setenv("GLIBC_TUNABLES", tunables, 1);
    else unsetenv("GLIBC_TUNABLES");
    char name[] = "env";
    char* argv[] = {name, nullptr};
    restart_with_huge_page_malloc(program, argv);
    const char* after = getenv("GLIBC_TUNABLES");
    const std::string returned = std::string("returned ") + (after ? after : "unset") + "\n";
    (void)!write(1, returned.data(), returned.size());
    _exit(0);
  }
  close(fds[1]);
  std::string out;
  char buffer[4096];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) > 0;) out.append(buffer, std::size_t(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return out.rfind("returned ", 0) == 0 ? out : "\n" + out;  // every variable of env's listing after a newline
}

TEST(HugePageMalloc, TheRestartedProgramSeesTheTunableAfterTheCallersOwn) {
  const std::string fresh = run_child(nullptr, "/usr/bin/env");
  EXPECT_NE(fresh.find("\nGLIBC_TUNABLES=glibc.malloc.hugetlb=1\n"), std::string::npos) << fresh;
  EXPECT_EQ(fresh.find("returned "), std::string::npos);
  const std::string kept = run_child("glibc.malloc.check=0", "/usr/bin/env");
  EXPECT_NE(kept.find("\nGLIBC_TUNABLES=glibc.malloc.check=0:glibc.malloc.hugetlb=1\n"), std::string::npos) << kept;
}

TEST(HugePageMalloc, NothingRestartsWhenTheTunableIsNamedOrTheProgramCannotRun) {
  EXPECT_EQ(run_child("glibc.malloc.hugetlb=0", "/usr/bin/env"), "returned glibc.malloc.hugetlb=0\n");
  EXPECT_EQ(run_child("glibc.malloc.hugetlb=1", "/usr/bin/env"), "returned glibc.malloc.hugetlb=1\n");
  // A failed restart leaves the environment as the caller had it.
  EXPECT_EQ(run_child(nullptr, "/nonexistent/program"), "returned unset\n");
  EXPECT_EQ(run_child("glibc.malloc.check=0", "/nonexistent/program"), "returned glibc.malloc.check=0\n");
}

}  // namespace
}  // namespace brt

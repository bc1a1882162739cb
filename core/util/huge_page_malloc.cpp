#include "core/util/huge_page_malloc.h"

#include <unistd.h>

#include <cstdlib>
#include <string>

namespace brt {

void restart_with_huge_page_malloc(const char* program, char** argv) {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string current = tunables ? tunables : "";
  if (current.find("glibc.malloc.hugetlb") != std::string::npos) return;
  const std::string wanted = (current.empty() ? "" : current + ":") + "glibc.malloc.hugetlb=1";
  if (::setenv("GLIBC_TUNABLES", wanted.c_str(), 1) != 0) return;
  ::execv(program, argv);
  // Not restarted: the environment says again what this process's malloc does.
  if (tunables) ::setenv("GLIBC_TUNABLES", current.c_str(), 1);
  else ::unsetenv("GLIBC_TUNABLES");
}

}  // namespace brt

#include "core/util/memory_budget.h"

#include <fmt/format.h>

#include <atomic>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/util/error.h"

namespace brt {
namespace {
std::atomic<double> g_limit_gb{0};
}

std::uint64_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    std::uint64_t kilobytes = 0;
    if (words >> key >> kilobytes && key == "MemAvailable:") return kilobytes * 1024;
  }
  return 0;
}

void set_memory_limit_gb(double gb) { g_limit_gb = gb; }

double memory_limit_bytes() {
  if (g_limit_gb > 0) return g_limit_gb * double(1u << 30);
  const std::uint64_t available = available_memory_bytes();
  return available > 0 ? double(available) : std::numeric_limits<double>::infinity();
}

void check_memory(double bytes, const std::string& what) {
  const double limit = memory_limit_bytes();
  if (bytes <= limit) return;
  throw Error(fmt::format(
      "{} needs about {:.2f} GB of memory, above the limit of {:.2f} GB ({})", what, bytes / (1u << 30),
      limit / (1u << 30),
      g_limit_gb > 0 ? "--memory-limit" : "the memory this machine has available; --memory-limit sets another"));
}

}  // namespace brt

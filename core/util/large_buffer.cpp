#include "core/util/large_buffer.h"

#include <sys/mman.h>

#include <cstdint>

namespace brt {

std::vector<char> large_buffer(std::size_t bytes) {
  std::vector<char> buffer;
  buffer.reserve(bytes);
  // The whole huge pages inside the buffer, advised before the first touch faults them in.
  constexpr std::uintptr_t kHugePage = std::uintptr_t(2) << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(buffer.data());
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1), last = (begin + bytes) & ~(kHugePage - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  buffer.resize(bytes);
  return buffer;
}

}  // namespace brt

#include "compressor/distributed/process_group.h"

#include <cstring>

namespace brt {

std::size_t ProcessGroup::broadcast_size(std::size_t value) {
  std::vector<char> bytes(sizeof value);
  std::memcpy(bytes.data(), &value, sizeof value);
  broadcast(bytes);
  std::memcpy(&value, bytes.data(), sizeof value);
  return value;
}

std::vector<std::vector<char>> ProcessGroup::all_gather(std::vector<char> bytes) {
  if (count() == 1) return just(std::move(bytes));
  std::vector<std::vector<char>> parts = gather(std::move(bytes));
  std::vector<char> joined;  // each part's size, then the parts
  if (leads()) {
    for (const std::vector<char>& p : parts) {
      const std::uint64_t size = p.size();
      joined.insert(joined.end(), reinterpret_cast<const char*>(&size), reinterpret_cast<const char*>(&size) + 8);
    }
    for (const std::vector<char>& p : parts) joined.insert(joined.end(), p.begin(), p.end());
  }
  broadcast(joined);
  parts.assign(std::size_t(count()), {});
  std::size_t at = 8 * std::size_t(count());
  for (std::size_t p = 0; p < parts.size(); ++p) {
    std::uint64_t size = 0;
    std::memcpy(&size, joined.data() + 8 * p, 8);
    parts[p].assign(joined.begin() + std::ptrdiff_t(at), joined.begin() + std::ptrdiff_t(at + size));
    at += size;
  }
  return parts;
}

ProcessGroup& single_process() {
  static ProcessGroup alone;
  return alone;
}

}  // namespace brt

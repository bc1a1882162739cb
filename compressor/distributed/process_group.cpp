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

ProcessGroup& single_process() {
  static ProcessGroup alone;
  return alone;
}

}  // namespace brt

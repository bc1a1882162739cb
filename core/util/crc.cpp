#include "core/util/crc.h"

#include <zlib.h>

#include "core/util/atomic_file.h"

namespace brt {

std::uint32_t bytes_crc32(const void* data, std::size_t size) {
  return static_cast<std::uint32_t>(crc32_z(crc32(0L, Z_NULL, 0), static_cast<const Bytef*>(data), size));
}

std::uint32_t file_crc32(const std::string& path) {
  const std::vector<std::uint8_t> bytes = read_whole_file(path);
  return bytes_crc32(bytes.data(), bytes.size());
}

std::uint32_t mesh_arrays_crc32(const float* positions, std::size_t floats, const std::uint32_t* indices,
                                std::size_t count) {
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32_z(crc, reinterpret_cast<const Bytef*>(positions), floats * sizeof(float));
  crc = crc32_z(crc, reinterpret_cast<const Bytef*>(indices), count * sizeof(std::uint32_t));
  return static_cast<std::uint32_t>(crc);
}

}  // namespace brt

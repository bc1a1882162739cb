#pragma once
// CRC-32s (zlib) that identify inputs: a file's bytes (assets a transfer was made from) and
// a mesh's positions and indices as stored (the mesh a transfer belongs to). The
// precompute and the plugin compute them with these, so they agree.
#include <cstddef>
#include <cstdint>
#include <string>

namespace brt {

std::uint32_t bytes_crc32(const void* data, std::size_t size);

// Throws brt::Error naming the file when it cannot be read.
std::uint32_t file_crc32(const std::string& path);

// `floats` position floats then `count` indices, as little-endian bytes.
std::uint32_t mesh_arrays_crc32(const float* positions, std::size_t floats, const std::uint32_t* indices,
                                std::size_t count);

}  // namespace brt

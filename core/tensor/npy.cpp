#include "core/tensor/npy.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <regex>

#include <fmt/format.h>
#include <cerrno>
#include <cstdlib>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace brt {
namespace {

constexpr char kMagic[] = "\x93NUMPY";

struct Header {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::size_t> shape;
};

// The header is a Python dict literal; NumPy writes exactly these three keys.
Header parse_header(const std::string& text, const std::string& path) {
  static const std::regex dict(
      R"(^\{\s*'descr'\s*:\s*'([^']*)'\s*,\s*'fortran_order'\s*:\s*(True|False)\s*,\s*'shape'\s*:\s*\(([^)]*)\)\s*,?\s*\}\s*$)");
  std::smatch match;
  if (!std::regex_match(text, match, dict))
    throw Error(path + ": malformed .npy header: expected {'descr': ..., 'fortran_order': ..., 'shape': (...)}, got " +
                text);
  Header h{match[1], match[2] == "True", {}};
  static const std::regex number(R"(\s*(\d+)\s*)");
  const std::string dims = match[3];
  std::size_t start = 0;
  while (start < dims.size()) {
    const std::size_t comma = dims.find(',', start);
    const std::string item = dims.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    start = comma == std::string::npos ? dims.size() : comma + 1;
    if (item.find_first_not_of(" \t") == std::string::npos) continue;  // trailing comma: "(5,)"
    std::smatch n;
    if (!std::regex_match(item, n, number)) throw Error(path + ": .npy shape: '" + item + "' is not a size");
    errno = 0;
    const unsigned long long size = std::strtoull(n[1].str().c_str(), nullptr, 10);
    if (errno == ERANGE) throw Error(path + ": .npy shape: '" + item + "' is too large");
    h.shape.push_back(size);
  }
  return h;
}

}  // namespace

Tensor read_npy(const std::string& path) {
  const std::vector<std::uint8_t> bytes = read_whole_file(path);
  if (bytes.size() < 10 || std::memcmp(bytes.data(), kMagic, 6) != 0)
    throw Error(path + ": not a .npy file: missing the \\x93NUMPY signature");
  const int major = bytes[6];
  std::size_t header_length = 0, header_start = 0;
  if (major == 1) {
    header_length = bytes[8] | (bytes[9] << 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw Error(path + ": truncated .npy header");
    header_length = bytes[8] | (bytes[9] << 8) | (std::size_t(bytes[10]) << 16) | (std::size_t(bytes[11]) << 24);
    header_start = 12;
  } else {
    throw Error(fmt::format("{}: .npy format version {}.{}: expected 1.0, 2.0 or 3.0", path, major, bytes[7]));
  }
  if (header_start + header_length > bytes.size()) throw Error(path + ": truncated .npy header");
  const Header h =
      parse_header(std::string(reinterpret_cast<const char*>(bytes.data()) + header_start, header_length), path);
  if (h.fortran_order)
    throw Error(path + ": .npy array is in Fortran order: expected C order (numpy.ascontiguousarray)");
  if (h.descr != "<f4" && h.descr != "<f8")
    throw Error(path + ": .npy dtype '" + h.descr + "': expected little-endian float32 '<f4' or float64 '<f8'");
  if (h.shape.empty() || h.shape.size() > static_cast<std::size_t>(kMaxTensorOrder))
    throw Error(fmt::format("{}: .npy array of order {}: expected order 1..{}", path, h.shape.size(), kMaxTensorOrder));
  for (const std::size_t d : h.shape)
    if (d == 0) throw Error(path + ": .npy shape " + shape_text(h.shape) + " has an empty mode");
  const std::size_t item = h.descr == "<f4" ? 4 : 8;
  // The element count, without overflow ((2^32, 2^32) of float32 wraps to 0 bytes); it is
  // compared with the file's data before anything is allocated.
  const std::size_t data_start = header_start + header_length;
  std::size_t count = 1;
  for (const std::size_t d : h.shape) {
    if (count > std::numeric_limits<std::size_t>::max() / item / d)
      throw Error(fmt::format("{}: .npy shape {} of '{}' is larger than any file", path, shape_text(h.shape), h.descr));
    count *= d;
  }
  if (bytes.size() - data_start != count * item)
    throw Error(fmt::format("{}: .npy data is {} bytes, shape {} of '{}' needs {}", path, bytes.size() - data_start,
                            shape_text(h.shape), h.descr, count * item));
  Tensor t(h.shape);
  const std::uint8_t* data = bytes.data() + data_start;
  for (std::size_t i = 0; i < count; ++i) {
    if (item == 4) {
      float v;
      std::memcpy(&v, data + 4 * i, 4);
      t[i] = v;
    } else {
      double v;
      std::memcpy(&v, data + 8 * i, 8);
      t[i] = static_cast<float>(v);
    }
  }
  return t;
}

void write_npy(const Tensor& tensor, const std::string& path) {
  std::string shape;
  for (int m = 0; m < tensor.order(); ++m) shape += (m ? ", " : "") + std::to_string(tensor.dim(m));
  if (tensor.order() == 1) shape += ",";  // Python's one-element tuple: (5,)
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + shape + "), }";
  // Pad with spaces so that the data starts at a multiple of 64 bytes, ending in a newline.
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::vector<std::uint8_t> bytes(kMagic, kMagic + 6);
  bytes.insert(bytes.end(),
               {1, 0, static_cast<std::uint8_t>(header.size() & 0xff), static_cast<std::uint8_t>(header.size() >> 8)});
  bytes.insert(bytes.end(), header.begin(), header.end());
  const auto* data = reinterpret_cast<const std::uint8_t*>(tensor.data());
  bytes.insert(bytes.end(), data, data + tensor.size() * sizeof(float));
  write_file_atomically(path, bytes);
}

}  // namespace brt
